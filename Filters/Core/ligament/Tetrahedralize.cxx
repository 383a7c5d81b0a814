#include "Tetrahedralize.h"

#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <tetgen.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <map>

namespace ligament
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;

std::string num(double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void validateOptions(const TetrahedralizeOptions& o)
{
  const std::string what = "TetrahedralizeLigament: ";
  auto finite = [&](double v, const char* name) {
    if (!std::isfinite(v))
      throw InputError(what + name + " is not a number; set a finite value");
  };
  finite(o.maxRadiusEdgeRatio, "Maximum Radius-Edge Ratio");
  finite(o.minDihedralAngle, "Minimum Dihedral Angle");
  finite(o.maxVolume, "Maximum Volume");
  finite(o.targetEdgeLength, "Target Edge Length");
  if (o.maxRadiusEdgeRatio != 0 && o.maxRadiusEdgeRatio < 1.0)
    throw InputError(what + "Maximum Radius-Edge Ratio is " + num(o.maxRadiusEdgeRatio) +
      "; it must be 0 (no quality refinement) or at least 1.0 (TetGen's refinement does not "
      "terminate below that; 1.2 to 2.0 are usual)");
  if (o.minDihedralAngle < 0 || o.minDihedralAngle > 20)
    throw InputError(what + "Minimum Dihedral Angle is " + num(o.minDihedralAngle) +
      " degrees; it must be between 0 (TetGen's default) and 20 (larger bounds may make "
      "TetGen refine forever)");
  if (o.maxVolume < 0)
    throw InputError(what + "Maximum Volume is " + num(o.maxVolume) +
      " mm^3; it must be 0 (no bound) or positive");
  if (o.targetEdgeLength < 0)
    throw InputError(what + "Target Edge Length is " + num(o.targetEdgeLength) +
      " mm; it must be 0 (no remeshing) or positive");
  if (o.remeshIterations < 1 || o.remeshIterations > 100)
    throw InputError(what + "the number of remeshing iterations must be between 1 and 100");
}

/// Builds a CGAL surface mesh; the input was checked to be manifold and oriented.
SurfaceMesh toSurfaceMesh(const TriMesh& m)
{
  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(m.points.size()),
    static_cast<SurfaceMesh::size_type>(3 * m.triangles.size() / 2),
    static_cast<SurfaceMesh::size_type>(m.triangles.size()));
  std::vector<VertexIndex> vh(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    const Vec3& p = m.points[i];
    vh[i] = sm.add_vertex(Point3(p.x(), p.y(), p.z()));
  }
  for (const auto& t : m.triangles)
  {
    if (sm.add_face(vh[t[0]], vh[t[1]], vh[t[2]]) == SurfaceMesh::null_face())
      throw InputError("TetrahedralizeLigament input surface: a triangle cannot be added to a "
                       "manifold mesh (non-manifold vertex); clean the surface first");
  }
  return sm;
}

/// Isotropic remeshing keeping labelled vertices and sharp edges. Returns the remeshed surface
/// and, per vertex, the input vertex it is (or -1).
TriMesh remesh(const TriMesh& surface, const std::vector<int>& labels, double target, int iters,
  std::vector<int>& sourceVertex)
{
  SurfaceMesh sm = toSurfaceMesh(surface);
  sm.set_recycle_garbage(false);
  auto constrained = sm.add_property_map<VertexIndex, bool>("v:ligament_constrained", false).first;
  auto source = sm.add_property_map<VertexIndex, int>("v:ligament_source", -1).first;
  for (VertexIndex v : sm.vertices())
  {
    const int i = static_cast<int>(v.idx());
    source[v] = i;
    constrained[v] = !labels.empty() && labels[static_cast<std::size_t>(i)] != 0;
  }
  auto sharp = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:ligament_sharp", false).first;
  PMP::detect_sharp_edges(sm, 60.0, sharp);
  PMP::isotropic_remeshing(faces(sm), target, sm,
    PMP::parameters::number_of_iterations(static_cast<unsigned int>(iters))
      .vertex_is_constrained_map(constrained)
      .edge_is_constrained_map(sharp)
      .protect_constraints(false));
  sm.collect_garbage();

  TriMesh out;
  out.points.reserve(sm.number_of_vertices());
  sourceVertex.assign(sm.number_of_vertices(), -1);
  std::vector<int> index(sm.num_vertices(), -1);
  for (VertexIndex v : sm.vertices())
  {
    const Point3& p = sm.point(v);
    const int id = static_cast<int>(out.points.size());
    index[v.idx()] = id;
    out.points.emplace_back(p.x(), p.y(), p.z());
    // An input vertex only if it is still exactly where it was (moved ones are new points).
    const int s = source[v];
    if (s >= 0 && static_cast<std::size_t>(s) < surface.points.size() &&
      surface.points[static_cast<std::size_t>(s)] == out.points.back())
    {
      sourceVertex[static_cast<std::size_t>(id)] = s;
    }
  }
  for (auto f : sm.faces())
  {
    std::array<int, 3> t{};
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
    {
      if (k < 3)
        t[static_cast<std::size_t>(k)] = index[v.idx()];
      ++k;
    }
    if (k != 3)
      throw AlgorithmError("TetrahedralizeLigament: surface remeshing produced a non-triangle "
                           "face; use another Target Edge Length or none");
    out.triangles.push_back(t);
  }
  return out;
}

/// Keeps TetGen's tetgenio from deleting the arrays we lend it.
struct LentArrays
{
  tetgenio& io;
  ~LentArrays()
  {
    io.pointlist = nullptr;
    io.numberofpoints = 0;
    io.facetlist = nullptr;
    io.facetmarkerlist = nullptr;
    io.numberoffacets = 0;
  }
};

/// TetGen 1.5.0's tetrahedralize() restricted to the switches used here (-p, -q, -a, -Y, -z,
/// -Q). Not the library's own entry point because of a bug there: on an error TetGen's
/// terminatetetgen() frees the mesh's memory pools (without resetting the pointers) and throws
/// the error code; the tetgenmesh on tetrahedralize()'s stack is then destroyed during the
/// unwinding and frees the same pools again, which crashes the process (SIGSEGV in
/// ~memorypool). Here the tetgenmesh lives on the heap and is deliberately not deleted after
/// an error code (its memory was already released), so TetGen errors become exceptions.
/// The steps and their order are those of TetGen 1.5.0's tetrahedralize() (tetgen.cxx).
void runTetGen(tetgenbehavior* b, tetgenio* in, tetgenio* out)
{
  auto* m = new tetgenmesh();
  try
  {
    clock_t ts = 0;
    m->b = b;
    m->in = in;
    m->addin = nullptr;
    m->initializepools();
    m->transfernodes();
    exactinit(b->verbose, b->noexact, b->nostaticfilter, m->xmax - m->xmin, m->ymax - m->ymin,
      m->zmax - m->zmin);
    m->incrementaldelaunay(ts);
    m->meshsurface();
    if (b->nobisect)
      m->recoverboundary(ts);
    else
      m->constraineddelaunay(ts);
    m->carveholes();
    if (b->nobisect && m->subvertstack->objects > 0l)
      m->suppresssteinerpoints();
    if (b->nobisect)
      m->recoverdelaunay();
    if (b->quality)
      m->delaunayrefinement();
    if (b->optlevel > 0)
      m->optimizemesh();
    if (!b->nojettison && (m->dupverts > 0 || m->unuverts > 0))
      m->jettisonnodes();
    out->firstnumber = in->firstnumber;
    out->mesh_dim = in->mesh_dim;
    m->outnodes(out);
    if (m->tetrahedrons->items > 0l)
      m->outelements(out);
  }
  catch (int)
  {
    // terminatetetgen(this, code) already called freememory(): deleting m would free again.
    throw;
  }
  catch (...)
  {
    delete m;
    throw;
  }
  delete m;
}

double signedTetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

} // namespace

std::string tetgenErrorMessage(int code, const std::string& switches)
{
  const std::string head =
    "TetrahedralizeLigament: TetGen (switches '" + switches + "') failed with error " +
    std::to_string(code) + ": ";
  switch (code)
  {
    case 1:
      return head + "out of memory. The requested mesh is too fine: raise Maximum Volume or "
                    "Target Edge Length, or relax the Maximum Radius-Edge Ratio.";
    case 2:
      return head + "TetGen's internal error. Try again without Preserve Boundary, with a "
                    "Target Edge Length (surface remeshing), or with a cleaner input surface.";
    case 3:
      return head + "the input surface intersects itself (TetGen's own test). Repair the "
                    "solid: a thinner extrusion or a finer, smoother ligament sheet usually "
                    "removes the overlap.";
    case 4:
      return head + "a very small input feature (points or edges closer than TetGen's "
                    "tolerance relative to the model size). Merge close points (Clean) or "
                    "remesh the surface with a Target Edge Length.";
    case 5:
      return head + "two input facets are very close to each other. Turn Preserve Boundary on "
                    "(TetGen -Y) or remesh the surface with a Target Edge Length.";
    case 10:
      return head + "TetGen refused the input (input error: for example a facet with "
                    "repeated vertices or an invalid switch). Check that the surface is a "
                    "clean closed triangle mesh.";
    default:
      return head + "unknown TetGen error code. Check the input surface and the parameters.";
  }
}

double radiusEdgeRatio(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3)
{
  const Vec3 a = p1 - p0, b = p2 - p0, c = p3 - p0;
  const double det = a.dot(b.cross(c));
  const double lmin2 = std::min({ a.squaredNorm(), b.squaredNorm(), c.squaredNorm(),
    (p2 - p1).squaredNorm(), (p3 - p1).squaredNorm(), (p3 - p2).squaredNorm() });
  if (det == 0 || lmin2 == 0)
    return std::numeric_limits<double>::infinity();
  const Vec3 num =
    a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b);
  const double R = num.norm() / (2.0 * std::abs(det));
  return R / std::sqrt(lmin2);
}

TetQuality tetQuality(const TetMesh& mesh, double ratioBound)
{
  TetQuality q;
  q.ratioBound = ratioBound;
  q.count = mesh.tets.size();
  if (mesh.tets.empty())
    return q;
  q.minRadiusEdgeRatio = q.minDihedralAngle = std::numeric_limits<double>::infinity();
  q.maxRadiusEdgeRatio = q.maxDihedralAngle = -std::numeric_limits<double>::infinity();
  static const int faceOf[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  for (const auto& t : mesh.tets)
  {
    const Vec3* p[4] = { &mesh.points[static_cast<std::size_t>(t[0])],
      &mesh.points[static_cast<std::size_t>(t[1])], &mesh.points[static_cast<std::size_t>(t[2])],
      &mesh.points[static_cast<std::size_t>(t[3])] };
    const double v = signedTetVolume(*p[0], *p[1], *p[2], *p[3]);
    q.volume += v;
    if (!(v > 0))
      ++q.inverted;
    const double r = radiusEdgeRatio(*p[0], *p[1], *p[2], *p[3]);
    q.minRadiusEdgeRatio = std::min(q.minRadiusEdgeRatio, r);
    q.maxRadiusEdgeRatio = std::max(q.maxRadiusEdgeRatio, r);
    if (ratioBound > 0 && !(r <= ratioBound * (1 + 1e-9)))
      ++q.aboveBound;
    // Unit normals of the faces opposite each vertex, pointing away from that vertex.
    Vec3 n[4];
    for (int k = 0; k < 4; ++k)
    {
      const Vec3& a = *p[faceOf[k][0]];
      const Vec3& b = *p[faceOf[k][1]];
      const Vec3& c = *p[faceOf[k][2]];
      n[k] = (b - a).cross(c - a);
      if (n[k].dot(a - *p[k]) < 0)
        n[k] = -n[k];
      const double len = n[k].norm();
      n[k] = len > 0 ? Vec3(n[k] / len) : Vec3(Vec3::Zero());
    }
    for (int k = 0; k < 4; ++k)
      for (int l = k + 1; l < 4; ++l)
      {
        // Dihedral angle along the edge shared by faces k and l.
        const double c = std::clamp(-n[k].dot(n[l]), -1.0, 1.0);
        const double angle = std::acos(c) * 180.0 / M_PI;
        q.minDihedralAngle = std::min(q.minDihedralAngle, angle);
        q.maxDihedralAngle = std::max(q.maxDihedralAngle, angle);
      }
  }
  return q;
}

std::vector<int> carryValues(
  const std::vector<NodeOrigin>& origin, const std::vector<int>& values, int fill)
{
  std::vector<int> out(origin.size(), fill);
  if (values.empty())
    return out;
  for (std::size_t i = 0; i < origin.size(); ++i)
  {
    const NodeOrigin& o = origin[i];
    if (o.vertex >= 0)
    {
      out[i] = values[static_cast<std::size_t>(o.vertex)];
      continue;
    }
    if (o.simplex[0] < 0)
      continue;
    const int v = values[static_cast<std::size_t>(o.simplex[0])];
    bool same = true;
    for (int k = 1; k < 3; ++k)
      if (o.simplex[static_cast<std::size_t>(k)] >= 0 &&
        values[static_cast<std::size_t>(o.simplex[static_cast<std::size_t>(k)])] != v)
        same = false;
    if (same)
      out[i] = v;
  }
  return out;
}

namespace
{
TetrahedralizeResult tetrahedralizeOnce(const TriMesh& input, const std::vector<int>& labels,
  const TetrahedralizeOptions& options, const ProgressFn& progress);
}

TetrahedralizeResult tetrahedralizeSurface(const TriMesh& input, const std::vector<int>& labels,
  const TetrahedralizeOptions& options, const ProgressFn& progress)
{
  validateOptions(options);
  if (!std::isfinite(options.maxShareAboveBound) || options.maxShareAboveBound < 0 ||
    options.maxShareAboveBound > 1)
    throw InputError("TetrahedralizeLigament: Maximum Share Above Bound is " +
      num(options.maxShareAboveBound) + "; it must lie in [0, 1] (0.01 = 1 %)");
  if (!std::isfinite(options.thickness) || options.thickness < 0)
    throw InputError("TetrahedralizeLigament: the thickness is " + num(options.thickness) +
      " mm; it must be 0 (estimated) or positive");
  // Not with Preserve Boundary: the user asked for the input triangles as they are.
  const bool may = options.autoRemesh && options.targetEdgeLength == 0 &&
    options.maxRadiusEdgeRatio > 0 && !options.preserveBoundary;
  auto scaled = [&](double a, double b) -> ProgressFn {
    if (!progress)
      return {};
    return [=](double f) { progress(a + (b - a) * f); };
  };
  TetrahedralizeResult first = tetrahedralizeOnce(input, labels, options, scaled(0, may ? 0.5 : 1));
  if (!may || !(first.quality.shareAboveBound() > options.maxShareAboveBound))
  {
    if (progress)
      progress(1.0);
    return first;
  }
  first.remeshing.tried = true;
  first.remeshing.firstShare = first.quality.shareAboveBound();
  double thickness = options.thickness;
  if (!(thickness > 0))
  {
    const SurfaceReport rep = analyseSurface(input);
    thickness = rep.area > 0 ? 2.0 * std::abs(rep.signedVolume) / rep.area : 0.0;
  }
  first.remeshing.edgeLength = 0.5 * thickness;
  if (!(thickness > 0))
  {
    first.remeshing.note = "the thickness could not be estimated";
    return first;
  }
  // Edge lengths tried in turn until the share is met: half, 0.4 and a third of the thickness
  // (the share is not monotonic in the edge length: each try is a new mesh). The best mesh
  // wins; the first (plain TetGen) one too if no remeshed mesh is better.
  const double factors[] = { 0.5, 0.4, 1.0 / 3.0 };
  const int n = static_cast<int>(sizeof factors / sizeof factors[0]);
  TetrahedralizeResult best;
  bool have = false;
  std::string failures;
  for (int k = 0; k < n; ++k)
  {
    TetrahedralizeOptions again = options;
    again.autoRemesh = false;
    again.targetEdgeLength = factors[k] * thickness;
    again.preserveBoundary = true;
    try
    {
      TetrahedralizeResult r = tetrahedralizeOnce(input, labels, again,
        scaled(0.5 + 0.5 * k / n, 0.5 + 0.5 * (k + 1) / n));
      if (r.quality.inverted == 0 &&
        (!have || r.quality.shareAboveBound() < best.quality.shareAboveBound()))
      {
        r.remeshing = first.remeshing;
        r.remeshing.edgeLength = again.targetEdgeLength;
        best = std::move(r);
        have = true;
      }
    }
    catch (const std::exception& e)
    {
      failures += std::string(failures.empty() ? "" : "; ") + num(again.targetEdgeLength) +
        " mm: " + e.what();
    }
    if (have && !(best.quality.shareAboveBound() > options.maxShareAboveBound))
      break;
  }
  if (have && best.quality.shareAboveBound() < first.quality.shareAboveBound())
  {
    best.remeshing.used = true;
    if (progress)
      progress(1.0);
    return best;
  }
  first.remeshing.note = have ? "no remeshed mesh was better (best " +
      num(100 * best.quality.shareAboveBound()) + " % above the bound)"
                              : "remeshing failed: " + failures;
  if (progress)
    progress(1.0);
  return first;
}

namespace
{
TetrahedralizeResult tetrahedralizeOnce(const TriMesh& input, const std::vector<int>& labels,
  const TetrahedralizeOptions& options, const ProgressFn& progress)
{
  const std::string what = "TetrahedralizeLigament input surface";
  auto report = [&](double f) {
    if (progress)
      progress(f);
  };
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  TetrahedralizeResult::Timings seconds;
  Clock::time_point t0 = Clock::now();
  validateOptions(options);
  requireValidSurface(input, what);
  if (!labels.empty() && labels.size() != input.points.size())
    throw InputError(what + ": the label array has " + std::to_string(labels.size()) +
      " values for " + std::to_string(input.points.size()) + " points; give one per point");
  const SurfaceReport rep = analyseSurface(input);
  if (rep.boundaryEdges > 0)
    throw InputError(what + " is not closed (" + std::to_string(rep.boundaryEdges) +
      " boundary edges): TetGen needs a watertight solid; close the sheet with Extrude Ligament");
  if (rep.nonManifoldEdges > 0)
    throw InputError(what + " has " + std::to_string(rep.nonManifoldEdges) +
      " non-manifold edges (three or more triangles); repair the surface first");
  if (rep.inconsistentEdges > 0)
    throw InputError(what + " is not consistently oriented (" +
      std::to_string(rep.inconsistentEdges) +
      " edges whose triangles disagree); fix the triangle orientation (e.g. Generate Surface "
      "Normals with Consistency on)");
  if (rep.degenerateTriangles > 0)
    throw InputError(what + " has " + std::to_string(rep.degenerateTriangles) +
      " degenerate (zero-area) triangles; clean the surface first");
  if (options.targetEdgeLength > 0)
  {
    // Number of triangles the remeshing would make: area / (sqrt(3)/4 L^2).
    const double expected =
      rep.area / (0.433 * options.targetEdgeLength * options.targetEdgeLength);
    if (expected > 2e6)
      throw InputError("TetrahedralizeLigament: Target Edge Length " +
        num(options.targetEdgeLength) + " mm would make about " + num(expected) +
        " surface triangles; use a larger edge length (the surface area is " + num(rep.area) +
        " mm^2)");
  }

  // Only the points used by triangles go to TetGen (TetGen drops unused points anyway).
  std::vector<int> used(input.points.size(), -1);
  TriMesh compact;
  std::vector<int> compactToInput;
  {
    for (const auto& t : input.triangles)
      for (int v : t)
        used[static_cast<std::size_t>(v)] = 1;
    compactToInput.reserve(input.points.size());
    for (std::size_t i = 0; i < input.points.size(); ++i)
      if (used[i] > 0)
      {
        used[i] = static_cast<int>(compactToInput.size());
        compactToInput.push_back(static_cast<int>(i));
      }
  }
  const bool allUsed = compactToInput.size() == input.points.size();
  if (!allUsed)
  {
    compact.points.reserve(compactToInput.size());
    for (int i : compactToInput)
      compact.points.push_back(input.points[static_cast<std::size_t>(i)]);
    compact.triangles = input.triangles;
    for (auto& t : compact.triangles)
      for (int& v : t)
        v = used[static_cast<std::size_t>(v)];
  }
  const TriMesh& surface = allUsed ? input : compact;
  std::vector<int> surfaceLabels;
  if (!labels.empty())
  {
    surfaceLabels.reserve(compactToInput.size());
    for (int i : compactToInput)
      surfaceLabels.push_back(labels[static_cast<std::size_t>(i)]);
  }
  report(0.05);

  {
    const SurfaceMesh sm = toSurfaceMesh(surface);
    if (options.checkSelfIntersection && PMP::does_self_intersect(sm))
      throw InputError(what + " intersects itself (CGAL self-intersection test): TetGen "
                            "cannot fill it. Use a thinner extrusion or a smoother, finer "
                            "ligament sheet so that the offset surface does not fold.");
  }
  report(0.1);
  seconds.checks = since(t0);
  t0 = Clock::now();

  // Optional isotropic remeshing; tetSurface is what TetGen gets, tetSource its vertices'
  // origin in `surface` (-1 for new vertices).
  TriMesh remeshed;
  std::vector<int> tetSource;
  if (options.targetEdgeLength > 0)
  {
    remeshed = remesh(surface, surfaceLabels, options.targetEdgeLength, options.remeshIterations,
      tetSource);
    const SurfaceReport rr = analyseSurface(remeshed);
    if (!rr.closed() || rr.degenerateTriangles > 0)
      throw AlgorithmError("TetrahedralizeLigament: remeshing to Target Edge Length " +
        num(options.targetEdgeLength) +
        " mm did not give a clean closed surface; use a smaller edge length or none");
    if (options.checkSelfIntersection && PMP::does_self_intersect(toSurfaceMesh(remeshed)))
      throw AlgorithmError("TetrahedralizeLigament: remeshing to Target Edge Length " +
        num(options.targetEdgeLength) +
        " mm made the surface intersect itself (edges too long for the thickness); use a "
        "smaller edge length, at most about the ligament thickness");
  }
  const TriMesh& tetSurface = options.targetEdgeLength > 0 ? remeshed : surface;
  report(0.3);
  seconds.remeshing = since(t0);
  t0 = Clock::now();

  // TetGen: piecewise linear complex, zero-based, quiet.
  std::string switches = "pzQ";
  if (options.maxRadiusEdgeRatio > 0 || options.minDihedralAngle > 0)
  {
    switches += "q";
    if (options.maxRadiusEdgeRatio > 0)
      switches += num(options.maxRadiusEdgeRatio);
    if (options.minDihedralAngle > 0)
      switches += "/" + num(options.minDihedralAngle);
  }
  if (options.maxVolume > 0)
    switches += "a" + num(options.maxVolume);
  if (options.preserveBoundary)
    switches += "Y";

  tetgenbehavior behavior;
  {
    std::vector<char> buf(switches.begin(), switches.end());
    buf.push_back('\0');
    if (!behavior.parse_commandline(buf.data()))
      throw AlgorithmError("TetrahedralizeLigament: TetGen refused the switches '" + switches + "'");
  }
  // Exact values (the switch string holds them rounded to 6 digits).
  if (options.maxRadiusEdgeRatio > 0)
    behavior.minratio = options.maxRadiusEdgeRatio;
  if (options.minDihedralAngle > 0)
    behavior.mindihedral = options.minDihedralAngle;
  if (options.maxVolume > 0)
    behavior.maxvolume = options.maxVolume;

  const std::size_t nIn = tetSurface.points.size();
  std::vector<double> coords(3 * nIn);
  for (std::size_t i = 0; i < nIn; ++i)
  {
    coords[3 * i] = tetSurface.points[i].x();
    coords[3 * i + 1] = tetSurface.points[i].y();
    coords[3 * i + 2] = tetSurface.points[i].z();
  }
  const std::size_t nTri = tetSurface.triangles.size();
  std::vector<int> corners(3 * nTri);
  std::vector<tetgenio::polygon> polygons(nTri);
  std::vector<tetgenio::facet> facets(nTri);
  for (std::size_t i = 0; i < nTri; ++i)
  {
    for (int k = 0; k < 3; ++k)
      corners[3 * i + static_cast<std::size_t>(k)] = tetSurface.triangles[i][static_cast<std::size_t>(k)];
    polygons[i].numberofvertices = 3;
    polygons[i].vertexlist = &corners[3 * i];
    facets[i].numberofpolygons = 1;
    facets[i].polygonlist = &polygons[i];
    facets[i].numberofholes = 0;
    facets[i].holelist = nullptr;
  }
  tetgenio in, out;
  LentArrays lent{ in };
  in.firstnumber = 0;
  in.mesh_dim = 3;
  in.numberofpoints = static_cast<int>(nIn);
  in.pointlist = coords.data();
  in.numberoffacets = static_cast<int>(nTri);
  in.facetlist = facets.data();
  try
  {
    runTetGen(&behavior, &in, &out);
  }
  catch (int code)
  {
    throw AlgorithmError(tetgenErrorMessage(code, switches));
  }
  catch (const std::bad_alloc&)
  {
    throw AlgorithmError(tetgenErrorMessage(1, switches));
  }
  report(0.9);
  if (out.numberoftetrahedra <= 0 || out.numberofpoints < static_cast<int>(nIn) ||
    out.numberofcorners != 4)
    throw AlgorithmError("TetrahedralizeLigament: TetGen (switches '" + switches +
      "') returned no tetrahedra (or lost input points); check the input surface");

  seconds.tetgen = since(t0);
  t0 = Clock::now();
  TetrahedralizeResult res;
  res.switches = switches;
  res.surfaceVolume = signedVolume(tetSurface);
  const std::size_t nOut = static_cast<std::size_t>(out.numberofpoints);
  res.mesh.points.resize(nOut);
  for (std::size_t i = 0; i < nOut; ++i)
    res.mesh.points[i] = Vec3(out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]);
  const std::size_t nTet = static_cast<std::size_t>(out.numberoftetrahedra);
  res.mesh.tets.resize(nTet);
  std::size_t negative = 0;
  for (std::size_t t = 0; t < nTet; ++t)
  {
    auto& tet = res.mesh.tets[t];
    for (int k = 0; k < 4; ++k)
      tet[static_cast<std::size_t>(k)] = out.tetrahedronlist[4 * t + static_cast<std::size_t>(k)];
    const double v = signedTetVolume(res.mesh.points[static_cast<std::size_t>(tet[0])],
      res.mesh.points[static_cast<std::size_t>(tet[1])],
      res.mesh.points[static_cast<std::size_t>(tet[2])],
      res.mesh.points[static_cast<std::size_t>(tet[3])]);
    if (v < 0)
      ++negative;
  }
  // TetGen 1.5's tetrahedra already have the VTK / Abaqus / FEBio orientation (checked);
  // should a TetGen build give them the other handedness, flip them (majority vote).
  if (2 * negative > nTet)
    for (auto& tet : res.mesh.tets)
      std::swap(tet[2], tet[3]);

  // Node origins: TetGen keeps the input points first and in order; check, else look up.
  res.origin.assign(nOut, NodeOrigin{});
  bool inOrder = true;
  for (std::size_t i = 0; i < nIn && inOrder; ++i)
    inOrder = res.mesh.points[i] == tetSurface.points[i];
  std::vector<int> tetVertexOf(nOut, -1); // node -> vertex of tetSurface
  if (inOrder)
  {
    for (std::size_t i = 0; i < nIn; ++i)
      tetVertexOf[i] = static_cast<int>(i);
  }
  else
  {
    std::map<std::array<double, 3>, int> where;
    for (std::size_t i = 0; i < nIn; ++i)
      where[{ tetSurface.points[i].x(), tetSurface.points[i].y(), tetSurface.points[i].z() }] =
        static_cast<int>(i);
    for (std::size_t i = 0; i < nOut; ++i)
    {
      auto it = where.find({ res.mesh.points[i].x(), res.mesh.points[i].y(), res.mesh.points[i].z() });
      if (it != where.end())
        tetVertexOf[i] = it->second;
    }
  }
  std::unique_ptr<SurfaceIndex> index;
  const double diag = (rep.boundsMax - rep.boundsMin).norm();
  const double tol = options.targetEdgeLength > 0 ? 0.01 * options.targetEdgeLength : 1e-8 * diag;
  for (std::size_t i = 0; i < nOut; ++i)
  {
    int s = tetVertexOf[i];
    if (s >= 0 && options.targetEdgeLength > 0)
      s = tetSource[static_cast<std::size_t>(s)];
    if (s >= 0)
    {
      res.origin[i].vertex = compactToInput[static_cast<std::size_t>(s)];
      continue;
    }
    ++res.steinerPoints;
    if (!index)
      index = std::make_unique<SurfaceIndex>(surface);
    const SurfaceIndex::Hit hit = index->closest(res.mesh.points[i]);
    if (hit.triangle < 0 || hit.distance > tol)
      continue; // interior point
    const auto& tri = surface.triangles[static_cast<std::size_t>(hit.triangle)];
    const Vec3& a = surface.points[static_cast<std::size_t>(tri[0])];
    const Vec3& b = surface.points[static_cast<std::size_t>(tri[1])];
    const Vec3& c = surface.points[static_cast<std::size_t>(tri[2])];
    // Barycentric coordinates of the closest point.
    const Vec3 n = (b - a).cross(c - a);
    const double n2 = n.squaredNorm();
    const double w[3] = { (c - b).cross(hit.point - b).dot(n) / n2,
      (a - c).cross(hit.point - c).dot(n) / n2, (b - a).cross(hit.point - a).dot(n) / n2 };
    int k = 0;
    for (int j = 0; j < 3; ++j)
      if (w[j] > 1e-9)
        res.origin[i].simplex[static_cast<std::size_t>(k++)] =
          compactToInput[static_cast<std::size_t>(tri[static_cast<std::size_t>(j)])];
  }
  res.labels = carryValues(res.origin, labels, 0);
  seconds.labels = since(t0);
  t0 = Clock::now();
  res.quality = tetQuality(res.mesh, options.maxRadiusEdgeRatio);
  seconds.quality = since(t0);
  res.seconds = seconds;
  report(1.0);
  return res;
}

} // namespace

} // namespace ligament
