#include "BonePreparation.h"

#include "BoneAxis.h"
#include "MeshChecks.h"
#include "RigidAlignment.h"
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

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>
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

std::string fmt(double v, int precision = 4)
{
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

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

/// Extent of the points along a unit direction.
std::pair<double, double> extentAlong(const std::vector<Vec3>& pts, const Vec3& axis)
{
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (const auto& p : pts)
  {
    const double s = p.dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return { lo, hi };
}

/// A reproducible sign for an axis: its largest coordinate component positive (as
/// orientedBoneAxis of BoneAxis.h, so "+axis" means the same in both filters).
Vec3 signedAxis(Vec3 a)
{
  int k = 0;
  a.cwiseAbs().maxCoeff(&k);
  return a[k] < 0 ? Vec3(-a) : a;
}

/// The length axis of a bone: the normal of its widest cut when it has one (a partial shaft,
/// whose principal axes need not follow the shaft), otherwise the principal axis.
struct LengthFrame
{
  Vec3 axis = Vec3::UnitZ(); ///< signed as signedAxis
  double length = 0;
  double lo = 0, hi = 0;     ///< extent along axis
  bool partial = false;
  bool cutAtPlus = false;    ///< the cut lies at the +axis end
  Vec3 centroid = Vec3::Zero();
  std::string method;
  std::size_t cuts = 0, holes = 0;
};

LengthFrame lengthFrame(const TriMesh& m, const std::vector<BoundaryLoop>& filledCuts)
{
  const PrincipalAxes pa = principalAxes(m, "bone");
  LengthFrame f;
  f.centroid = pa.centroid;
  const auto w = extentAlong(m.points, pa.axes.col(1).normalized());
  std::vector<BoundaryLoop> loops = boundaryLoops(m, w.second - w.first);
  loops.insert(loops.end(), filledCuts.begin(), filledCuts.end());
  const BoundaryLoop* widest = nullptr;
  for (const auto& l : loops)
  {
    if (l.cut)
    {
      ++f.cuts;
      if (!widest || l.diameter > widest->diameter)
      {
        widest = &l;
      }
    }
    else
    {
      ++f.holes;
    }
  }
  if (widest)
  {
    f.partial = true;
    f.axis = signedAxis(widest->areaVector.normalized());
    f.method = "cut normal";
    f.cutAtPlus = (widest->centroid - f.centroid).dot(f.axis) > 0;
  }
  else
  {
    f.axis = signedAxis(pa.axes.col(2).normalized());
    f.method = "principal axis";
  }
  const auto e = extentAlong(m.points, f.axis);
  f.lo = e.first;
  f.hi = e.second;
  f.length = e.second - e.first;
  return f;
}

void reportProgress(const ProgressFn& p, double f)
{
  if (p)
  {
    p(f);
  }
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
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
  };
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      ring[static_cast<std::size_t>(a)].push_back(b);
      ring[static_cast<std::size_t>(b)].push_back(a);
      ++edgeUse[key(a, b)];
    }
  }
  std::vector<bool> boundary(m.points.size(), false);
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (edgeUse[key(a, b)] != 2)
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

LengthRange expectedLength(BoneType type, const LengthRange& genericRange)
{
  switch (type)
  {
    case BoneType::Radius:
      return { 190.0, 290.0 };
    case BoneType::Ulna:
      return { 210.0, 320.0 };
    case BoneType::Generic:
    default:
      return genericRange;
  }
}

const char* boneTypeName(BoneType type)
{
  switch (type)
  {
    case BoneType::Radius:
      return "radius";
    case BoneType::Ulna:
      return "ulna";
    case BoneType::Generic:
    default:
      return "generic bone";
  }
}

std::vector<BoundaryLoop> boundaryLoops(const TriMesh& m, double boneWidth)
{
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
      static_cast<std::uint64_t>(static_cast<std::uint32_t>(b));
  };
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ++directed[key(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)])];
    }
  }
  // Boundary halfedge b -> a for every triangle edge a -> b without a twin.
  std::unordered_map<int, int> next;
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (directed.find(key(b, a)) == directed.end())
      {
        next.emplace(b, a);
      }
    }
  }
  std::vector<BoundaryLoop> loops;
  std::unordered_map<int, bool> used;
  for (const auto& kv : next)
  {
    if (used[kv.first])
    {
      continue;
    }
    BoundaryLoop loop;
    int v = kv.first;
    while (!used[v])
    {
      used[v] = true;
      loop.vertices.push_back(v);
      auto it = next.find(v);
      if (it == next.end())
      {
        break;
      }
      v = it->second;
    }
    const std::size_t n = loop.vertices.size();
    if (n < 3)
    {
      continue;
    }
    for (int i : loop.vertices)
    {
      loop.centroid += m.points[static_cast<std::size_t>(i)];
    }
    loop.centroid /= static_cast<double>(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i)
    {
      const Vec3 p = m.points[static_cast<std::size_t>(loop.vertices[i])] - loop.centroid;
      const Vec3 q = m.points[static_cast<std::size_t>(loop.vertices[(i + 1) % n])] - loop.centroid;
      loop.areaVector += 0.5 * p.cross(q);
      cov += p * p.transpose();
      for (std::size_t j = i + 1; j < n; ++j)
      {
        loop.diameter = std::max(loop.diameter,
          (m.points[static_cast<std::size_t>(loop.vertices[i])] -
            m.points[static_cast<std::size_t>(loop.vertices[j])])
            .norm());
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / static_cast<double>(n));
    const double rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
    loop.planarity = loop.diameter > 0 ? rms / loop.diameter : 1.0;
    const double d2 = loop.diameter * loop.diameter;
    loop.cut = loop.diameter >= 0.5 * boneWidth && loop.areaVector.norm() >= 0.25 * d2 &&
      loop.planarity < 0.15;
    loops.push_back(std::move(loop));
  }
  return loops;
}

UnitDecision convertUnits(TriMesh& mesh, const UnitOptions& o,
  const std::vector<BoundaryLoop>& filledCuts)
{
  const LengthFrame f = lengthFrame(mesh, filledCuts);
  UnitDecision d;
  // A partial bone's length along its cut normal can be small (a shallow distal cap); its
  // largest extent is the safer size to judge the unit by.
  double size = f.length;
  if (f.partial)
  {
    const PrincipalAxes pa = principalAxes(mesh, "bone");
    for (int k = 0; k < 3; ++k)
    {
      const auto e = extentAlong(mesh.points, pa.axes.col(k).normalized());
      size = std::max(size, e.second - e.first);
    }
  }
  d.inputLength = f.length;
  d.partial = f.partial;
  const LengthRange full = expectedLength(o.type, o.genericRange);
  if (!(full.min > 0) || !(full.max > full.min) || !std::isfinite(full.max))
  {
    throw InputError("PrepareBone: the expected length range of a generic bone must satisfy "
      "0 < min < max (mm), got " + fmt(full.min) + " .. " + fmt(full.max));
  }
  // A partial bone (cut end) can be much shorter than the full one.
  const LengthRange range{ f.partial ? 0.05 * full.min : full.min, full.max };
  const std::string what = std::string(boneTypeName(o.type)) + (f.partial ? " (partial: cut end)" : "");
  const std::string measured = f.partial
    ? "largest extent " + fmt(size) + " units (partial bone; length " + fmt(f.length) +
      " along its cut normal)"
    : "length " + fmt(f.length) + " units along its " + f.method;
  const std::string rangeText = fmt(range.min) + " to " + fmt(range.max) + " mm";
  switch (o.mode)
  {
    case UnitMode::Millimetres:
      d.scale = 1;
      d.unit = "mm";
      d.reason = "given: millimetres";
      break;
    case UnitMode::Centimetres:
      d.scale = 10;
      d.unit = "cm";
      d.reason = "given: centimetres";
      break;
    case UnitMode::Metres:
      d.scale = 1000;
      d.unit = "m";
      d.reason = "given: metres";
      break;
    case UnitMode::Explicit:
      if (!std::isfinite(o.scale) || !(o.scale > 0))
      {
        throw InputError("PrepareBone: ScaleFactor must be a positive number (mm per input "
          "unit), got " + fmt(o.scale));
      }
      d.scale = o.scale;
      d.unit = "explicit";
      d.reason = "given: x" + fmt(o.scale);
      break;
    case UnitMode::Normalise:
    {
      if (!(size > 0))
      {
        throw InputError("PrepareBone: the bone has zero length; nothing to normalise");
      }
      const double target = 0.5 * (full.min + full.max);
      d.scale = target / size;
      d.unit = "normalised";
      d.reason = "normalised: " + measured + " scaled to " + fmt(target) +
        " mm, the middle of the expected " + boneTypeName(o.type) + " length (arbitrary units)";
      break;
    }
    case UnitMode::Automatic:
    default:
    {
      struct Candidate
      {
        double scale;
        const char* unit;
      };
      // Preference order: millimetres first (the project's unit), then metres, centimetres,
      // micrometres.
      const Candidate candidates[] = { { 1.0, "mm" }, { 1000.0, "m" }, { 10.0, "cm" },
        { 0.001, "um" } };
      bool found = false;
      for (const auto& c : candidates)
      {
        const double l = c.scale * size;
        if (l >= range.min && l <= range.max)
        {
          d.scale = c.scale;
          d.unit = c.unit;
          d.reason = std::string("automatic: ") + measured + "; in " + c.unit + " that is " +
            fmt(l) + " mm, inside the expected " + what + " length " + rangeText;
          found = true;
          break;
        }
      }
      if (!found)
      {
        throw InputError("PrepareBone: cannot tell the units of the bone: its " + measured +
          " gives " + fmt(size) + " mm, " + fmt(10 * size) + " mm (cm), " +
          fmt(1000 * size) + " mm (m) or " + fmt(0.001 * size) + " mm (um), none "
          "inside the expected " + what + " length " + rangeText + ". Check BoneType, or set "
          "Units to a given unit, to Explicit with a ScaleFactor, or to Normalise (arbitrary "
          "units: scaled to the typical length)");
      }
      break;
    }
  }
  if (d.scale != 1.0)
  {
    for (auto& p : mesh.points)
    {
      p *= d.scale;
    }
  }
  const double l = d.scale * size;
  if (o.mode != UnitMode::Automatic && (l < range.min || l > range.max))
  {
    d.reason += "; note: the length " + fmt(l) + " mm is outside the expected " + what +
      " length " + rangeText;
  }
  return d;
}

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

const char* boneSideName(BoneSide side)
{
  return side == BoneSide::Left ? "left" : side == BoneSide::Right ? "right" : "unknown";
}

SideDecision detectSide(const TriMesh& bone, const TriMesh& reference, BoneSide referenceSide,
  double minRatio, int threads, const ProgressFn& progress)
{
  if (referenceSide != BoneSide::Left && referenceSide != BoneSide::Right)
  {
    throw InputError("PrepareBone: the side of the Reference bone is not known; set "
                     "ReferenceSide (left or right) or give a reference whose field data Side "
                     "is left or right");
  }
  if (!(minRatio > 1) || !std::isfinite(minRatio))
  {
    throw InputError("PrepareBone: SideRatioThreshold must be above 1 (got " + fmt(minRatio) + ")");
  }
  // The bone (all its vertices) onto the reference surface: a partial bone still finds its
  // counterpart on a full reference. One uniform scale absorbs the size difference between
  // people; exact closest points because references may be coarse (model bones).
  RigidAlignmentOptions ro;
  ro.allowScaling = true;
  ro.exactClosestPoints = true;
  ro.threads = threads;
  SideDecision d;
  d.minRatio = minRatio;
  ro.mirror = MirrorMode::Off;
  ro.progress = [&progress](double f) { reportProgress(progress, 0.5 * f); };
  d.rmsDirect = alignRigid(bone, reference, ro).rmsDistance;
  ro.mirror = MirrorMode::On;
  ro.progress = [&progress](double f) { reportProgress(progress, 0.5 + 0.5 * f); };
  d.rmsMirrored = alignRigid(bone, reference, ro).rmsDistance;
  const double better = std::min(d.rmsDirect, d.rmsMirrored);
  const double worse = std::max(d.rmsDirect, d.rmsMirrored);
  d.ratio = better > 0 ? worse / better : (worse > 0 ? std::numeric_limits<double>::infinity() : 1.0);
  const std::string numbers = "RMS mirrored " + fmt(d.rmsMirrored, 3) + " mm vs " +
    fmt(d.rmsDirect, 3) + " mm as it is, ratio " + fmt(d.ratio, 3) + ", threshold " + fmt(minRatio, 3);
  if (d.ratio >= minRatio)
  {
    d.determined = true;
    const bool same = d.rmsDirect < d.rmsMirrored;
    const BoneSide other = referenceSide == BoneSide::Left ? BoneSide::Right : BoneSide::Left;
    d.side = same ? referenceSide : other;
    d.method = "reference (" + numbers + "; the reference is " + boneSideName(referenceSide) +
      ", the bone fits it better " + (same ? "as it is" : "mirrored") + ")";
  }
  else
  {
    d.method = "undetermined (" + numbers + ": the bone and its mirror image fit the " +
      boneSideName(referenceSide) + " reference about equally; the shape is nearly mirror "
      "symmetric, give Side)";
  }
  return d;
}

Anatomy detectAnatomy(const TriMesh& mesh, const AnatomyOptions& o,
  const std::vector<BoundaryLoop>& filledCuts, const ProgressFn& progress)
{
  const LengthFrame f = lengthFrame(mesh, filledCuts);
  Anatomy a;
  a.centroid = f.centroid;
  a.axis = f.axis;
  a.length = f.length;
  a.partial = f.partial;
  a.axisMethod = f.method;
  a.side = o.side;
  a.sideMethod = o.side == BoneSide::Unknown ? "undetermined (no Side given, no Reference)" : "given";
  if (o.sideReference)
  {
    a.sideCompared = true;
    a.sideDecision =
      detectSide(mesh, *o.sideReference, o.referenceSide, o.sideRatioThreshold, 0, progress);
    if (o.side == BoneSide::Unknown)
    {
      a.side = a.sideDecision.side;
      a.sideMethod = a.sideDecision.method;
    }
  }
  a.endSizeMinus = endSectionSize(mesh, f.axis, false);
  a.endSizePlus = endSectionSize(mesh, f.axis, true);
  bool plus = false; // distal towards +axis
  switch (o.distal)
  {
    case DistalEndChoice::MinusAxis:
      a.distalKnown = true;
      a.distalMethod = "-axis";
      a.distalReason = "given: the -axis end";
      break;
    case DistalEndChoice::PlusAxis:
      a.distalKnown = true;
      plus = true;
      a.distalMethod = "+axis";
      a.distalReason = "given: the +axis end";
      break;
    case DistalEndChoice::NearerHint:
    {
      if (!o.distalHint.allFinite())
      {
        throw InputError("PrepareBone: DistalHint is not a finite point");
      }
      const double s = o.distalHint.dot(f.axis);
      const double dl = std::abs(s - f.lo), dh = std::abs(s - f.hi);
      if (std::abs(dl - dh) < 0.05 * f.length)
      {
        throw InputError("PrepareBone: DistalHint is about as far from both ends of the bone (" +
          fmt(dl) + " and " + fmt(dh) + " mm along its length axis); put the hint near the "
          "distal end");
      }
      a.distalKnown = true;
      plus = dh < dl;
      a.distalMethod = "hint";
      a.distalReason = std::string("given: the end nearer DistalHint, ") + (plus ? "+axis" : "-axis");
      break;
    }
    case DistalEndChoice::Automatic:
    default:
      a.distalMethod = "automatic";
      if (f.partial)
      {
        a.distalKnown = true;
        plus = !f.cutAtPlus;
        a.distalReason = std::string("partial bone: the cut end (") + (f.cutAtPlus ? "+axis" : "-axis") +
          ") is taken as proximal, the intact end as distal (distal segments, as from wrist CT)";
      }
      else if (o.type == BoneType::Generic)
      {
        a.distalMethod = "undetermined";
        a.distalReason = "generic bone: no shape rule; give DistalEnd (-axis, +axis or a hint)";
      }
      else
      {
        const double big = std::max(a.endSizeMinus, a.endSizePlus);
        const double small = std::min(a.endSizeMinus, a.endSizePlus);
        const std::string sizes = "largest section " + fmt(a.endSizeMinus, 3) + " mm at the -axis end, " +
          fmt(a.endSizePlus, 3) + " mm at the +axis end";
        if (!(small > 0) || big < 1.15 * small)
        {
          a.distalMethod = "undetermined";
          a.distalReason = sizes + ": the ends differ by less than 15 %, so the shape rule cannot "
            "tell; give DistalEnd (-axis, +axis or a hint)";
        }
        else
        {
          a.distalKnown = true;
          const bool plusIsLarger = a.endSizePlus > a.endSizeMinus;
          plus = o.type == BoneType::Radius ? plusIsLarger : !plusIsLarger;
          a.distalReason = sizes + (o.type == BoneType::Radius
              ? "; radius: distal = the larger end (distal flare vs radial head)"
              : "; ulna: distal = the smaller end (ulnar head vs olecranon)");
        }
      }
      break;
  }
  if (a.distalKnown)
  {
    a.axis = plus ? Vec3(-f.axis) : f.axis; // from distal to proximal
    double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
    for (const auto& p : mesh.points)
    {
      const double s = p.dot(a.axis);
      if (s < lo)
      {
        lo = s;
        a.distalEnd = p;
      }
      if (s > hi)
      {
        hi = s;
        a.proximalEnd = p;
      }
    }
  }
  return a;
}

std::string PreparationReport::summary() const
{
  std::ostringstream os;
  for (const auto& l : log)
  {
    os << l << "\n";
  }
  for (const auto& w : warnings)
  {
    os << "warning: " << w << "\n";
  }
  return os.str();
}

TriMesh prepareBone(const TriMesh& input, const PreparationOptions& options,
  PreparationReport& report, const ProgressFn& progress)
{
  report = PreparationReport{};
  requireValidSurface(input, "PrepareBone input");
  report.inputPoints = input.points.size();
  report.inputTriangles = input.triangles.size();
  auto sub = [&](double from, double to) -> ProgressFn {
    return [&progress, from, to](double x) { reportProgress(progress, from + (to - from) * x); };
  };
  std::ostringstream line;
  TriMesh m = input;

  report.repair = repairMesh(m, options.repair, sub(0.0, 0.35));
  const RepairReport& rr = report.repair;
  line << "repair: merged " << rr.mergedPoints << " duplicate points; removed " << rr.degenerateFaces
       << " degenerate and " << rr.duplicateFaces << " duplicate triangles, " << rr.isolatedPoints
       << " unused points; split " << rr.nonManifoldSplits << " non-manifold vertices; stitched "
       << rr.stitchedEdges << " border edges; removed " << rr.removedComponents << " small pieces ("
       << rr.removedComponentFaces << " triangles); moved " << rr.spikes << " spikes; flipped "
       << rr.reorientedComponents << " inward components; filled " << rr.holesFilled << " holes and "
       << rr.cutsFilled << " cuts; open: " << rr.holesLeft << " holes, " << rr.cuts << " cuts; "
       << rr.selfIntersections << " self-intersecting triangle pairs";
  report.log.push_back(line.str());
  if (rr.selfIntersections > 0)
  {
    report.warnings.push_back(std::to_string(rr.selfIntersections) +
      " pairs of triangles intersect each other (reported, not repaired)");
  }
  if (rr.spikes > 0)
  {
    report.warnings.push_back(std::to_string(rr.spikes) + " spike vertices were moved onto their neighbours");
  }

  report.units = convertUnits(m, options.units, rr.filledCuts);
  std::vector<BoundaryLoop> filledCuts = rr.filledCuts;
  for (auto& c : filledCuts)
  {
    c.centroid *= report.units.scale;
    c.areaVector *= report.units.scale * report.units.scale;
    c.diameter *= report.units.scale;
  }
  report.log.push_back("units: " + report.units.unit + ", x" + fmt(report.units.scale) + " (" +
    report.units.reason + ")");
  if (report.units.scale != 1.0)
  {
    report.warnings.push_back("the bone was scaled by " + fmt(report.units.scale) + " to millimetres (" +
      report.units.unit + ")");
  }
  reportProgress(progress, 0.4);

  report.resolution = changeResolution(m, options.resolution, sub(0.4, 0.9));
  const ResolutionReport& res = report.resolution;
  line.str("");
  line << "resolution: " << res.method << ", " << res.pointsBefore << " -> " << res.pointsAfter
       << " vertices, target edge " << fmt(res.edgeLength) << " mm";
  if (options.resolution.method != ResolutionMethod::Keep)
  {
    line << ", Hausdorff distance " << fmt(res.hausdorff) << " mm (tolerance "
         << fmt(options.resolution.tolerance) << "), mean " << fmt(res.meanDistance) << " mm";
    if (!res.withinTolerance)
    {
      report.warnings.push_back("the remeshed bone is up to " + fmt(res.hausdorff) +
        " mm from the repaired one, more than the tolerance " + fmt(options.resolution.tolerance) +
        " mm; use more vertices (TargetVertices) or a shorter TargetEdgeLength");
    }
  }
  report.log.push_back(line.str());

  AnatomyOptions ao = options.anatomy;
  ao.type = options.units.type;
  TriMesh reference;
  if (ao.sideReference)
  {
    // The reference in mm (automatic units for the same bone type), as the bone.
    reference = *ao.sideReference;
    try
    {
      requireValidSurface(reference, "PrepareBone Reference");
      UnitOptions uo;
      uo.type = options.units.type;
      uo.genericRange = options.units.genericRange;
      const UnitDecision ud = convertUnits(reference, uo);
      report.log.push_back("reference: units " + ud.unit + ", x" + fmt(ud.scale));
    }
    catch (const InputError& e)
    {
      throw InputError(std::string("PrepareBone: the Reference input (used to tell the side): ") +
        e.what() + ". Give a bone surface of the same type in mm, m, cm or um (for example "
        "another PrepareBone output or an atlas mean)");
    }
    ao.sideReference = &reference;
  }
  reportProgress(progress, 0.92);
  report.anatomy = detectAnatomy(m, ao, filledCuts, sub(0.92, 0.99));
  const Anatomy& an = report.anatomy;
  line.str("");
  line << "anatomy: " << boneTypeName(ao.type) << (an.partial ? " (partial)" : "") << ", length "
       << fmt(an.length) << " mm along its " << an.axisMethod << "; distal end: " << an.distalMethod
       << " (" << an.distalReason << "); side: " << boneSideName(an.side) << " ("
       << an.sideMethod << ")";
  report.log.push_back(line.str());
  if (an.sideCompared && ao.side != BoneSide::Unknown)
  {
    const SideDecision& sd = an.sideDecision;
    if (sd.determined && sd.side != ao.side)
    {
      report.warnings.push_back(std::string("the given Side is ") + boneSideName(ao.side) +
        " but the Reference says " + boneSideName(sd.side) + ": " + sd.method +
        "; the given side is kept. Check Side, ReferenceSide and the Reference bone");
    }
    else
    {
      report.log.push_back("side check against the Reference: " + sd.method);
    }
  }
  else if (an.sideCompared && !an.sideDecision.determined)
  {
    report.warnings.push_back("the side is not known: " + an.sideDecision.method);
  }
  if (!an.distalKnown)
  {
    report.warnings.push_back("the distal end is not known: " + an.distalReason);
  }
  const LengthRange range = expectedLength(ao.type, options.units.genericRange);
  if (!an.partial && (an.length < range.min || an.length > range.max))
  {
    report.warnings.push_back("the bone is " + fmt(an.length) + " mm long, outside the expected " +
      boneTypeName(ao.type) + " length " + fmt(range.min) + " to " + fmt(range.max) + " mm");
  }

  const SurfaceReport s = analyseSurface(m);
  report.points = s.points;
  report.triangles = s.triangles;
  report.boundaryEdges = s.boundaryEdges;
  report.nonManifoldEdges = s.nonManifoldEdges;
  report.inconsistentEdges = s.inconsistentEdges;
  report.area = s.area;
  report.volume = s.signedVolume;
  report.closed = s.closed();
  line.str("");
  line << "output: " << s.points << " vertices, " << s.triangles << " triangles, "
       << (s.closed() ? "closed" : "open (" + std::to_string(s.boundaryEdges) + " boundary edges)")
       << ", area " << fmt(s.area) << " mm^2" << (s.closed() ? ", volume " + fmt(s.signedVolume) + " mm^3" : "");
  report.log.push_back(line.str());
  if (!s.manifold() || !s.consistentlyOriented())
  {
    throw AlgorithmError("PrepareBone: the prepared bone still has " + std::to_string(s.nonManifoldEdges) +
      " non-manifold and " + std::to_string(s.inconsistentEdges) + " inconsistently oriented "
      "edges; please report this mesh");
  }
  reportProgress(progress, 1.0);
  return m;
}

} // namespace ligament
