// Tetrahedralization of closed surfaces (TetGen): volume, orientation, quality, labels, errors.
#include "Extrusion.h"
#include "MeshChecks.h"
#include "Tetrahedralize.h"

#include <Eigen/Geometry>
#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

using namespace ligament;
using namespace ligament::testing;

namespace
{
/// Unit-ish box [0,a]x[0,b]x[0,c], outward, 12 triangles.
TriMesh box(double a, double b, double c)
{
  TriMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        m.points.emplace_back(i * a, j * b, k * c);
  auto q = [&](int p0, int p1, int p2, int p3) {
    m.triangles.push_back({ p0, p1, p2 });
    m.triangles.push_back({ p0, p2, p3 });
  };
  q(0, 2, 3, 1); // z=0, normal -z
  q(4, 5, 7, 6); // z=c, +z
  q(0, 1, 5, 4); // y=0, -y
  q(2, 6, 7, 3); // y=b, +y
  q(0, 4, 6, 2); // x=0, -x
  q(1, 3, 7, 5); // x=a, +x
  return m;
}

/// A 10x12 sheet with the two long edges labelled 1 (x=0) and 2 (x=w), extruded by t.
struct LabelledSolid
{
  TriMesh surface;
  std::vector<int> labels;
};
LabelledSolid labelledSlab(int nx, int ny, double w, double h, double t)
{
  const TriMesh sheet = gridSheet(nx, ny, w, h);
  ExtrusionOptions eo;
  eo.thickness = t;
  const ExtrudedSolid solid = extrudeSheet(sheet, eo);
  LabelledSolid s;
  s.surface = solid.surface;
  for (int src : solid.sourceVertex)
  {
    const int i = src % (nx + 1);
    s.labels.push_back(i == 0 ? 1 : (i == nx ? 2 : 0));
  }
  return s;
}

/// Boundary faces (sorted node triples) of a tet mesh and how often each occurs.
std::map<std::array<int, 3>, int> faceCount(const TetMesh& m)
{
  std::map<std::array<int, 3>, int> c;
  for (const auto& t : m.tets)
    for (int k = 0; k < 4; ++k)
    {
      std::array<int, 3> f;
      int j = 0;
      for (int l = 0; l < 4; ++l)
        if (l != k)
          f[static_cast<std::size_t>(j++)] = t[static_cast<std::size_t>(l)];
      std::sort(f.begin(), f.end());
      ++c[f];
    }
  return c;
}
} // namespace

TEST(Tetrahedralize, RadiusEdgeRatioOfRegularTetrahedron)
{
  const Vec3 a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  EXPECT_NEAR(radiusEdgeRatio(a, b, c, d), std::sqrt(6.0) / 4.0, 1e-12);
  TetMesh m;
  m.points = { a, b, c, d };
  m.tets = { { 0, 1, 2, 3 } };
  TetQuality q = tetQuality(m);
  // Orientation of this ordering: fix it to positive.
  if (q.inverted)
  {
    m.tets[0] = { 0, 1, 3, 2 };
    q = tetQuality(m);
  }
  EXPECT_EQ(q.inverted, 0u);
  EXPECT_NEAR(q.minDihedralAngle, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(q.maxDihedralAngle, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(q.volume, 8.0 / 3.0, 1e-12);
}

TEST(Tetrahedralize, BoxIsFilledWithPositiveTetsOfExactVolumeAndBoundedQuality)
{
  const TriMesh b = box(2.0, 3.0, 1.5);
  TetrahedralizeOptions opt;
  opt.maxRadiusEdgeRatio = 1.2; // the 6-tet split of this box has 1.30: TetGen must refine
  const TetrahedralizeResult r = tetrahedralizeSurface(b, {}, opt);
  EXPECT_EQ(r.quality.inverted, 0u);
  EXPECT_NEAR(r.quality.volume / 9.0, 1.0, 1e-9);
  EXPECT_NEAR(r.surfaceVolume, 9.0, 1e-12);
  // Our own measure of the bound TetGen was given (TetGen applies it after refinement).
  EXPECT_LE(tetQuality(r.mesh).maxRadiusEdgeRatio, 1.2 + 1e-9);
  EXPECT_LE(r.quality.maxRadiusEdgeRatio, 1.2 + 1e-9);
  EXPECT_GT(r.mesh.tets.size(), 6u);
  for (std::size_t i = 0; i < b.points.size(); ++i)
  {
    EXPECT_EQ(r.mesh.points[i], b.points[i]);
    EXPECT_EQ(r.origin[i].vertex, static_cast<int>(i));
  }
  EXPECT_EQ(r.switches, "pzQq1.2");
}

TEST(Tetrahedralize, ExtrudedSheetKeepsLabelledVerticesAndMeetsTheBound)
{
  const LabelledSolid s = labelledSlab(10, 12, 9.7, 30.0, 1.3);
  for (bool preserve : { false, true })
  {
    TetrahedralizeOptions opt;
    opt.maxRadiusEdgeRatio = 1.5;
    opt.preserveBoundary = preserve;
    const TetrahedralizeResult r = tetrahedralizeSurface(s.surface, s.labels, opt);
    SCOPED_TRACE(preserve ? "preserve boundary" : "free boundary");
    EXPECT_EQ(r.quality.inverted, 0u);
    EXPECT_NEAR(r.quality.volume / (9.7 * 30.0 * 1.3), 1.0, 1e-9);
    ASSERT_GE(r.mesh.points.size(), s.surface.points.size());
    for (std::size_t i = 0; i < s.surface.points.size(); ++i)
    {
      ASSERT_EQ(r.mesh.points[i], s.surface.points[i]);
      ASSERT_EQ(r.labels[i], s.labels[i]);
    }
    // Steiner points: label 1/2 only on the walls x=0 / x=w, everything else 0.
    for (std::size_t i = s.surface.points.size(); i < r.mesh.points.size(); ++i)
    {
      const Vec3& p = r.mesh.points[i];
      const int expected = std::abs(p.x()) < 1e-9 ? 1 : (std::abs(p.x() - 9.7) < 1e-9 ? 2 : 0);
      EXPECT_EQ(r.labels[i], expected) << "node " << i << " at " << p.transpose();
    }
    if (!preserve)
      EXPECT_LE(r.quality.maxRadiusEdgeRatio, 1.5 + 1e-9);
    std::cout << (preserve ? "[-Y] " : "[   ] ") << r.switches << ": " << r.mesh.points.size()
              << " nodes, " << r.mesh.tets.size() << " tets, radius-edge "
              << r.quality.minRadiusEdgeRatio << ".." << r.quality.maxRadiusEdgeRatio
              << ", dihedral " << r.quality.minDihedralAngle << ".." << r.quality.maxDihedralAngle
              << "\n";
  }
}

TEST(Tetrahedralize, TimingOfTenByTwelveSheetExtrudedBy1_3mm)
{
  // Performance goal of the chain: sheet + extrusion + TetGen of one ligament of ~10x12
  // samples under 0.5 s. Reports the first (cold) run and the median of 5.
  using Clock = std::chrono::steady_clock;
  std::vector<double> total, tetgen;
  std::size_t tets = 0, nodes = 0;
  for (int run = 0; run < 5; ++run)
  {
    const auto t0 = Clock::now();
    const LabelledSolid s = labelledSlab(10, 12, 9.7, 30.0, 1.3);
    const TetrahedralizeResult r = tetrahedralizeSurface(s.surface, s.labels, {});
    total.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    tetgen.push_back(r.seconds.tetgen);
    tets = r.mesh.tets.size();
    nodes = r.mesh.points.size();
    if (run == 0)
      std::cout << "10x12 sheet, 1.3 mm, first run: extrusion + tetrahedralization "
                << total[0] * 1e3 << " ms (TetGen " << r.seconds.tetgen * 1e3 << ", checks "
                << r.seconds.checks * 1e3 << ", labels " << r.seconds.labels * 1e3
                << ", quality " << r.seconds.quality * 1e3 << " ms)\n";
  }
  const double first = total[0];
  std::sort(total.begin(), total.end());
  std::sort(tetgen.begin(), tetgen.end());
  std::cout << "10x12 sheet, 1.3 mm, median of 5: " << total[2] * 1e3 << " ms (TetGen "
            << tetgen[2] * 1e3 << " ms), " << tets << " tets, " << nodes << " nodes\n";
  EXPECT_LT(total[2], 0.5);
  EXPECT_LT(first, 0.5);
}

TEST(Tetrahedralize, RemeshingKeepsLabelledVerticesAndRefinesTheSurface)
{
  const LabelledSolid s = labelledSlab(10, 12, 9.7, 30.0, 1.3);
  TetrahedralizeOptions opt;
  opt.targetEdgeLength = 0.8;
  opt.preserveBoundary = true;
  const TetrahedralizeResult r = tetrahedralizeSurface(s.surface, s.labels, opt);
  EXPECT_EQ(r.quality.inverted, 0u);
  EXPECT_NEAR(r.quality.volume / (9.7 * 30.0 * 1.3), 1.0, 1e-6); // flat faces: exact up to fp
  std::set<int> kept;
  for (std::size_t i = 0; i < r.origin.size(); ++i)
    if (r.origin[i].vertex >= 0)
    {
      const int v = r.origin[i].vertex;
      EXPECT_EQ(r.mesh.points[i], s.surface.points[static_cast<std::size_t>(v)]);
      EXPECT_EQ(r.labels[i], s.labels[static_cast<std::size_t>(v)]);
      kept.insert(v);
    }
  for (std::size_t v = 0; v < s.labels.size(); ++v)
    if (s.labels[v] != 0)
      EXPECT_TRUE(kept.count(static_cast<int>(v))) << "labelled vertex " << v << " was moved";
  EXPECT_GT(r.mesh.points.size(), 2 * s.surface.points.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    const Vec3& p = r.mesh.points[i];
    const int expected = std::abs(p.x()) < 1e-9 ? 1 : (std::abs(p.x() - 9.7) < 1e-9 ? 2 : 0);
    EXPECT_EQ(r.labels[i], expected) << "node " << i << " at " << p.transpose();
  }
}

TEST(Tetrahedralize, PreserveBoundaryKeepsTheInputTrianglesAndMaxVolumeBoundsTets)
{
  const TriMesh b = box(1, 1, 1);
  TetrahedralizeOptions opt;
  opt.preserveBoundary = true;
  opt.maxVolume = 0.01;
  TetrahedralizeResult r = tetrahedralizeSurface(b, {}, opt);
  std::size_t boundary = 0;
  for (const auto& [f, n] : faceCount(r.mesh))
  {
    EXPECT_LE(n, 2);
    boundary += n == 1;
  }
  EXPECT_EQ(boundary, 12u);
  // With -Y and 12 boundary triangles TetGen cannot honour -a (every tet touches the
  // boundary); without -Y it can.
  opt.preserveBoundary = false;
  r = tetrahedralizeSurface(b, {}, opt);
  EXPECT_EQ(r.quality.inverted, 0u);
  EXPECT_NEAR(r.quality.volume, 1.0, 1e-9);
  for (const auto& t : r.mesh.tets)
  {
    const double v = (r.mesh.points[static_cast<std::size_t>(t[1])] - r.mesh.points[static_cast<std::size_t>(t[0])])
                       .cross(r.mesh.points[static_cast<std::size_t>(t[2])] - r.mesh.points[static_cast<std::size_t>(t[0])])
                       .dot(r.mesh.points[static_cast<std::size_t>(t[3])] - r.mesh.points[static_cast<std::size_t>(t[0])]) / 6;
    EXPECT_LE(v, 0.01 + 1e-12);
  }
}

TEST(Tetrahedralize, RefusesOpenNonManifoldAndSelfIntersectingInput)
{
  TetrahedralizeOptions opt;
  EXPECT_THROW(tetrahedralizeSurface(TriMesh{}, {}, opt), InputError);
  EXPECT_THROW(tetrahedralizeSurface(gridSheet(3, 3, 1, 1), {}, opt), InputError); // open
  TriMesh flipped = box(1, 1, 1);
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_THROW(tetrahedralizeSurface(flipped, {}, opt), InputError);
  EXPECT_THROW(tetrahedralizeSurface(box(1, 1, 1), { 1, 2 }, opt), InputError); // label count

  // Two boxes overlapping: closed, manifold, oriented, but self-intersecting.
  TriMesh two = box(1, 1, 1);
  const TriMesh other = box(1, 1, 1);
  for (const Vec3& p : other.points)
    two.points.push_back(p + Vec3(0.5, 0.5, 0.5));
  for (auto t : other.triangles)
  {
    for (int& v : t)
      v += 8;
    two.triangles.push_back(t);
  }
  try
  {
    tetrahedralizeSurface(two, {}, opt);
    FAIL() << "self-intersecting input accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("intersects itself"), std::string::npos) << e.what();
  }

  // Without CGAL's pre-check TetGen's own test fires (error 3) and becomes an AlgorithmError.
  opt.checkSelfIntersection = false;
  try
  {
    tetrahedralizeSurface(two, {}, opt);
    FAIL() << "TetGen accepted a self-intersecting surface";
  }
  catch (const AlgorithmError& e)
  {
    EXPECT_NE(std::string(e.what()).find("error 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("intersects itself"), std::string::npos) << e.what();
  }
}

TEST(Tetrahedralize, RefusesBadOptions)
{
  const TriMesh b = box(1, 1, 1);
  auto bad = [&](auto set) {
    TetrahedralizeOptions opt;
    set(opt);
    EXPECT_THROW(tetrahedralizeSurface(b, {}, opt), InputError);
  };
  bad([](TetrahedralizeOptions& o) { o.maxRadiusEdgeRatio = 0.9; });
  bad([](TetrahedralizeOptions& o) { o.maxRadiusEdgeRatio = -1; });
  bad([](TetrahedralizeOptions& o) { o.maxRadiusEdgeRatio = std::nan(""); });
  bad([](TetrahedralizeOptions& o) { o.minDihedralAngle = -1; });
  bad([](TetrahedralizeOptions& o) { o.minDihedralAngle = 40; });
  bad([](TetrahedralizeOptions& o) { o.maxVolume = -0.1; });
  bad([](TetrahedralizeOptions& o) { o.targetEdgeLength = -0.1; });
  bad([](TetrahedralizeOptions& o) { o.targetEdgeLength = 1e-5; }); // far too many triangles
}

TEST(Tetrahedralize, TetGenErrorCodesHaveClearMessages)
{
  for (int code : { 1, 2, 3, 4, 5, 10, 42 })
  {
    const std::string m = tetgenErrorMessage(code, "pzQq1.5");
    EXPECT_NE(m.find("error " + std::to_string(code)), std::string::npos) << m;
    EXPECT_NE(m.find("pzQq1.5"), std::string::npos) << m;
  }
  EXPECT_NE(tetgenErrorMessage(1, "").find("out of memory"), std::string::npos);
  EXPECT_NE(tetgenErrorMessage(3, "").find("intersects itself"), std::string::npos);
  EXPECT_NE(tetgenErrorMessage(4, "").find("small input feature"), std::string::npos);
  EXPECT_NE(tetgenErrorMessage(5, "").find("very close"), std::string::npos);
}

TEST(Tetrahedralize, CarryValuesUsesTheCommonValueOfTheSimplex)
{
  std::vector<NodeOrigin> o(4);
  o[0].vertex = 1;
  o[1].simplex = { 0, 1, -1 };   // on edge 0-1
  o[2].simplex = { 0, 1, 2 };    // inside triangle 0-1-2
  // o[3]: interior
  const std::vector<int> v = { 7, 7, 3 };
  const std::vector<int> c = carryValues(o, v, -1);
  EXPECT_EQ(c, (std::vector<int>{ 7, 7, -1, -1 }));
}
