#include "MeshChecks.h"
#include "MeshEdges.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <unordered_map>

namespace ligament
{

bool selfIntersects(const TriMesh& m)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  SM sm;
  std::vector<SM::Vertex_index> vh;
  vh.reserve(m.points.size());
  for (const auto& p : m.points)
  {
    vh.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  }
  for (const auto& t : m.triangles)
  {
    if (sm.add_face(vh[static_cast<std::size_t>(t[0])], vh[static_cast<std::size_t>(t[1])],
          vh[static_cast<std::size_t>(t[2])]) == SM::null_face())
    {
      return true; // not a manifold surface: treated as intersecting
    }
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

double surfaceArea(const TriMesh& m)
{
  double a = 0;
  for (const auto& t : m.triangles)
  {
    a += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  }
  return a;
}

double signedVolume(const TriMesh& m)
{
  double v = 0;
  for (const auto& t : m.triangles)
  {
    v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
  }
  return v;
}

SurfaceReport analyseSurface(const TriMesh& m)
{
  SurfaceReport r;
  r.points = m.points.size();
  r.triangles = m.triangles.size();
  if (!m.points.empty())
  {
    r.boundsMin = r.boundsMax = m.points[0];
    for (const auto& p : m.points)
    {
      r.boundsMin = r.boundsMin.cwiseMin(p);
      r.boundsMax = r.boundsMax.cwiseMax(p);
    }
  }
  // For each undirected edge: number of triangles, and the sum of +1/-1 for the direction
  // in which each triangle traverses it (0 for a consistently oriented interior edge).
  struct EdgeUse
  {
    int count = 0;
    int direction = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(m.triangles.size() * 2);
  const int n = static_cast<int>(m.points.size());
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (t[k] < 0 || t[k] >= n)
      {
        throw InputError("triangle references vertex " + std::to_string(t[k]) +
          " but the mesh has " + std::to_string(n) + " vertices");
      }
    }
    const Vec3 c = (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(c.norm() > 0))
    {
      ++r.degenerateTriangles;
    }
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b)
      {
        continue;
      }
      auto& e = edges[edgeKey(a, b)];
      ++e.count;
      e.direction += (a < b) ? 1 : -1;
    }
  }
  for (const auto& kv : edges)
  {
    if (kv.second.count == 1)
    {
      ++r.boundaryEdges;
    }
    else if (kv.second.count > 2)
    {
      ++r.nonManifoldEdges;
    }
    else if (kv.second.direction != 0)
    {
      ++r.inconsistentEdges;
    }
  }
  r.area = surfaceArea(m);
  r.signedVolume = signedVolume(m);
  return r;
}

void requireFinitePoints(const std::vector<Vec3>& points, const std::string& what)
{
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (!points[i].allFinite())
    {
      std::ostringstream os;
      os << what << ": point " << i << " has a non-finite coordinate (NaN or Inf); "
         << "clean the mesh (for example remove or fix the point) and try again";
      throw InputError(os.str());
    }
  }
}

void requireValidSurface(const TriMesh& m, const std::string& what)
{
  if (m.points.empty() || m.triangles.empty())
  {
    throw InputError(what + " is empty (" + std::to_string(m.points.size()) + " points, " +
      std::to_string(m.triangles.size()) +
      " triangles): connect a triangle surface mesh to this input");
  }
  requireFinitePoints(m.points, what);
  SurfaceReport r;
  try
  {
    r = analyseSurface(m);
  }
  catch (const InputError& e)
  {
    throw InputError(what + ": " + e.what());
  }
  if (r.degenerateTriangles == r.triangles)
  {
    throw InputError(what + ": all " + std::to_string(r.triangles) +
      " triangles are degenerate (zero area): the surface has no usable geometry");
  }
}

void requireTriangleIndices(const TriMesh& m, const std::string& what)
{
  const int n = static_cast<int>(m.points.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int v = m.triangles[t][k];
      if (v < 0 || v >= n)
      {
        throw InputError(what + ": triangle " + std::to_string(t) + " references vertex " +
          std::to_string(v) + " but there are " + std::to_string(n) +
          " vertices; the mesh is corrupt, re-export it");
      }
    }
  }
}

void requireMillimetreCoordinates(const std::vector<Vec3>& points, const std::string& what)
{
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (points[i].cwiseAbs().maxCoeff() > kMaxCoordinateMM)
    {
      std::ostringstream os;
      os << what << ": point " << i << " is at (" << points[i].x() << ", " << points[i].y()
         << ", " << points[i].z() << "), more than " << kMaxCoordinateMM
         << " mm (1 km) from the origin; the mesh is not in millimetres of a patient frame "
         << "(or is corrupt). Scale or move it to millimetres near the origin and try again";
      throw InputError(os.str());
    }
  }
}

void requireMillimetreExtent(double extent, const std::string& what)
{
  if (extent > kMaxBoneExtentMM)
  {
    std::ostringstream os;
    os << what << ": the bone is " << extent << " units long in its largest extent, larger "
       << "than any bone in millimetres (limit " << kMaxBoneExtentMM << " mm): not a bone in "
       << "millimetres; this looks like micrometres (scale by 0.001) or a wrong scale factor. "
       << "Scale the mesh to millimetres and try again";
    throw InputError(os.str());
  }
  if (extent < kMinBoneExtentMM)
  {
    std::ostringstream os;
    // below 1 unit no bone is in centimetres: only the metre factor is advised
    const char* factor = extent < 1.0 ? "x1000 (metres)" : "x10 (centimetres) or x1000 (metres)";
    os << what << ": the bone is only " << extent
       << " units long in its largest extent; LigamentModeling works in millimetres and "
       << "this looks like metres (scale by 1000) or centimetres (scale by 10). Scale the mesh "
       << factor << " (for example with the Transform filter) and try again";
    throw InputError(os.str());
  }
}

SurfaceReport requireBoneSurface(
  const TriMesh& bone, const std::string& what, std::vector<std::string>* warnings)
{
  // coordinates first: far from the origin, float32 coordinates round to the same values and
  // every triangle looks degenerate, which would hide the real problem
  requireMillimetreCoordinates(bone.points, what);
  requireValidSurface(bone, what);
  SurfaceReport r = analyseSurface(bone);
  requireMillimetreExtent(r.maxExtent(), what);
  if (warnings)
  {
    if (r.boundaryEdges > 0)
    {
      warnings->push_back(what + " is open (" + std::to_string(r.boundaryEdges) +
        " boundary edges); accepted, ligament vertices are still projected onto it");
    }
    if (r.nonManifoldEdges > 0)
    {
      warnings->push_back(what + " has " + std::to_string(r.nonManifoldEdges) +
        " non-manifold edges; accepted, ligament vertices are still projected onto it");
    }
  }
  return r;
}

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

} // namespace ligament
