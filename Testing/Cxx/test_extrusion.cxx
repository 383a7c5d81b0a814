// Extrusion of sheets into solids: closed, manifold, outward, volume = area x thickness.
#include "Extrusion.h"
#include "MeshChecks.h"

#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ligament;
using namespace ligament::testing;

TEST(Extrusion, FlatSheetIsClosedOutwardPrismOfExactVolume)
{
  const TriMesh sheet = gridSheet(10, 12, 9.7, 30.0);
  ExtrusionOptions opt;
  opt.thickness = 1.3;
  const ExtrudedSolid solid = extrudeSheet(sheet, opt);
  const SurfaceReport r = analyseSurface(solid.surface);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.consistentlyOriented());
  EXPECT_EQ(r.degenerateTriangles, 0u);
  EXPECT_NEAR(r.signedVolume, 9.7 * 30.0 * 1.3, 1e-9);
  EXPECT_EQ(solid.surface.points.size(), 2 * sheet.points.size());
  // Bottom layer is the sheet itself.
  for (std::size_t i = 0; i < sheet.points.size(); ++i)
  {
    EXPECT_EQ(solid.surface.points[i], sheet.points[i]);
    EXPECT_NEAR(solid.surface.points[i + sheet.points.size()].z(), 1.3, 1e-12);
  }
}

TEST(Extrusion, CenteredSheetIsMidSurface)
{
  const TriMesh sheet = gridSheet(4, 4, 10, 10);
  ExtrusionOptions opt;
  opt.thickness = 2.0;
  opt.centered = true;
  const ExtrudedSolid solid = extrudeSheet(sheet, opt);
  const SurfaceReport r = analyseSurface(solid.surface);
  EXPECT_NEAR(r.boundsMin.z(), -1.0, 1e-12);
  EXPECT_NEAR(r.boundsMax.z(), 1.0, 1e-12);
  EXPECT_NEAR(r.signedVolume, 200.0, 1e-9);
}

TEST(Extrusion, CurvedSheetVolumeMatchesShellFormula)
{
  // Outward-normal cylinder patch R=20, quarter turn, height 30, thickness 2: the exact shell
  // volume is a/2 * ((R+t)^2 - R^2) * h; the faceted sheet is within 2 %.
  const double R = 20, a = M_PI / 2, h = 30, t = 2;
  const TriMesh sheet = cylinderPatch(R, a, h, 40, 10);
  ExtrusionOptions opt;
  opt.thickness = t;
  const ExtrudedSolid solid = extrudeSheet(sheet, opt);
  const SurfaceReport r = analyseSurface(solid.surface);
  ASSERT_TRUE(r.closed());
  const double exact = 0.5 * a * ((R + t) * (R + t) - R * R) * h;
  EXPECT_NEAR(r.signedVolume / exact, 1.0, 0.02);
  EXPECT_NEAR(r.signedVolume / (surfaceArea(sheet) * t), 1.0, 0.06); // area x t, curvature term t/2R
}

TEST(Extrusion, RejectsBadThicknessAndSheets)
{
  const TriMesh sheet = gridSheet(3, 3, 10, 10);
  for (double t : { 0.0, -1.0, std::nan(""), 6.0 })
  {
    ExtrusionOptions opt;
    opt.thickness = t;
    EXPECT_THROW(extrudeSheet(sheet, opt), InputError) << "thickness " << t;
  }
  ExtrusionOptions opt;
  EXPECT_THROW(extrudeSheet(TriMesh{}, opt), InputError);
  TriMesh flipped = sheet;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_THROW(extrudeSheet(flipped, opt), InputError);
  TriMesh nan = sheet;
  nan.points[3].x() = std::nan("");
  EXPECT_THROW(extrudeSheet(nan, opt), InputError);
}

TEST(Extrusion, RefusesThicknessThatFoldsTheOffset)
{
  // Inward-facing tight cylinder (normals toward the axis): a thickness larger than the
  // radius folds the offset surface.
  TriMesh sheet = cylinderPatch(3.0, M_PI, 20, 30, 5);
  for (auto& t : sheet.triangles)
    std::swap(t[1], t[2]);
  ExtrusionOptions opt;
  opt.thickness = 4.0;
  EXPECT_THROW(extrudeSheet(sheet, opt), AlgorithmError);
}
