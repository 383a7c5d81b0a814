#include "Extrusion.h"

#include "MeshChecks.h"

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <sstream>

namespace ligament
{

std::vector<Vec3> vertexNormals(const TriMesh& m)
{
  std::vector<Vec3> n(m.points.size(), Vec3::Zero());
  for (const auto& t : m.triangles)
  {
    const Vec3 c = (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
    for (int k = 0; k < 3; ++k)
    {
      n[t[k]] += c; // |c| = 2 * area: area weighting
    }
  }
  for (auto& v : n)
  {
    const double len = v.norm();
    if (len > 0)
    {
      v /= len;
    }
  }
  return n;
}

ExtrudedSolid extrudeSheet(const TriMesh& sheet, const ExtrusionOptions& opt)
{
  if (!(opt.thickness > 0) || !std::isfinite(opt.thickness))
  {
    std::ostringstream os;
    os << "ExtrudeLigament: Thickness must be a positive number of millimetres (got "
       << opt.thickness << "); the IOM central band is about 1.3 mm thick (Noda et al. 2009)";
    throw InputError(os.str());
  }
  requireValidSurface(sheet, "ExtrudeLigament input sheet");
  const SurfaceReport r = analyseSurface(sheet);
  if (!r.manifold())
  {
    throw InputError("ExtrudeLigament: the input sheet has " + std::to_string(r.nonManifoldEdges) +
      " non-manifold edges; give it a manifold triangle sheet (for example LigamentSheet's output)");
  }
  if (!r.consistentlyOriented())
  {
    throw InputError("ExtrudeLigament: the input sheet is not consistently oriented (" +
      std::to_string(r.inconsistentEdges) +
      " edges disagree); orient it first (for example with Generate Surface Normals, "
      "Consistency on)");
  }
  if (r.boundaryEdges == 0)
  {
    throw InputError("ExtrudeLigament: the input is already closed; it expects an open sheet");
  }
  if (r.degenerateTriangles > 0)
  {
    throw InputError("ExtrudeLigament: the input sheet has " + std::to_string(r.degenerateTriangles) +
      " degenerate (zero-area) triangles; remove them (Clean filter) and try again");
  }
  if (opt.thickness > 0.5 * r.maxExtent())
  {
    std::ostringstream os;
    os << "ExtrudeLigament: Thickness " << opt.thickness
       << " mm is more than half the sheet's extent (" << r.maxExtent()
       << " mm); use a thinner ligament or check the units (millimetres)";
    throw InputError(os.str());
  }

  // Extrusion directions: area-weighted vertex normals, smoothed over the one-ring a few
  // times, so that a sheet made rough by snapping to a coarse bone does not fold when offset.
  std::vector<Vec3> normals = vertexNormals(sheet);
  const int n = static_cast<int>(sheet.points.size());
  {
    std::vector<std::vector<int>> ring(static_cast<std::size_t>(n));
    for (const auto& t : sheet.triangles)
    {
      for (int k = 0; k < 3; ++k)
      {
        ring[t[k]].push_back(t[(k + 1) % 3]);
        ring[t[k]].push_back(t[(k + 2) % 3]);
      }
    }
    for (int iteration = 0; iteration < opt.normalSmoothing; ++iteration)
    {
      std::vector<Vec3> next(normals.size());
      for (int i = 0; i < n; ++i)
      {
        Vec3 sum = 2.0 * normals[i];
        for (int j : ring[i])
        {
          sum += normals[j];
        }
        next[i] = sum.normalized();
      }
      normals.swap(next);
    }
  }
  // Thickness-preserving offset: where the vertex normal is tilted against its faces (at the
  // snapped contact rows the sheet is not smooth), move by t / cos so that every face keeps
  // the requested thickness along its own normal; cos is the area-weighted mean of
  // n_vertex . n_face, clamped at 0.7 (45 degrees).
  std::vector<double> stretch(static_cast<std::size_t>(n), 0.0), weight(static_cast<std::size_t>(n), 0.0);
  for (const auto& t : sheet.triangles)
  {
    const Vec3 c = (sheet.points[t[1]] - sheet.points[t[0]]).cross(sheet.points[t[2]] - sheet.points[t[0]]);
    const double a = c.norm();
    for (int k = 0; k < 3; ++k)
    {
      stretch[t[k]] += normals[t[k]].dot(c); // = a * cos
      weight[t[k]] += a;
    }
  }
  for (int i = 0; i < n; ++i)
  {
    stretch[i] = 1.0 / std::max(0.7, stretch[i] / weight[i]);
  }
  const double lo = opt.centered ? -0.5 * opt.thickness : 0.0;
  const double hi = opt.centered ? 0.5 * opt.thickness : opt.thickness;

  ExtrudedSolid out;
  out.surface.points.resize(2 * n);
  out.sourceVertex.resize(2 * n);
  out.layer.resize(2 * n);
  for (int i = 0; i < n; ++i)
  {
    out.surface.points[i] = sheet.points[i] + lo * stretch[i] * normals[i];
    out.surface.points[n + i] = sheet.points[i] + hi * stretch[i] * normals[i];
    out.sourceVertex[i] = out.sourceVertex[n + i] = i;
    out.layer[i] = 0;
    out.layer[n + i] = 1;
  }
  auto& tris = out.surface.triangles;
  tris.reserve(2 * sheet.triangles.size() + 2 * r.boundaryEdges);
  for (const auto& t : sheet.triangles)
  {
    tris.push_back({ t[0], t[2], t[1] });             // bottom, facing -normal
    tris.push_back({ n + t[0], n + t[1], n + t[2] }); // top, facing +normal
  }
  // Boundary edges, with the direction in which their single triangle traverses them.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : sheet.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      directed[{ t[k], t[(k + 1) % 3] }] += 1;
    }
  }
  for (const auto& kv : directed)
  {
    const int a = kv.first.first, b = kv.first.second;
    if (directed.count({ b, a }))
    {
      continue; // interior edge
    }
    tris.push_back({ a, b, n + b });
    tris.push_back({ a, n + b, n + a });
  }

  // The offset must not fold: every top triangle keeps the orientation of its sheet triangle.
  for (const auto& t : sheet.triangles)
  {
    const Vec3 c0 =
      (sheet.points[t[1]] - sheet.points[t[0]]).cross(sheet.points[t[2]] - sheet.points[t[0]]);
    for (int side = 0; side < 2; ++side)
    {
      const int off = side == 0 ? 0 : n;
      const Vec3& p0 = out.surface.points[off + t[0]];
      const Vec3 c1 = (out.surface.points[off + t[1]] - p0).cross(out.surface.points[off + t[2]] - p0);
      if (c0.dot(c1) <= 0)
      {
        std::ostringstream os;
        os << "ExtrudeLigament: a thickness of " << opt.thickness
           << " mm folds the offset surface where the sheet is curved more tightly than that; "
              "use a smaller Thickness or a smoother sheet";
        throw AlgorithmError(os.str());
      }
    }
  }
  return out;
}

} // namespace ligament
