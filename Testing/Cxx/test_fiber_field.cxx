// Fibre field of a tetrahedral ligament mesh (FiberField.h): on ruled sheets whose rulings are
// known analytically (a slab, an oblique parallelogram, a trapezoid, a bent sheet), in any pose
// of the mesh, every element's direction is the ruling through it and every bone-B contact
// node's vector is its ruling; bad labels are refused with a message.
#include "Extrusion.h"
#include "FiberField.h"
#include "Tetrahedralize.h"
#include "TestMeshes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

using namespace ligament;
using ligament::testing::contains;
using ligament::testing::messageOf;

namespace
{
using Curve = std::function<Vec3(double)>;

struct Labelled
{
  TetMesh mesh;
  std::vector<int> labels;
};

/// The ruled sheet (1 - v) A(u) + v B(u) (nu x nv cells; v = 0 on bone A), extruded by t
/// and tetrahedralized; labels 1 / 2 on the two contact walls.
Labelled ruledSolid(const Curve& A, const Curve& B, int nu, int nv, double t)
{
  TriMesh sheet = ligament::testing::gridSheet(0, 1, 0, 1, 0, nu, nv); // (u, v, 0) -> the ruled sheet
  for (auto& p : sheet.points)
  {
    const double u = p.x(), v = p.y();
    p = (1 - v) * A(u) + v * B(u);
  }
  ExtrusionOptions eo;
  eo.thickness = t;
  const ExtrudedSolid solid = extrudeSheet(sheet, eo);
  std::vector<int> labels;
  for (int src : solid.sourceVertex)
  {
    const int j = src / (nu + 1);
    labels.push_back(j == 0 ? 1 : (j == nv ? 2 : 0));
  }
  const TetrahedralizeResult r = tetrahedralizeSurface(solid.surface, labels, {});
  return { r.mesh, r.labels };
}

double angleDeg(const Vec3& a, const Vec3& b)
{
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

Vec3 centroid(const TetMesh& m, std::size_t e)
{
  Vec3 c = Vec3::Zero();
  for (int v : m.tets[e])
    c += m.points[static_cast<std::size_t>(v)];
  return c / 4.0;
}

/// A rigid motion (optionally with a reflection) applied to the mesh.
TetMesh moved(const TetMesh& in, const Eigen::Matrix3d& R, const Vec3& t)
{
  TetMesh m = in;
  for (Vec3& p : m.points)
    p = R * p + t;
  if (R.determinant() < 0) // keep positive orientation
    for (auto& tet : m.tets)
      std::swap(tet[2], tet[3]);
  return m;
}
} // namespace

TEST(FiberField, SlabFibresRunFromWallToWall)
{
  // 9.7 mm from bone A (x = 0) to bone B (x = 9.7), 30 mm wide, 1.3 mm thick.
  const Labelled s = ruledSolid([](double u) { return Vec3(0, 30 * u, 0); },
    [](double u) { return Vec3(9.7, 30 * u, 0); }, 12, 10, 1.3);
  const FiberField f = fiberField(s.mesh, s.labels, "test");
  ASSERT_EQ(f.direction.size(), s.mesh.tets.size());
  for (const Vec3& d : f.direction)
    EXPECT_LT(angleDeg(d, Vec3::UnitX()), 1e-6);
  EXPECT_NEAR(f.meanLength, 9.7, 1e-9);
  EXPECT_NEAR(f.minLength, 9.7, 1e-9);
  EXPECT_NEAR(f.maxLength, 9.7, 1e-9);
  std::size_t b = 0;
  for (std::size_t i = 0; i < s.labels.size(); ++i)
  {
    if (s.labels[i] == 2)
    {
      ++b;
      EXPECT_LT((f.nodeRuling[i] - Vec3(9.7, 0, 0)).norm(), 1e-9);
    }
    else
      EXPECT_EQ(f.nodeRuling[i], Vec3::Zero());
  }
  EXPECT_EQ(b, f.nodesB);
  EXPECT_GT(f.nodesA, 0u);
}

TEST(FiberField, ObliqueSheetFollowsItsRulingsInAnyPose)
{
  // The IOM's situation: the contact lines run along the bones, the fibres obliquely between
  // them (here 53 deg off the contact lines). The fibre is (15, 20, 0) / 25 everywhere; a
  // Laplace gradient would be perpendicular to the contact walls, (1, 0, 0), next to them.
  const Labelled s = ruledSolid([](double u) { return Vec3(0, 10 * u, 0); },
    [](double u) { return Vec3(15, 20 + 10 * u, 0); }, 8, 16, 1.3);
  const Vec3 expected = Vec3(15, 20, 0).normalized();
  const Eigen::Matrix3d rot =
    Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  const std::pair<Eigen::Matrix3d, const char*> poses[] = { { Eigen::Matrix3d::Identity(), "as built" },
    { rot, "rotated" }, { rot * mirror, "rotated and mirrored" },
    { Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Vec3::UnitZ())), "turned half round" } };
  for (const auto& [R, name] : poses)
  {
    SCOPED_TRACE(name);
    const TetMesh m = moved(s.mesh, R, Vec3(40, -25, 80));
    const FiberField f = fiberField(m, s.labels, "test");
    double worst = 0;
    for (const Vec3& d : f.direction)
      worst = std::max(worst, angleDeg(d, R * expected));
    EXPECT_LT(worst, 1e-6) << "largest angle to the ruling, deg";
    std::cout << name << ": largest angle to the ruling " << worst << " deg\n";
    EXPECT_NEAR(f.meanLength, 25.0, 1e-9);
    for (std::size_t i = 0; i < s.labels.size(); ++i)
      if (s.labels[i] == 2)
        EXPECT_LT((f.nodeRuling[i] - R * Vec3(15, 20, 0)).norm(), 1e-9);
  }
}

TEST(FiberField, TrapezoidFibresFanOutAsTheRulings)
{
  // A(u) = (0, 8u, 0), B(u) = (15, -2 + 12u, 0): the ruling through (x, y) has
  // v = x / 15, u = (y + 2v) / (8 + 4v) and direction (15, -2 + 4u, 0).
  const Labelled s = ruledSolid([](double u) { return Vec3(0, 8 * u, 0); },
    [](double u) { return Vec3(15, -2 + 12 * u, 0); }, 8, 16, 1.3);
  const FiberField f = fiberField(s.mesh, s.labels, "test");
  double worst = 0;
  for (std::size_t e = 0; e < s.mesh.tets.size(); ++e)
  {
    const Vec3 c = centroid(s.mesh, e);
    const double v = c.x() / 15, u = std::clamp((c.y() + 2 * v) / (8 + 4 * v), 0.0, 1.0);
    worst = std::max(worst, angleDeg(f.direction[e], Vec3(15, -2 + 4 * u, 0)));
  }
  EXPECT_LT(worst, 1e-4) << "deg";
  std::cout << "trapezoid: " << s.mesh.tets.size() << " tets, largest angle to the ruling "
            << worst << " deg\n";
  for (std::size_t i = 0; i < s.labels.size(); ++i)
    if (s.labels[i] == 2)
    {
      const double u = (s.mesh.points[i].y() + 2) / 12;
      EXPECT_LT((f.nodeRuling[i] - Vec3(15, -2 + 4 * u, 0)).norm(), 1e-9);
    }
  EXPECT_NEAR(f.minLength, 15.0, 1e-9); // the middle ruling (u = 1/2)
  EXPECT_NEAR(f.maxLength, std::hypot(15.0, 2.0), 1e-9);
}

TEST(FiberField, BentSheetKeepsItsParallelRulings)
{
  // Contact lines bent out of the plane of the fibres (A(u) = (0, 10u, 2u^2), B = A +
  // (15, 20, 0)): a curved, ruled sheet whose rulings are all (15, 20, 0). The walls' centre
  // lines are fitted through both layers, so they are only nearly quadratic.
  const Labelled s = ruledSolid([](double u) { return Vec3(0, 10 * u, 2 * u * u); },
    [](double u) { return Vec3(15, 20 + 10 * u, 2 * u * u); }, 10, 16, 1.3);
  const FiberField f = fiberField(s.mesh, s.labels, "test");
  double worst = 0;
  for (const Vec3& d : f.direction)
    worst = std::max(worst, angleDeg(d, Vec3(15, 20, 0)));
  EXPECT_LT(worst, 0.5) << "deg";
  std::cout << "bent sheet: " << s.mesh.tets.size() << " tets, largest angle to the ruling "
            << worst << " deg\n";
}

TEST(FiberField, RefusesMissingOrCoincidentContactSets)
{
  const Labelled s = ruledSolid([](double u) { return Vec3(0, 10 * u, 0); },
    [](double u) { return Vec3(15, 10 * u, 0); }, 4, 6, 1.3);
  std::vector<int> onlyA = s.labels, none(s.labels.size(), 0), both = s.labels;
  for (int& l : onlyA)
    if (l == 2)
      l = 0;
  std::string m = messageOf([&] { fiberField(s.mesh, onlyA, "CB.inp"); });
  EXPECT_TRUE(contains(m, "CB.inp") && contains(m, "no nodes in contact with bone B") &&
    contains(m, "export the mesh only")) << m;
  m = messageOf([&] { fiberField(s.mesh, none, "CB.inp"); });
  EXPECT_TRUE(contains(m, "bone A or bone B")) << m;
  m = messageOf([&] { fiberField(s.mesh, std::vector<int>(3, 1), "CB.inp"); });
  EXPECT_TRUE(contains(m, "one contact label per node")) << m;
  // The same wall labelled both 1 and 2 (alternating nodes): no direction between them.
  int k = 0;
  for (int& l : both)
    if (l == 1)
      l = (k++ % 2) ? 2 : 1;
    else if (l == 2)
      l = 0;
  m = messageOf([&] { fiberField(s.mesh, both, "CB.inp"); });
  EXPECT_TRUE(contains(m, "coincide") && contains(m, "cannot be defined")) << m;
  EXPECT_TRUE(contains(messageOf([&] { fiberField(TetMesh{}, {}, "CB.inp"); }), "empty"));
}
