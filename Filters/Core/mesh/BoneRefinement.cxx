#include "BoneRefinement.h"

#include "SpatialSearch.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <list>
#include <map>
#include <unordered_map>

namespace ligament
{

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
struct FaceInfo
{
  int nesting = -1; ///< -1 unknown, 0 outside (reachable from infinity), 1 inside
};
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

/// A point to insert, placed on a triangle.
struct Placed
{
  int vertex = -1; ///< its vertex id in the output
  Vec3 position;
  double lambda[3] = { 0, 0, 0 }; ///< barycentric in the triangle
};

/// Barycentric coordinates of q (in the plane of a, b, c).
void barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& q, double l[3])
{
  const Vec3 v0 = b - a, v1 = c - a, v2 = q - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0))
  {
    l[0] = 1;
    l[1] = l[2] = 0;
    return;
  }
  l[1] = (d11 * d20 - d01 * d21) / den;
  l[2] = (d00 * d21 - d01 * d20) / den;
  l[0] = 1 - l[1] - l[2];
}

std::uint64_t edgeKey(int a, int b, std::size_t n)
{
  return static_cast<std::uint64_t>(std::min(a, b)) * n + static_cast<std::uint64_t>(std::max(a, b));
}

/// Marks the faces of `cdt` inside the constrained boundary (CGAL's polygon-with-holes
/// recipe: flood fill from the infinite face, crossing constrained edges raises the level).
void markDomains(CDT& cdt)
{
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
  {
    f->info().nesting = -1;
  }
  std::list<CDT::Edge> border;
  auto flood = [&](CDT::Face_handle start, int level) {
    if (start->info().nesting != -1)
    {
      return;
    }
    std::list<CDT::Face_handle> queue;
    queue.push_back(start);
    while (!queue.empty())
    {
      CDT::Face_handle fh = queue.front();
      queue.pop_front();
      if (fh->info().nesting != -1)
      {
        continue;
      }
      fh->info().nesting = level;
      for (int i = 0; i < 3; ++i)
      {
        CDT::Edge e(fh, i);
        CDT::Face_handle n = fh->neighbor(i);
        if (n->info().nesting == -1)
        {
          if (cdt.is_constrained(e))
          {
            border.push_back(e);
          }
          else
          {
            queue.push_back(n);
          }
        }
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty())
  {
    CDT::Edge e = border.front();
    border.pop_front();
    CDT::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1)
    {
      flood(n, e.first->info().nesting + 1);
    }
  }
}
} // namespace

RefinedSurface insertSurfacePoints(const TriMesh& mesh, const SurfaceIndex& index,
  const std::vector<Vec3>& points, double tolerance)
{
  RefinedSurface out;
  out.mesh = mesh;
  const std::size_t n = mesh.points.size();
  // Points inside triangles and on edges (edge key -> points with their parameter along the
  // edge from its smaller vertex id).
  std::unordered_map<int, std::vector<Placed>> inside;
  std::unordered_map<std::uint64_t, std::vector<std::pair<double, Placed>>> onEdge;
  out.vertexIds.assign(points.size(), -1);

  auto addVertex = [&](const Vec3& p, const std::array<int, 3>& corners, const double l[3]) {
    const int id = static_cast<int>(out.mesh.points.size());
    out.mesh.points.push_back(p);
    out.newVertexCorners.push_back(corners);
    out.newVertexWeights.push_back({ l[0], l[1], l[2] });
    ++out.inserted;
    return id;
  };

  for (std::size_t k = 0; k < points.size(); ++k)
  {
    if (!points[k].allFinite())
    {
      throw InputError("a contact point to insert into the bone is not finite");
    }
    const SurfaceIndex::Hit hit = index.closest(points[k]);
    const auto& t = mesh.triangles[static_cast<std::size_t>(hit.triangle)];
    const Vec3 c[3] = { mesh.points[static_cast<std::size_t>(t[0])],
      mesh.points[static_cast<std::size_t>(t[1])], mesh.points[static_cast<std::size_t>(t[2])] };
    // The same point (within tolerance) as one already inserted: that vertex.
    int same = -1;
    for (std::size_t j = 0; j < k && same < 0; ++j)
    {
      if (out.vertexIds[j] >= 0 &&
        (out.mesh.points[static_cast<std::size_t>(out.vertexIds[j])] - hit.point).norm() < tolerance)
      {
        same = out.vertexIds[j];
      }
    }
    if (same >= 0)
    {
      out.vertexIds[k] = same;
      continue;
    }
    // At a vertex?
    int nearestCorner = 0;
    for (int i = 1; i < 3; ++i)
    {
      if ((c[i] - hit.point).norm() < (c[nearestCorner] - hit.point).norm())
      {
        nearestCorner = i;
      }
    }
    if ((c[nearestCorner] - hit.point).norm() < tolerance)
    {
      out.vertexIds[k] = t[static_cast<std::size_t>(nearestCorner)];
      ++out.reused;
      continue;
    }
    // On an edge?
    int edge = -1;
    double best = tolerance, param = 0;
    for (int i = 0; i < 3; ++i)
    {
      const Vec3& a = c[i];
      const Vec3& b = c[(i + 1) % 3];
      const double len2 = (b - a).squaredNorm();
      const double s = len2 > 0 ? std::clamp((hit.point - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      const double d = (a + s * (b - a) - hit.point).norm();
      if (d < best)
      {
        best = d;
        edge = i;
        param = s;
      }
    }
    Placed p;
    if (edge >= 0)
    {
      const int va = t[static_cast<std::size_t>(edge)], vb = t[static_cast<std::size_t>((edge + 1) % 3)];
      p.position = c[edge] + param * (c[(edge + 1) % 3] - c[edge]);
      double l[3] = { 0, 0, 0 };
      l[edge] = 1 - param;
      l[(edge + 1) % 3] = param;
      p.vertex = addVertex(p.position, t, l);
      // parameter from the smaller vertex id, so both triangles of the edge agree
      onEdge[edgeKey(va, vb, n)].emplace_back(va < vb ? param : 1 - param, p);
    }
    else
    {
      p.position = hit.point;
      barycentric(c[0], c[1], c[2], hit.point, p.lambda);
      p.vertex = addVertex(p.position, t, p.lambda);
      inside[hit.triangle].push_back(p);
    }
    out.vertexIds[k] = p.vertex;
  }
  if (out.inserted == 0)
  {
    out.parentTriangle.resize(mesh.triangles.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    {
      out.parentTriangle[i] = static_cast<int>(i);
    }
    return out;
  }

  // The triangles to re-triangulate: those with points inside or on one of their edges.
  std::vector<char> affected(mesh.triangles.size(), 0);
  for (const auto& kv : inside)
  {
    affected[static_cast<std::size_t>(kv.first)] = 1;
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
  {
    const auto& t = mesh.triangles[i];
    for (int e = 0; e < 3; ++e)
    {
      if (onEdge.count(edgeKey(t[static_cast<std::size_t>(e)], t[static_cast<std::size_t>((e + 1) % 3)], n)))
      {
        affected[i] = 1;
      }
    }
  }
  for (auto& kv : onEdge)
  {
    std::sort(kv.second.begin(), kv.second.end(),
      [](const auto& x, const auto& y) { return x.first < y.first; });
  }

  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(mesh.triangles.size() + 2 * static_cast<std::size_t>(out.inserted) + 8);
  out.parentTriangle.clear();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
  {
    const auto& t = mesh.triangles[i];
    if (!affected[i])
    {
      triangles.push_back(t);
      out.parentTriangle.push_back(static_cast<int>(i));
      continue;
    }
    const Vec3 c0 = mesh.points[static_cast<std::size_t>(t[0])];
    const Vec3 c1 = mesh.points[static_cast<std::size_t>(t[1])];
    const Vec3 c2 = mesh.points[static_cast<std::size_t>(t[2])];
    Vec3 nrm = (c1 - c0).cross(c2 - c0);
    if (!(nrm.norm() > 0))
    {
      // A degenerate triangle (zero area) cannot have received points inside; its edges'
      // points belong to its neighbours: leave it out.
      continue;
    }
    nrm.normalize();
    const Vec3 u = (c1 - c0).normalized();
    const Vec3 v = nrm.cross(u);
    auto local = [&](const Vec3& p) { return K::Point_2((p - c0).dot(u), (p - c0).dot(v)); };
    CDT cdt;
    // The boundary: corners and the points on the edges, in order.
    std::vector<CDT::Vertex_handle> boundary;
    for (int e = 0; e < 3; ++e)
    {
      const int a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)];
      auto vh = cdt.insert(local(mesh.points[static_cast<std::size_t>(a)]));
      vh->info() = a;
      boundary.push_back(vh);
      const auto it = onEdge.find(edgeKey(a, b, n));
      if (it == onEdge.end())
      {
        continue;
      }
      std::vector<std::pair<double, Placed>> along = it->second;
      if (a > b)
      {
        std::reverse(along.begin(), along.end()); // from a to b
      }
      for (const auto& [s, p] : along)
      {
        auto h = cdt.insert(local(p.position));
        h->info() = p.vertex;
        boundary.push_back(h);
      }
    }
    for (std::size_t k = 0; k < boundary.size(); ++k)
    {
      const auto a = boundary[k], b = boundary[(k + 1) % boundary.size()];
      if (a != b)
      {
        cdt.insert_constraint(a, b);
      }
    }
    const auto in = inside.find(static_cast<int>(i));
    if (in != inside.end())
    {
      for (const Placed& p : in->second)
      {
        // a new vertex: points within the tolerance of each other, of a corner or of an edge
        // were merged or moved onto it above
        cdt.insert(local(p.position))->info() = p.vertex;
      }
    }
    markDomains(cdt);
    int made = 0;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    {
      if (f->info().nesting % 2 != 1)
      {
        continue;
      }
      std::array<int, 3> tri{ f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info() };
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      {
        continue;
      }
      triangles.push_back(tri); // counter-clockwise in (u, v): the original orientation
      out.parentTriangle.push_back(static_cast<int>(i));
      ++made;
    }
    if (made == 0)
    {
      throw AlgorithmError("inserting contact points into the bone: triangle " +
        std::to_string(i) + " could not be re-triangulated");
    }
  }
  out.mesh.triangles = std::move(triangles);
  return out;
}

} // namespace ligament
