#include "Extrusion.h"

#include "LigamentSheet.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <sstream>

namespace ligament
{

namespace
{
/// The bone's outward normal at a point on (or near) it: of its closest triangle.
Vec3 boneNormal(const Bone& bone, const Vec3& p)
{
  const SurfaceIndex::Hit hit = bone.surface().closest(p);
  const auto& t = bone.mesh().triangles[static_cast<std::size_t>(hit.triangle)];
  const Vec3 m = (bone.mesh().points[t[1]] - bone.mesh().points[t[0]])
                   .cross(bone.mesh().points[t[2]] - bone.mesh().points[t[0]]);
  return m.norm() > 0 ? Vec3(m.normalized()) : Vec3(Vec3::Zero());
}

/// Graph distances (edge lengths) over the sheet from the vertices with contact == c.
std::vector<double> distanceFrom(const TriMesh& sheet, const std::vector<int>& contact, int c)
{
  const std::size_t n = sheet.points.size();
  std::vector<std::vector<int>> ring(n);
  for (const auto& t : sheet.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ring[static_cast<std::size_t>(t[k])].push_back(t[(k + 1) % 3]);
      ring[static_cast<std::size_t>(t[k])].push_back(t[(k + 2) % 3]);
    }
  }
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (contact[i] == c)
    {
      d[i] = 0;
      queue.push({ 0.0, static_cast<int>(i) });
    }
  }
  while (!queue.empty())
  {
    const auto [di, i] = queue.top();
    queue.pop();
    if (di > d[static_cast<std::size_t>(i)])
    {
      continue;
    }
    for (const int j : ring[static_cast<std::size_t>(i)])
    {
      const double dj = di + (sheet.points[static_cast<std::size_t>(j)] - sheet.points[static_cast<std::size_t>(i)]).norm();
      if (dj < d[static_cast<std::size_t>(j)])
      {
        d[static_cast<std::size_t>(j)] = dj;
        queue.push({ dj, j });
      }
    }
  }
  return d;
}

/// The conforming step of extrudeSheet (see there) and its fold check. `atSheet[v]`: solid
/// vertex v is its sheet vertex itself (offset 0).
void conformAndCheck(const TriMesh& sheet, const ExtrusionOptions& opt,
  const std::vector<Vec3>& offset, const std::vector<char>& atSheet, int n, ExtrudedSolid& out)
{
  const bool bones = opt.boneA && opt.boneB;
  if (bones)
  {
    out.footprintVertexId.assign(out.surface.points.size(), -1);
    out.contactOnBone.assign(out.surface.points.size(), 0);
    const Bone* bone[2] = { opt.boneA, opt.boneB };
    std::vector<Vec3> footprint[2];
    std::vector<int> footprintOf[2];
    for (int i = 0; i < n; ++i)
    {
      const int c = opt.contact[static_cast<std::size_t>(i)];
      if (c != 1 && c != 2)
      {
        continue;
      }
      for (const int v : { i, n + i })
      {
        if (atSheet[static_cast<std::size_t>(v)])
        {
          out.contactOnBone[static_cast<std::size_t>(v)] = 1; // the sheet's contact vertex
        }
      }
      if (!out.footprint)
      {
        continue;
      }
      // The other layer's vertex: laid onto the bone, the thickness along its surface.
      const int v = atSheet[static_cast<std::size_t>(i)] ? n + i : i;
      if (atSheet[static_cast<std::size_t>(v)])
      {
        continue; // centred: neither layer is the sheet
      }
      const Vec3& p = sheet.points[static_cast<std::size_t>(i)];
      const Vec3 d = offset[static_cast<std::size_t>(v)];
      const Vec3 m = boneNormal(*bone[c - 1], p);
      Vec3 along = d - d.dot(m) * m;
      if (along.norm() < 0.2 * d.norm())
      {
        continue; // the sheet leaves the bone along its normal: the offset stays outside
      }
      along *= d.norm() / along.norm();
      const Vec3 q = bone[c - 1]->surface().closest(p + along).point;
      if ((q - p).norm() < 0.5 * d.norm())
      {
        continue; // a sharp crest: the surface turns away within the thickness; keep the offset
      }
      footprint[c - 1].push_back(q);
      footprintOf[c - 1].push_back(v);
    }
    for (int b = 0; b < 2; ++b)
    {
      RefinedSurface& refined = b == 0 ? out.refinedA : out.refinedB;
      refined = insertSurfacePoints(bone[b]->mesh(), bone[b]->surface(), footprint[b], 0.02);
      for (std::size_t k = 0; k < footprintOf[b].size(); ++k)
      {
        const std::size_t v = static_cast<std::size_t>(footprintOf[b][k]);
        const int id = refined.vertexIds[k];
        out.surface.points[v] = refined.mesh.points[static_cast<std::size_t>(id)];
        out.footprintVertexId[v] = id;
        out.contactOnBone[v] = 1;
      }
    }
    // Any other vertex inside a bone: pulled back towards its sheet vertex (which lies outside
    // both bones) until it is outside, so that the solid keeps its shape and does not fold.
    for (std::size_t v = 0; v < out.surface.points.size(); ++v)
    {
      if (atSheet[v] || out.contactOnBone[v])
      {
        continue;
      }
      const Vec3& p = sheet.points[static_cast<std::size_t>(out.sourceVertex[v])];
      for (const Bone* b : bone)
      {
        Vec3& x = out.surface.points[v];
        if (!b->contains(x, 0.0))
        {
          continue;
        }
        double lo = 0.0, hi = 1.0; // p + lo (x - p) outside, p + hi (x - p) inside
        const Vec3 from = x;
        for (int k = 0; k < 30; ++k)
        {
          const double mid = 0.5 * (lo + hi);
          (b->contains(p + mid * (from - p), 0.0) ? hi : lo) = mid;
        }
        x = p + lo * (from - p);
        ++out.movedOntoBone;
      }
    }
  }

  // No degenerate triangle (a footprint or a pulled-back vertex in line with its neighbours).
  for (const auto& t : out.surface.triangles)
  {
    const Vec3& p0 = out.surface.points[static_cast<std::size_t>(t[0])];
    const double area2 = (out.surface.points[static_cast<std::size_t>(t[1])] - p0)
                           .cross(out.surface.points[static_cast<std::size_t>(t[2])] - p0).norm();
    if (!(area2 > 1e-6 * opt.thickness * opt.thickness))
    {
      throw AlgorithmError("ExtrudeLigament: the solid has a degenerate triangle where it meets "
                           "a bone; use a smoother, finer sheet or a smaller Thickness");
    }
  }
  // The offset must not fold: every layer triangle keeps the orientation of its sheet triangle.
  // (and, conformed to bones, the solid must not intersect itself)
  if (bones && selfIntersects(out.surface))
  {
    throw AlgorithmError("ExtrudeLigament: where it meets a bone, the solid would intersect "
                         "itself; use a smoother, finer sheet or a smaller Thickness");
  }
  for (const auto& t : sheet.triangles)
  {
    const Vec3 c0 =
      (sheet.points[t[1]] - sheet.points[t[0]]).cross(sheet.points[t[2]] - sheet.points[t[0]]);
    for (int side = 0; side < 2; ++side)
    {
      const int off = side == 0 ? 0 : n;
      const Vec3& p0 = out.surface.points[static_cast<std::size_t>(off + t[0])];
      const Vec3 c1 = (out.surface.points[static_cast<std::size_t>(off + t[1])] - p0)
                        .cross(out.surface.points[static_cast<std::size_t>(off + t[2])] - p0);
      if (c0.dot(c1) <= 0)
      {
        std::ostringstream os;
        os << "ExtrudeLigament: a thickness of " << opt.thickness
           << " mm folds the offset surface where the sheet is curved more tightly than that"
           << (bones ? " or where it runs close to a bone" : "")
           << "; use a smaller Thickness or a smoother sheet";
        throw AlgorithmError(os.str());
      }
    }
  }
}

/// The realised thickness (ExtrudedSolid::thicknessMedian ...): distances from the top
/// layer's vertices to the bottom layer's surface, where neither was changed by conforming.
void measureThickness(const TriMesh& sheet, int n, const ExtrudedSolid& offsetOnly,
  ExtrudedSolid& out)
{
  TriMesh bottom = sheet;
  for (int i = 0; i < n; ++i)
  {
    bottom.points[static_cast<std::size_t>(i)] = out.surface.points[static_cast<std::size_t>(i)];
  }
  const SurfaceIndex index(bottom);
  std::vector<double> d;
  for (int i = 0; i < n; ++i)
  {
    const std::size_t top = static_cast<std::size_t>(n + i), low = static_cast<std::size_t>(i);
    if ((out.surface.points[top] - offsetOnly.surface.points[top]).norm() > 1e-12 ||
      (out.surface.points[low] - offsetOnly.surface.points[low]).norm() > 1e-12)
    {
      continue; // a footprint or moved out of a bone
    }
    d.push_back(index.closest(out.surface.points[top]).distance);
  }
  if (d.empty())
  {
    return;
  }
  std::sort(d.begin(), d.end());
  out.thicknessMedian = d[d.size() / 2];
  out.thicknessMin = d.front();
  out.thicknessMax = d.back();
}
} // namespace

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
  const bool bones = opt.boneA || opt.boneB;
  if (bones && (!opt.boneA || !opt.boneB || opt.contact.size() != sheet.points.size()))
  {
    throw InputError("ExtrudeLigament: give both bones (BoneA and BoneB) and the sheet's "
                     "BoneContact array, or neither");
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

  // Where the sheet lies within the thickness: bottom = p + a t n, top = p + (a + 1) t n,
  // a in [-1, 0]. Centred: a = -1/2. Otherwise a = 0 (the sheet is the bottom face); with
  // bones, the solid goes to the side of the sheet away from each bone's interior: at a
  // bone whose outward normal the sheet normal points away from, a = -1 (the sheet is the
  // top face there), and a varies linearly from one bone to the other along the sheet
  // (graph distance to the two contact lines).
  std::vector<double> a(static_cast<std::size_t>(n), opt.centered ? -0.5 : 0.0);
  if (bones && !opt.centered)
  {
    double side[2] = { 0, 0 };
    const Bone* bone[2] = { opt.boneA, opt.boneB };
    for (int i = 0; i < n; ++i)
    {
      const int c = opt.contact[static_cast<std::size_t>(i)];
      if (c == 1 || c == 2)
      {
        side[c - 1] += normals[static_cast<std::size_t>(i)].dot(boneNormal(*bone[c - 1], sheet.points[static_cast<std::size_t>(i)]));
      }
    }
    const double aA = side[0] >= 0 ? 0.0 : -1.0, aB = side[1] >= 0 ? 0.0 : -1.0;
    if (aA != aB)
    {
      const std::vector<double> dA = distanceFrom(sheet, opt.contact, 1);
      const std::vector<double> dB = distanceFrom(sheet, opt.contact, 2);
      for (int i = 0; i < n; ++i)
      {
        const double da = dA[static_cast<std::size_t>(i)], db = dB[static_cast<std::size_t>(i)];
        const bool ok = std::isfinite(da) && std::isfinite(db) && da + db > 0;
        const double v = ok ? da / (da + db) : 0.5;
        a[static_cast<std::size_t>(i)] = (1 - v) * aA + v * aB;
        // The two layers are offsets of the sheet shifted by a t along the normal: where a
        // changes along the sheet (by 1 over the fibre length dA + dB) they tilt against it by
        // atan(t / (dA + dB)), and are that much nearer each other; the step makes up for it.
        if (ok)
        {
          const double g = opt.thickness / (da + db);
          stretch[static_cast<std::size_t>(i)] *= std::sqrt(1.0 + g * g);
        }
      }
    }
    else
    {
      std::fill(a.begin(), a.end(), aA);
    }
  }

  ExtrudedSolid out;
  out.surface.points.resize(2 * n);
  out.sourceVertex.resize(2 * n);
  out.layer.resize(2 * n);
  std::vector<Vec3> offset(2 * static_cast<std::size_t>(n));
  std::vector<char> atSheet(2 * static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i)
  {
    const std::size_t u = static_cast<std::size_t>(i);
    const Vec3 step = opt.thickness * stretch[u] * normals[u];
    offset[u] = a[u] * step;
    offset[u + static_cast<std::size_t>(n)] = (a[u] + 1.0) * step;
    atSheet[u] = a[u] == 0.0;
    atSheet[u + static_cast<std::size_t>(n)] = a[u] == -1.0;
    out.surface.points[u] = sheet.points[u] + offset[u];
    out.surface.points[u + static_cast<std::size_t>(n)] = sheet.points[u] + offset[u + static_cast<std::size_t>(n)];
    out.sourceVertex[u] = out.sourceVertex[u + static_cast<std::size_t>(n)] = i;
    out.layer[u] = 0;
    out.layer[u + static_cast<std::size_t>(n)] = 1;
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
    const int p = kv.first.first, q = kv.first.second;
    if (directed.count({ q, p }))
    {
      continue; // interior edge
    }
    tris.push_back({ p, q, n + q });
    tris.push_back({ p, n + q, n + p });
  }

  // Conforming to the bones (the insertion footprints, no vertex inside a bone), then the
  // fold check; when the footprints fold the offset surface (a strongly sheared sheet), the
  // solid is made without them (the other layer's contact vertices are then not on the bone).
  const ExtrudedSolid offsetOnly = out;
  for (const bool withFootprint : { true, false })
  {
    out = offsetOnly;
    out.footprint = withFootprint && bones && !opt.centered;
    try
    {
      conformAndCheck(sheet, opt, offset, atSheet, n, out);
      measureThickness(sheet, n, offsetOnly, out);
      return out;
    }
    catch (const AlgorithmError&)
    {
      if (!out.footprint)
      {
        throw;
      }
    }
  }
  return out;
}

} // namespace ligament
