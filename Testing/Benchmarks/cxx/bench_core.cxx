// ligament_bench_core: the C++ side of the benchmarks (run_benchmarks.py calls it; never a test).
//
//   ligament_bench_core cgal-hausdorff A.off B.off [repeats]
//       CGAL's Polygon Mesh Processing approximate_Hausdorff_distance in both directions
//       (Sequential_tag), sampling only the vertices of each mesh (do_sample_vertices, no edge
//       or face samples): the directed maxima of vertex-to-surface distances, the quantity
//       MeshSimilarity's "Point to Surface" HausdorffDistance reports. Timed: the two calls
//       (each builds its AABB tree); reading and soup repair are outside the timing.
//   ligament_bench_core tetgen surface.off switches [repeats]
//       TetGen 1.5's library entry point tetrahedralize(switches, in, out) on the surface as a
//       plain PLC (one triangle facet each): what TetrahedralizeLigament wraps. Timed: the call.
//   ligament_bench_core similarity A.off B.off p2p|p2s threads [repeats]
//       ligament::computeSimilarity alone (the core of MeshSimilarity), for profiling.
//   ligament_bench_core register reference.off target.off rank threads
//       RegisterShapeModel's core: lowRankApproximation (multi-scale kernel, defaults) then
//       fitShapeModel (default schedule), for profiling.
//
// Prints one JSON object on stdout: {"seconds": [..], ...}. Exit 2 on bad arguments / files.
#include "GaussianProcess.h"
#include "ShapeModelFitting.h"
#include "Similarity.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include <tetgen.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Soup
{
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> faces;
};

Soup readSoup(const std::string& path)
{
  Soup s;
  if (!CGAL::IO::read_polygon_soup(path, s.points, s.faces) || s.points.empty() || s.faces.empty())
  {
    std::cerr << "ligament_bench_core: cannot read a non-empty polygon soup from '" << path
              << "' (an OFF/PLY/STL/OBJ file with triangles is needed)\n";
    std::exit(2);
  }
  return s;
}

/// A CGAL Surface_mesh of the soup: repaired (duplicate/degenerate faces removed) and
/// oriented; orient_polygon_soup duplicates the non-manifold vertices of real bones, which
/// changes neither the surface nor its set of vertex positions.
SurfaceMesh surfaceMesh(Soup s)
{
  PMP::repair_polygon_soup(s.points, s.faces);
  PMP::orient_polygon_soup(s.points, s.faces);
  SurfaceMesh m;
  PMP::polygon_soup_to_polygon_mesh(s.points, s.faces, m);
  return m;
}

double now()
{
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

std::string list(const std::vector<double>& v)
{
  std::ostringstream o;
  o.precision(17);
  o << "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    o << (i ? ", " : "") << v[i];
  o << "]";
  return o.str();
}

int cgalHausdorff(const std::string& a, const std::string& b, int repeats)
{
  const SurfaceMesh ma = surfaceMesh(readSoup(a));
  const SurfaceMesh mb = surfaceMesh(readSoup(b));
  const auto np = CGAL::parameters::do_sample_vertices(true).do_sample_edges(false).do_sample_faces(false);
  std::vector<double> seconds;
  double ab = 0, ba = 0;
  for (int r = 0; r < repeats; ++r)
  {
    const double t0 = now();
    ab = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(ma, mb, np, CGAL::parameters::default_values());
    ba = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(mb, ma, np, CGAL::parameters::default_values());
    seconds.push_back(now() - t0);
  }
  std::printf("{\"seconds\": %s, \"a_to_b\": %.17g, \"b_to_a\": %.17g, \"hausdorff\": %.17g, "
              "\"vertices_a\": %zu, \"vertices_b\": %zu}\n",
    list(seconds).c_str(), ab, ba, std::max(ab, ba), static_cast<std::size_t>(ma.number_of_vertices()),
    static_cast<std::size_t>(mb.number_of_vertices()));
  return 0;
}

int tetgenDirect(const std::string& path, const std::string& switches, int repeats)
{
  const Soup s = readSoup(path);
  std::vector<double> seconds;
  long tets = 0, nodes = 0;
  for (int r = 0; r < repeats; ++r)
  {
    tetgenio in, out;
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(s.points.size());
    in.pointlist = new REAL[3 * s.points.size()];
    for (std::size_t i = 0; i < s.points.size(); ++i)
      for (int k = 0; k < 3; ++k)
        in.pointlist[3 * i + k] = s.points[i][k];
    in.numberoffacets = static_cast<int>(s.faces.size());
    in.facetlist = new tetgenio::facet[s.faces.size()];
    for (std::size_t f = 0; f < s.faces.size(); ++f)
    {
      tetgenio::facet& fc = in.facetlist[f];
      tetgenio::init(&fc);
      fc.numberofpolygons = 1;
      fc.polygonlist = new tetgenio::polygon[1];
      tetgenio::init(&fc.polygonlist[0]);
      fc.polygonlist[0].numberofvertices = static_cast<int>(s.faces[f].size());
      fc.polygonlist[0].vertexlist = new int[s.faces[f].size()];
      for (std::size_t k = 0; k < s.faces[f].size(); ++k)
        fc.polygonlist[0].vertexlist[k] = static_cast<int>(s.faces[f][k]);
    }
    std::vector<char> sw(switches.begin(), switches.end());
    sw.push_back('\0');
    const double t0 = now();
    try
    {
      tetrahedralize(sw.data(), &in, &out);
    }
    catch (int code)
    {
      std::cerr << "ligament_bench_core: TetGen failed with error " << code << "\n";
      return 1;
    }
    seconds.push_back(now() - t0);
    tets = out.numberoftetrahedra;
    nodes = out.numberofpoints;
  }
  std::printf("{\"seconds\": %s, \"tets\": %ld, \"nodes\": %ld, \"surface_vertices\": %zu}\n",
    list(seconds).c_str(), tets, nodes, s.points.size());
  return 0;
}

std::vector<ligament::Vec3> corePoints(const Soup& s)
{
  std::vector<ligament::Vec3> p;
  p.reserve(s.points.size());
  for (const Point& q : s.points)
    p.emplace_back(q.x(), q.y(), q.z());
  return p;
}

ligament::TriMesh coreMesh(const Soup& s)
{
  ligament::TriMesh m;
  m.points = corePoints(s);
  for (const auto& f : s.faces)
    if (f.size() == 3)
      m.triangles.push_back({ { static_cast<int>(f[0]), static_cast<int>(f[1]), static_cast<int>(f[2]) } });
  return m;
}

int similarity(const std::string& a, const std::string& b, const std::string& method, int threads, int repeats)
{
  const ligament::TriMesh ma = coreMesh(readSoup(a)), mb = coreMesh(readSoup(b));
  ligament::SimilarityOptions o;
  o.method = method == "p2s" ? ligament::DistanceMethod::PointToSurface : ligament::DistanceMethod::PointToPoint;
  o.threads = threads;
  std::vector<double> seconds;
  ligament::SimilarityResult r;
  for (int i = 0; i < repeats; ++i)
  {
    const double t0 = now();
    r = ligament::computeSimilarity(ma, mb, o);
    seconds.push_back(now() - t0);
  }
  std::printf("{\"seconds\": %s, \"hausdorff\": %.17g, \"mean_a_to_b\": %.17g, \"mean_b_to_a\": %.17g}\n",
    list(seconds).c_str(), r.hausdorffDistance, r.meshToReference.mean, r.referenceToMesh.mean);
  return 0;
}

int registration(const std::string& ref, const std::string& target, int rank, int threads)
{
  const ligament::TriMesh mr = coreMesh(readSoup(ref)), mt = coreMesh(readSoup(target));
  ligament::LowRankOptions lr;
  lr.rank = rank;
  lr.threads = threads;
  const double t0 = now();
  const ligament::ShapeModel model =
    ligament::lowRankApproximation(mr, *ligament::makeMultiScaleKernel({}), lr);
  const double t1 = now();
  ligament::FittingOptions fo;
  fo.threads = threads;
  const ligament::FittingResult fit = ligament::fitShapeModel(model, mt, fo);
  const double t2 = now();
  std::printf("{\"seconds\": [%.6f], \"lowrank\": %.6f, \"fitting\": %.6f, \"mean\": %.17g, "
              "\"rms\": %.17g, \"evaluations\": %d}\n",
    t2 - t0, t1 - t0, t2 - t1, fit.meanDistance, fit.rmsDistance, fit.evaluations);
  return 0;
}

int usage()
{
  std::cerr << "usage: ligament_bench_core cgal-hausdorff A.off B.off [repeats]\n"
               "       ligament_bench_core tetgen surface.off switches [repeats]\n"
               "       ligament_bench_core similarity A.off B.off p2p|p2s threads [repeats]\n"
               "       ligament_bench_core register reference.off target.off rank threads\n";
  return 2;
}

} // namespace

int main(int argc, char** argv)
{
  const std::vector<std::string> args(argv + 1, argv + argc);
  auto count = [&](std::size_t i, int fallback) { return args.size() > i ? std::max(1, std::atoi(args[i].c_str())) : fallback; };
  try
  {
    if (args.size() >= 3 && args[0] == "cgal-hausdorff")
      return cgalHausdorff(args[1], args[2], count(3, 1));
    if (args.size() >= 3 && args[0] == "tetgen")
      return tetgenDirect(args[1], args[2], count(3, 1));
    if (args.size() >= 5 && args[0] == "similarity")
      return similarity(args[1], args[2], args[3], std::atoi(args[4].c_str()), count(5, 1));
    if (args.size() >= 5 && args[0] == "register")
      return registration(args[1], args[2], count(3, 100), std::atoi(args[4].c_str()));
  }
  catch (const std::exception& e)
  {
    std::cerr << "ligament_bench_core: " << e.what() << "\n";
    return 1;
  }
  return usage();
}
