// LigamentSheet on analytic geometry: two parallel cylinders, where the sheet's width, length,
// contact lines and plane are known exactly.
#include "BoneAxis.h"
#include "Extrusion.h"
#include "LigamentSheet.h"
#include "MeshChecks.h"

#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace ligament;
using namespace ligament::testing;

namespace
{
constexpr double kRA = 8.0, kRB = 7.0, kD = 30.0, kH = 100.0;

struct TwoCylinders : ::testing::Test
{
  // Bone A around x = 0, bone B around x = 30; 0.5 mm rings, 96 vertices around.
  Bone a{ cylinder(0, kRA, kH, 96, 200), "bone A" };
  Bone b{ cylinder(kD, kRB, kH, 96, 200, M_PI), "bone B" };
  SheetCorners corners()
  {
    return { Vec3(kRA, 0, 55), Vec3(kRA, 0, 45), Vec3(kD - kRB, 0, 55), Vec3(kD - kRB, 0, 45) };
  }
};
} // namespace

TEST(BoneAxis, CylinderAxisAndLength)
{
  const BoneFrame f = boneMainAxis(cylinder(0, 5, 120, 48, 60));
  EXPECT_NEAR(std::abs(f.axis.z()), 1.0, 1e-9);
  EXPECT_NEAR(f.length, 120.0, 1e-9);
  EXPECT_NEAR(f.centroid.z(), 60.0, 1e-6);
}

void checkSheet(const LigamentSheetResult& r, const TriMesh& meshA, const TriMesh& meshB,
  double widthTolerance)
{
  ASSERT_EQ(r.sheet.points.size(), 10u * 12u);
  EXPECT_EQ(r.sheet.triangles.size(), 2u * 9u * 11u);
  EXPECT_NEAR(r.widthA, 10.0, widthTolerance);
  EXPECT_NEAR(r.widthB, 10.0, widthTolerance);
  EXPECT_NEAR(r.length, kD - kRA - kRB, 1e-9);

  int contactA = 0, contactB = 0;
  for (std::size_t k = 0; k < r.sheet.points.size(); ++k)
  {
    const Vec3& p = r.sheet.points[k];
    EXPECT_NEAR(p.y(), 0.0, 1e-9); // the sheet lies in the plane of the two axes
    // Never inside either cylinder.
    EXPECT_GE(std::hypot(p.x(), p.y()), kRA - 1e-9);
    EXPECT_GE(std::hypot(p.x() - kD, p.y()), kRB - 1e-9);
    if (r.boneContact[k] == 0)
    {
      EXPECT_EQ(r.boneVertexId[k], -1);
      continue;
    }
    // Every contact vertex is a vertex of the output bone, exactly.
    const TriMesh& bone = r.boneContact[k] == 1 ? meshA : meshB;
    const int id = r.boneVertexId[k];
    ASSERT_GE(id, 0);
    EXPECT_EQ(bone.points[static_cast<std::size_t>(id)], p);
    (r.boneContact[k] == 1 ? contactA : contactB)++;
  }
  EXPECT_EQ(contactA, 10);
  EXPECT_EQ(contactB, 10);

  const SurfaceReport rep = analyseSurface(r.sheet);
  EXPECT_TRUE(rep.manifold());
  EXPECT_TRUE(rep.consistentlyOriented());
  EXPECT_EQ(rep.degenerateTriangles, 0u);
  EXPECT_NEAR(rep.area, r.widthA * r.length, 1e-6); // a rectangle
  // Orientation: normals along (A2 - A1) x (B1 - A1) = (-z) x (+x) = -y.
  const auto& t = r.sheet.triangles[0];
  const Vec3 n = (r.sheet.points[t[1]] - r.sheet.points[t[0]])
                   .cross(r.sheet.points[t[2]] - r.sheet.points[t[0]]);
  EXPECT_LT(n.y(), 0);
}

TEST_F(TwoCylinders, SheetHasKnownWidthLengthAndContactLines)
{
  // Default: the contact points are inserted into refined copies of the bones, so the
  // widths are exact (no snapping to the 0.5 mm rings).
  const LigamentSheetResult r = buildLigamentSheet(a, b, corners(), SheetOptions{});
  checkSheet(r, r.refinedA.mesh, r.refinedB.mesh, 1e-9);
  // The refined bones: the original vertices first, unchanged; the surface as before.
  const std::pair<const Bone*, const RefinedSurface*> pairs[2] = { { &a, &r.refinedA },
    { &b, &r.refinedB } };
  for (const auto& pr : pairs)
  {
    const TriMesh& before = pr.first->mesh();
    const TriMesh& after = pr.second->mesh;
    ASSERT_GE(after.points.size(), before.points.size());
    for (std::size_t i = 0; i < before.points.size(); ++i)
      EXPECT_EQ(after.points[i], before.points[i]);
    const SurfaceReport rb = analyseSurface(before), ra = analyseSurface(after);
    EXPECT_TRUE(ra.closed());
    EXPECT_TRUE(ra.manifold());
    EXPECT_TRUE(ra.consistentlyOriented());
    EXPECT_EQ(ra.degenerateTriangles, 0u);
    EXPECT_NEAR(ra.area, rb.area, 1e-9 * rb.area);
    EXPECT_NEAR(ra.signedVolume, rb.signedVolume, 1e-9 * rb.signedVolume);
    // 10 contact points, the end ones on ring vertices (z = 45 and 55 at theta = 0): 8 new
    EXPECT_EQ(pr.second->inserted + pr.second->reused, 10);
  }
}

TEST_F(TwoCylinders, SnappedContactVerticesAreExistingBoneVertices)
{
  SheetOptions opt;
  opt.contactMode = ContactMode::Snap;
  const LigamentSheetResult r = buildLigamentSheet(a, b, corners(), opt);
  checkSheet(r, a.mesh(), b.mesh(), 0.5 + 1e-9); // rings every 0.5 mm
  EXPECT_TRUE(r.refinedA.mesh.points.empty());
}

TEST_F(TwoCylinders, MidPointAndWidthGiveTheSameSheet)
{
  const SheetCorners c =
    cornersFromMidPoints(Vec3(kRA, 0, 50), 10.0, Vec3(0, 0, 1), Vec3(kD - kRB, 0, 50), 10.0,
      Vec3(0, 0, -1)); // opposite axis signs are reconciled
  const LigamentSheetResult r1 = buildLigamentSheet(a, b, c, SheetOptions{});
  const LigamentSheetResult r2 = buildLigamentSheet(a, b, corners(), SheetOptions{});
  ASSERT_EQ(r1.sheet.points.size(), r2.sheet.points.size());
  for (std::size_t k = 0; k < r1.sheet.points.size(); ++k)
    EXPECT_LT((r1.sheet.points[k] - r2.sheet.points[k]).norm(), 1e-9);
}

TEST_F(TwoCylinders, SampleCountsAreHonoured)
{
  SheetOptions opt;
  opt.intraBoneSamples = 5;
  opt.interBoneSamples = 3;
  const LigamentSheetResult r = buildLigamentSheet(a, b, corners(), opt);
  EXPECT_EQ(r.sheet.points.size(), 15u);
  EXPECT_EQ(r.sheet.triangles.size(), 16u);
}

TEST_F(TwoCylinders, ProjectedContactPointsLieOnTheSurface)
{
  SheetOptions opt;
  opt.contactMode = ContactMode::Project;
  SheetCorners c = corners();
  c.a1 = Vec3(kRA * std::cos(0.01), kRA * std::sin(0.01), 55.2);
  const LigamentSheetResult r = buildLigamentSheet(a, b, c, opt);
  EXPECT_NEAR(r.widthA, 10.2, 0.01);
  for (std::size_t k = 0; k < r.sheet.points.size(); ++k)
    if (r.boneContact[k] != 0)
      EXPECT_EQ(r.boneVertexId[k], -1);
}

TEST_F(TwoCylinders, SheetExtrudesToSolidOfAreaTimesThickness)
{
  const LigamentSheetResult r = buildLigamentSheet(a, b, corners(), SheetOptions{});
  ExtrusionOptions eo;
  eo.thickness = 1.3;
  const ExtrudedSolid s = extrudeSheet(r.sheet, eo);
  const SurfaceReport rep = analyseSurface(s.surface);
  EXPECT_TRUE(rep.closed());
  EXPECT_TRUE(rep.consistentlyOriented());
  EXPECT_NEAR(rep.signedVolume, surfaceArea(r.sheet) * 1.3, 1e-6);
}

TEST_F(TwoCylinders, BadLandmarksAreRefused)
{
  SheetOptions opt;
  opt.cornerLabels = { "CBP_R", "CBD_R", "CBP_U", "CBD_U" };
  SheetCorners far = corners();
  far.a1.x() += 20; // 20 mm off the bone
  try
  {
    buildLigamentSheet(a, b, far, opt);
    FAIL() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("CBP_R"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mm from bone A"), std::string::npos) << e.what();
  }
  // On the far side of bone A: the sheet would cross it.
  SheetCorners wrongSide = corners();
  wrongSide.a1 = Vec3(-kRA, 0, 55);
  wrongSide.a2 = Vec3(-kRA, 0, 45);
  EXPECT_THROW(buildLigamentSheet(a, b, wrongSide, opt), InputError);
  SheetCorners nan = corners();
  nan.b2.z() = std::nan("");
  EXPECT_THROW(buildLigamentSheet(a, b, nan, opt), InputError);
  SheetCorners same = corners();
  same.a2 = same.a1;
  EXPECT_THROW(buildLigamentSheet(a, b, same, opt), InputError);
  opt.intraBoneSamples = 1;
  EXPECT_THROW(buildLigamentSheet(a, b, corners(), opt), InputError);
  EXPECT_THROW(cornersFromMidPoints(Vec3::Zero(), 0.0, Vec3::UnitZ(), Vec3::UnitX(), 5, Vec3::UnitZ()),
    InputError);
  EXPECT_THROW(cornersFromMidPoints(Vec3::Zero(), 5.0, Vec3::Zero(), Vec3::UnitX(), 5, Vec3::UnitZ()),
    InputError);
}

TEST(LigamentSheetBones, CoarseBoneGetsFewerSamplesEachOnItsOwnVertex)
{
  // 2.5 mm rings: 10 samples over 10 mm cannot each have a ring vertex; 5 samples (z = 45,
  // 47.5, 50, 52.5, 55) can. The sheet is 5 x 12, manifold, oriented, without slivers.
  Bone a{ cylinder(0, kRA, kH, 24, 40), "bone A" };
  Bone b{ cylinder(kD, kRB, kH, 24, 40, M_PI), "bone B" };
  const SheetCorners c{ Vec3(kRA, 0, 55), Vec3(kRA, 0, 45), Vec3(kD - kRB, 0, 55),
    Vec3(kD - kRB, 0, 45) };
  SheetOptions snap;
  snap.contactMode = ContactMode::Snap; // the paper's snapping to existing vertices
  const LigamentSheetResult r = buildLigamentSheet(a, b, c, snap);
  EXPECT_EQ(r.intraBoneSamples, 5);
  EXPECT_EQ(r.sheet.points.size(), 5u * 12u);
  std::set<int> idsA;
  for (std::size_t k = 0; k < r.sheet.points.size(); ++k)
    if (r.boneContact[k] == 1)
    {
      idsA.insert(r.boneVertexId[k]);
      EXPECT_EQ(a.mesh().points[static_cast<std::size_t>(r.boneVertexId[k])], r.sheet.points[k]);
    }
  EXPECT_EQ(idsA.size(), 5u);
  EXPECT_NEAR(r.widthA, 10.0, 1e-9);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("5 intra-bone samples instead of 10"), std::string::npos);
  const SurfaceReport rep = analyseSurface(r.sheet);
  EXPECT_TRUE(rep.manifold());
  EXPECT_TRUE(rep.consistentlyOriented());
  EXPECT_EQ(rep.degenerateTriangles, 0u);
  EXPECT_NEAR(rep.area, 10.0 * (kD - kRA - kRB), 1e-6);
}

TEST(LigamentSheetBones, FarTooCoarseBoneIsRefusedWithAdvice)
{
  // One ring every 100 mm: even the two ends of the contact line snap to a single vertex.
  Bone a{ cylinder(0, kRA, kH, 24, 1), "bone A" };
  Bone b{ cylinder(kD, kRB, kH, 24, 1, M_PI), "bone B" };
  const SheetCorners c{ Vec3(kRA, 0, 30), Vec3(kRA, 0, 20), Vec3(kD - kRB, 0, 30),
    Vec3(kD - kRB, 0, 20) };
  SheetOptions snap;
  snap.contactMode = ContactMode::Snap;
  try
  {
    buildLigamentSheet(a, b, c, snap);
    FAIL() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("snap to the same vertex"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ContactVertices Insert"), std::string::npos) << e.what();
  }
}

TEST(LigamentSheetBones, InsertedContactsKeepEverySampleOnACoarseBone)
{
  // The same far too coarse bones (and the 2.5 mm rings above): inserted into the bones, all
  // 10 samples (0.5 mm apart, far closer than the rings) have a vertex of their own, exactly
  // on the contact line, and the refined bone is closed, manifold and as large as before.
  for (const int rings : { 1, 40 })
  {
    Bone a{ cylinder(0, kRA, kH, 24, rings), "bone A" };
    Bone b{ cylinder(kD, kRB, kH, 24, rings, M_PI), "bone B" };
    const SheetCorners c{ Vec3(kRA, 0, 30), Vec3(kRA, 0, 25.5), Vec3(kD - kRB, 0, 30),
      Vec3(kD - kRB, 0, 25.5) }; // 4.5 mm wide
    const LigamentSheetResult r = buildLigamentSheet(a, b, c, SheetOptions{});
    EXPECT_EQ(r.intraBoneSamples, 10) << rings;
    EXPECT_NEAR(r.widthA, 4.5, 1e-9) << rings;
    EXPECT_NEAR(r.widthB, 4.5, 1e-9) << rings;
    std::set<int> ids;
    for (std::size_t k = 0; k < r.sheet.points.size(); ++k)
      if (r.boneContact[k] == 1)
      {
        ids.insert(r.boneVertexId[k]);
        EXPECT_EQ(r.refinedA.mesh.points[static_cast<std::size_t>(r.boneVertexId[k])],
          r.sheet.points[k]);
        EXPECT_NEAR(r.sheet.points[k].x(), kRA, 1e-9);
      }
    EXPECT_EQ(ids.size(), 10u) << rings;
    const SurfaceReport before = analyseSurface(a.mesh()), after = analyseSurface(r.refinedA.mesh);
    EXPECT_TRUE(after.closed() && after.manifold() && after.consistentlyOriented()) << rings;
    EXPECT_EQ(after.degenerateTriangles, 0u) << rings;
    EXPECT_NEAR(after.area, before.area, 1e-9 * before.area) << rings;
    const SurfaceReport rep = analyseSurface(r.sheet);
    EXPECT_EQ(rep.degenerateTriangles, 0u);
    EXPECT_NEAR(rep.area, 4.5 * (kD - kRA - kRB), 1e-6);
  }
}

TEST(LigamentSheetBones, FibresOfANarrowRibbonAreKeptApart)
{
  // A 3.2 mm attachment whose fibres run at 20 degrees to it (an oblique ligament): only
  // 3.2 sin 20 = 1.09 mm wide across the fibres; fibres are kept 0.5 mm apart, so 3 samples
  // (and the warning) instead of 10; a 3.2 mm one across its fibres keeps 7.
  Bone a{ cylinder(0, kRA, kH, 96, 200), "bone A" };
  Bone b{ cylinder(kD, kRB, kH, 96, 200, M_PI), "bone B" };
  const double dz = 15.0 / std::tan(20.0 * M_PI / 180.0); // the fibres' drop along z
  const SheetCorners oblique{ Vec3(kRA, 0, 80), Vec3(kRA, 0, 76.8), Vec3(kD - kRB, 0, 80 - dz),
    Vec3(kD - kRB, 0, 76.8 - dz) };
  LigamentSheetResult r = buildLigamentSheet(a, b, oblique, SheetOptions{});
  EXPECT_EQ(r.intraBoneSamples, 3);
  int warned = 0;
  for (const auto& w : r.warnings)
    warned += w.find("wide across them") != std::string::npos;
  EXPECT_EQ(warned, 1);
  const SheetCorners square{ Vec3(kRA, 0, 50), Vec3(kRA, 0, 46.8), Vec3(kD - kRB, 0, 50),
    Vec3(kD - kRB, 0, 46.8) };
  r = buildLigamentSheet(a, b, square, SheetOptions{});
  EXPECT_EQ(r.intraBoneSamples, 7); // 3.2 / 0.5 = 6.4 intervals
}

TEST(LigamentSheetBones, BadBonesAreRefused)
{
  EXPECT_THROW(Bone(TriMesh{}, "empty bone"), InputError);
  TriMesh metres = cylinder(0, 0.008, 0.1, 24, 10); // a bone in metres
  try
  {
    Bone bone(metres, "bone A");
    FAIL() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("metres"), std::string::npos) << e.what();
  }
  TriMesh nan = cylinder(0, 8, 100, 24, 10);
  nan.points[5].y() = std::nan("");
  EXPECT_THROW(Bone(nan, "bone A"), InputError);
  TriMesh badIndex = cylinder(0, 8, 100, 24, 10);
  badIndex.triangles[3][1] = 100000;
  EXPECT_THROW(Bone(badIndex, "bone A"), InputError);
}

TEST(LigamentSheetBones, OpenBoneIsAcceptedWithWarning)
{
  TriMesh open = cylinder(0, kRA, kH, 96, 200);
  open.triangles.resize(open.triangles.size() - 2 * 96); // drop both caps: a cut shaft
  Bone a(open, "bone A");
  Bone b{ cylinder(kD, kRB, kH, 96, 200, M_PI), "bone B" };
  ASSERT_FALSE(a.warnings().empty());
  EXPECT_NE(a.warnings()[0].find("open"), std::string::npos);
  const SheetCorners c{ Vec3(kRA, 0, 55), Vec3(kRA, 0, 45), Vec3(kD - kRB, 0, 55),
    Vec3(kD - kRB, 0, 45) };
  const LigamentSheetResult r = buildLigamentSheet(a, b, c, SheetOptions{});
  EXPECT_NEAR(r.length, kD - kRA - kRB, 1e-9);
  EXPECT_TRUE(a.contains(Vec3(0, 0, 50), 1e-3));
  EXPECT_FALSE(a.contains(Vec3(20, 0, 50), 1e-3));
}
