// Bone preparation, the mesh steps: repair (components, spikes, orientation, holes,
// self-intersections: repairMesh) and resolution (remeshing or simplification:
// changeResolution). The preparation as a whole: BonePreparation.cxx.
#include "BonePreparation.h"
#include "BonePreparationSteps.h"

#include "BoneAxis.h"
#include "MeshChecks.h"
#include "MeshEdges.h"
#include "Similarity.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <unordered_map>

namespace ligament
{

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

using bone_detail::extentAlong;
using bone_detail::fmt;
using bone_detail::reportProgress;

SurfaceMesh toSurfaceMesh(const TriMesh& m)
{
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(m.points.size());
  for (const auto& p : m.points)
  {
    v.push_back(sm.add_vertex(Point(p.x(), p.y(), p.z())));
  }
  for (const auto& t : m.triangles)
  {
    if (sm.add_face(v[t[0]], v[t[1]], v[t[2]]) == SurfaceMesh::null_face())
    {
      throw AlgorithmError("internal: a repaired triangle could not be added to the CGAL mesh "
        "(non-manifold); please report this mesh");
    }
  }
  return sm;
}

TriMesh toTriMesh(SurfaceMesh& sm)
{
  sm.collect_garbage();
  TriMesh m;
  m.points.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices())
  {
    const Point& p = sm.point(v);
    m.points.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces())
  {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
    {
      if (k < 3)
      {
        t[static_cast<std::size_t>(k)] = static_cast<int>(v.idx());
      }
      ++k;
    }
    if (k != 3)
    {
      throw AlgorithmError("internal: a non-triangular face after repair; please report this mesh");
    }
    m.triangles.push_back(t);
  }
  return m;
}

/// Union-find components of triangles sharing a vertex.
std::vector<int> triangleComponents(const TriMesh& m, int& count)
{
  std::vector<int> parent(m.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
    {
      parent[static_cast<std::size_t>(x)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  for (const auto& t : m.triangles)
  {
    const int a = find(t[0]);
    parent[static_cast<std::size_t>(find(t[1]))] = a;
    parent[static_cast<std::size_t>(find(t[2]))] = a;
  }
  std::unordered_map<int, int> id;
  std::vector<int> comp(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
  {
    const int r = find(m.triangles[i][0]);
    auto it = id.emplace(r, static_cast<int>(id.size())).first;
    comp[i] = it->second;
  }
  count = static_cast<int>(id.size());
  return comp;
}

/// Drops unused points and renumbers the triangles.
void compactPoints(TriMesh& m)
{
  std::vector<int> map(m.points.size(), -1);
  std::vector<Vec3> pts;
  for (auto& t : m.triangles)
  {
    for (int& v : t)
    {
      int& n = map[static_cast<std::size_t>(v)];
      if (n < 0)
      {
        n = static_cast<int>(pts.size());
        pts.push_back(m.points[static_cast<std::size_t>(v)]);
      }
      v = n;
    }
  }
  m.points = std::move(pts);
}

std::size_t removeSmallComponents(TriMesh& m, std::size_t& removedFaces)
{
  int count = 0;
  const std::vector<int> comp = triangleComponents(m, count);
  if (count <= 1)
  {
    return 0;
  }
  std::vector<std::size_t> size(static_cast<std::size_t>(count), 0);
  for (int c : comp)
  {
    ++size[static_cast<std::size_t>(c)];
  }
  const std::size_t largest = *std::max_element(size.begin(), size.end());
  const double keep = 0.05 * static_cast<double>(largest);
  std::vector<std::array<int, 3>> kept;
  std::size_t removed = 0;
  for (std::size_t c = 0; c < size.size(); ++c)
  {
    if (static_cast<double>(size[c]) < keep)
    {
      ++removed;
      removedFaces += size[c];
    }
  }
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
  {
    if (!(static_cast<double>(size[static_cast<std::size_t>(comp[i])]) < keep))
    {
      kept.push_back(m.triangles[i]);
    }
  }
  m.triangles = std::move(kept);
  compactPoints(m);
  return removed;
}

/// Moves spike vertices (far off the centroid of their one-ring compared with the ring's
/// size) onto that centroid. Boundary vertices are left alone (their ring is open).
std::size_t removeSpikes(TriMesh& m, double factor)
{
  std::vector<std::vector<int>> ring(m.points.size());
  std::unordered_map<std::uint64_t, int> edgeUse;
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      ring[static_cast<std::size_t>(a)].push_back(b);
      ring[static_cast<std::size_t>(b)].push_back(a);
      ++edgeUse[edgeKey(a, b)];
    }
  }
  std::vector<bool> boundary(m.points.size(), false);
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (edgeUse[edgeKey(a, b)] != 2)
      {
        boundary[static_cast<std::size_t>(a)] = boundary[static_cast<std::size_t>(b)] = true;
      }
    }
  }
  std::size_t moved = 0;
  for (std::size_t v = 0; v < m.points.size(); ++v)
  {
    auto& r = ring[v];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    if (boundary[v] || r.size() < 3)
    {
      continue;
    }
    Vec3 c = Vec3::Zero();
    for (int n : r)
    {
      c += m.points[static_cast<std::size_t>(n)];
    }
    c /= static_cast<double>(r.size());
    double spread = 0;
    for (int n : r)
    {
      spread += (m.points[static_cast<std::size_t>(n)] - c).norm();
    }
    spread /= static_cast<double>(r.size());
    if (spread > 0 && (m.points[v] - c).norm() > factor * spread)
    {
      m.points[v] = c;
      ++moved;
    }
  }
  return moved;
}

/// Flips every connected component whose signed volume about its own centroid is negative
/// (inward). For a closed component that is its enclosed volume; for an open tube (a cut
/// shaft) the sign still tells outward from inward.
std::size_t orientOutward(TriMesh& m)
{
  int count = 0;
  const std::vector<int> comp = triangleComponents(m, count);
  std::vector<Vec3> centre(static_cast<std::size_t>(count), Vec3::Zero());
  std::vector<double> weight(static_cast<std::size_t>(count), 0.0);
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
  {
    const auto& t = m.triangles[i];
    const Vec3& a = m.points[static_cast<std::size_t>(t[0])];
    const Vec3& b = m.points[static_cast<std::size_t>(t[1])];
    const Vec3& c = m.points[static_cast<std::size_t>(t[2])];
    const double w = 0.5 * (b - a).cross(c - a).norm();
    centre[static_cast<std::size_t>(comp[i])] += w * (a + b + c) / 3.0;
    weight[static_cast<std::size_t>(comp[i])] += w;
  }
  std::vector<double> volume(static_cast<std::size_t>(count), 0.0);
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
  {
    const std::size_t k = static_cast<std::size_t>(comp[i]);
    const Vec3 o = weight[k] > 0 ? Vec3(centre[k] / weight[k]) : Vec3::Zero();
    const auto& t = m.triangles[i];
    volume[k] += (m.points[static_cast<std::size_t>(t[0])] - o)
                   .dot((m.points[static_cast<std::size_t>(t[1])] - o)
                          .cross(m.points[static_cast<std::size_t>(t[2])] - o)) / 6.0;
  }
  std::size_t flipped = 0;
  for (double v : volume)
  {
    flipped += v < 0 ? 1 : 0;
  }
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
  {
    if (volume[static_cast<std::size_t>(comp[i])] < 0)
    {
      std::swap(m.triangles[i][1], m.triangles[i][2]);
    }
  }
  return flipped;
}

std::size_t countSelfIntersections(SurfaceMesh& sm)
{
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
  return pairs.size();
}

double meanEdgeLength(const TriMesh& m)
{
  double sum = 0;
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      sum += (m.points[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])] -
               m.points[static_cast<std::size_t>(t[static_cast<std::size_t>((k + 1) % 3)])])
               .norm();
    }
  }
  return m.triangles.empty() ? 0.0 : sum / (3.0 * static_cast<double>(m.triangles.size()));
}

} // namespace

RepairReport repairMesh(TriMesh& mesh, const RepairOptions& o, const ProgressFn& progress)
{
  RepairReport r;
  // 1. Polygon soup: merge duplicate points, drop triangles with a repeated vertex, merge
  //    duplicate triangles (either orientation), drop unused points.
  std::vector<Point> points;
  points.reserve(mesh.points.size());
  for (const auto& p : mesh.points)
  {
    points.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
  {
    polygons.push_back({ static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
      static_cast<std::size_t>(t[2]) });
  }
  r.mergedPoints = PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
  const std::size_t before = polygons.size();
  polygons.erase(std::remove_if(polygons.begin(), polygons.end(),
                   [&](const std::vector<std::size_t>& p) {
                     return p[0] == p[1] || p[1] == p[2] || p[0] == p[2] ||
                       CGAL::collinear(points[p[0]], points[p[1]], points[p[2]]);
                   }),
    polygons.end());
  r.degenerateFaces = before - polygons.size();
  r.duplicateFaces = PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons);
  r.isolatedPoints = PMP::remove_isolated_points_in_polygon_soup(points, polygons);
  if (polygons.empty())
  {
    throw InputError("PrepareBone: no usable triangle is left after removing degenerate and "
      "duplicate triangles; the input has no surface to prepare");
  }
  reportProgress(progress, 0.2);
  // 2. Consistent orientation; non-manifold edges and vertices are cut apart by duplicating
  //    their points.
  const std::size_t pointsBefore = points.size();
  PMP::orient_polygon_soup(points, polygons);
  r.nonManifoldSplits = points.size() - pointsBefore;
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  // 3. Stitch border edges that meet (also those the orientation cut apart, where stitching
  //    keeps the surface manifold), then non-manifold vertices left by stitching.
  r.stitchedEdges = PMP::stitch_borders(sm);
  r.nonManifoldSplits += PMP::duplicate_non_manifold_vertices(sm);
  reportProgress(progress, 0.4);
  TriMesh m = toTriMesh(sm);
  // 4. Small pieces, spikes, outward orientation.
  if (o.removeSmallComponents)
  {
    r.removedComponents = removeSmallComponents(m, r.removedComponentFaces);
  }
  if (o.removeSpikes)
  {
    r.spikes = removeSpikes(m, o.spikeFactor);
  }
  r.reorientedComponents = orientOutward(m);
  reportProgress(progress, 0.6);
  // 5. Openings: holes are filled (HolesOnly, All), cuts only with All.
  {
    const PrincipalAxes pa = principalAxes(m, "bone");
    const auto w = extentAlong(m.points, pa.axes.col(1).normalized());
    const std::vector<BoundaryLoop> loops = boundaryLoops(m, w.second - w.first);
    SurfaceMesh filled = toSurfaceMesh(m);
    for (const auto& l : loops)
    {
      (l.cut ? r.cuts : r.holesLeft) += 1;
      const bool fill = o.fillHoles == HoleFilling::All ||
        (o.fillHoles == HoleFilling::HolesOnly && !l.cut);
      if (!fill)
      {
        continue;
      }
      // The loop runs along border halfedges v[i] -> v[i+1] (see boundaryLoops).
      const auto h = CGAL::halfedge(SurfaceMesh::Vertex_index(static_cast<std::uint32_t>(l.vertices[0])),
        SurfaceMesh::Vertex_index(static_cast<std::uint32_t>(l.vertices[1])), filled);
      if (!h.second || !filled.is_border(h.first))
      {
        continue;
      }
      std::vector<SurfaceMesh::Face_index> newFaces;
      std::vector<SurfaceMesh::Vertex_index> newVertices;
      PMP::triangulate_and_refine_hole(
        filled, h.first, std::back_inserter(newFaces), std::back_inserter(newVertices));
      if (!newFaces.empty())
      {
        if (l.cut)
        {
          r.filledCuts.push_back(l);
        }
        (l.cut ? r.cutsFilled : r.holesFilled) += 1;
        (l.cut ? r.cuts : r.holesLeft) -= 1;
      }
    }
    if (r.holesFilled + r.cutsFilled > 0)
    {
      m = toTriMesh(filled);
    }
    r.selfIntersections = countSelfIntersections(filled);
  }
  reportProgress(progress, 1.0);
  if (m.triangles.empty())
  {
    throw InputError("PrepareBone: nothing is left of the surface after repair");
  }
  mesh = std::move(m);
  return r;
}

ResolutionReport changeResolution(TriMesh& mesh, const ResolutionOptions& o, const ProgressFn& progress)
{
  ResolutionReport r;
  r.pointsBefore = mesh.points.size();
  if (o.method == ResolutionMethod::Keep)
  {
    r.method = "kept";
    r.pointsAfter = r.pointsBefore;
    r.edgeLength = meanEdgeLength(mesh);
    return r;
  }
  if (!(o.targetEdgeLength >= 0) || !std::isfinite(o.targetEdgeLength))
  {
    throw InputError("PrepareBone: TargetEdgeLength must be >= 0 mm (0: use TargetVertices), got " +
      fmt(o.targetEdgeLength));
  }
  if (o.targetEdgeLength == 0 && (o.targetVertices < 100 || o.targetVertices > 2000000))
  {
    throw InputError("PrepareBone: TargetVertices must be between 100 and 2000000, got " +
      std::to_string(o.targetVertices));
  }
  if (!(o.tolerance > 0))
  {
    throw InputError("PrepareBone: Tolerance must be a positive distance (mm), got " + fmt(o.tolerance));
  }
  const double area = surfaceArea(mesh);
  // A mesh of N vertices has about 2N triangles; equilateral ones of edge L cover
  // 2N sqrt(3)/4 L^2 = area.
  const double target = o.targetEdgeLength > 0
    ? o.targetEdgeLength
    : std::sqrt(2.0 * area / (std::sqrt(3.0) * o.targetVertices));
  r.edgeLength = target;
  const TriMesh before = mesh;
  SurfaceMesh sm = toSurfaceMesh(mesh);
  if (o.method == ResolutionMethod::Isotropic)
  {
    if (o.iterations < 1 || o.iterations > 20)
    {
      throw InputError("PrepareBone: RemeshingIterations must be 1..20, got " +
        std::to_string(o.iterations));
    }
    r.method = "isotropic remeshing";
    // Coarsening a dense CT surface by edge collapse first is much faster than letting the
    // remesher collapse 10x; the remesher then makes the triangles even.
    const std::size_t wanted = static_cast<std::size_t>(std::max(100.0, area / (std::sqrt(3.0) / 2.0 * target * target)));
    if (sm.number_of_vertices() > 3 * wanted)
    {
      SMS::Count_stop_predicate<SurfaceMesh> stop(3 * 2 * wanted);
      SMS::edge_collapse(sm, stop);
      sm.collect_garbage();
    }
    reportProgress(progress, 0.3);
    // Sharp edges (dihedral angle over o.featureAngle) are kept as constrained polylines, so
    // that the crests and corners of coarse model bones are not cut off.
    auto sharp = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:sharp", false).first;
    PMP::detect_sharp_edges(sm, o.featureAngle, sharp);
    PMP::isotropic_remeshing(faces(sm), target, sm,
      CGAL::parameters::number_of_iterations(static_cast<unsigned int>(o.iterations))
        .edge_is_constrained_map(sharp));
    // CGAL keeps edges within [4/5, 4/3] of the target, so the vertex count only roughly
    // follows the area estimate: correct the edge length from the count reached (at most
    // twice) when a vertex count was asked for.
    for (int pass = 0; pass < 2 && o.targetEdgeLength <= 0; ++pass)
    {
      const double ratio = static_cast<double>(sm.number_of_vertices()) / o.targetVertices;
      if (std::abs(ratio - 1.0) < 0.1)
      {
        break;
      }
      r.edgeLength *= std::sqrt(ratio);
      PMP::isotropic_remeshing(faces(sm), r.edgeLength, sm,
        CGAL::parameters::number_of_iterations(static_cast<unsigned int>(o.iterations))
          .edge_is_constrained_map(sharp));
    }
  }
  else
  {
    r.method = "decimation";
    const std::size_t wanted = static_cast<std::size_t>(std::max(100.0, area / (std::sqrt(3.0) / 2.0 * target * target)));
    if (sm.number_of_vertices() > wanted)
    {
      SMS::Count_stop_predicate<SurfaceMesh> stop(3 * wanted);
      SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel> gh(sm);
      SMS::edge_collapse(sm, stop,
        CGAL::parameters::get_cost(gh.get_cost()).get_placement(gh.get_placement()));
      sm.collect_garbage();
    }
  }
  reportProgress(progress, 0.8);
  {
    auto pm = sm.property_map<SurfaceMesh::Edge_index, bool>("e:sharp");
    if (pm.second)
    {
      sm.remove_property_map(pm.first);
    }
  }
  PMP::duplicate_non_manifold_vertices(sm);
  mesh = toTriMesh(sm);
  r.pointsAfter = mesh.points.size();
  SimilarityOptions so;
  so.method = DistanceMethod::PointToSurface;
  const SimilarityResult s = computeSimilarity(mesh, before, so);
  r.hausdorff = s.hausdorffDistance;
  r.meanDistance = s.averageSymmetricSurfaceDistance;
  r.withinTolerance = r.hausdorff <= o.tolerance;
  reportProgress(progress, 1.0);
  return r;
}

} // namespace ligament
