// Rigid alignment on real bones (openforge left radius and ulna, binary STL, scaled x50 to mm):
// known rigid transforms (general rotations, 180-degree axis flips, mirror) are recovered to
// 1e-6, scaling when allowed, partial overlap with trimming; threads; the error cases.
// Scaling on an analytic bone-like shaft (TestMeshes.h boneLike): similarities with scale
// 1.1 / 0.9 recovered exactly, partial overlap and a different shape without the collapse to
// scale 0 that the one-sided objective gave.
#include "RigidAlignment.h"

#include "BoneAxis.h"

#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <tuple>

using namespace ligament;
using namespace ligament::testing;

namespace
{
/// Binary STL reader: triangles with vertices merged by exact coordinates, scaled.
TriMesh readBinaryStl(const std::string& path, double scale)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw std::runtime_error("cannot open " + path + " (Data/bones of the project)");
  }
  char header[80];
  in.read(header, 80);
  std::uint32_t n = 0;
  in.read(reinterpret_cast<char*>(&n), 4);
  TriMesh m;
  std::map<std::tuple<float, float, float>, int> index;
  for (std::uint32_t t = 0; t < n; ++t)
  {
    float f[12];
    std::uint16_t attr;
    in.read(reinterpret_cast<char*>(f), 48);
    in.read(reinterpret_cast<char*>(&attr), 2);
    if (!in)
    {
      throw std::runtime_error("truncated STL " + path);
    }
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k)
    {
      const auto key = std::make_tuple(f[3 + 3 * k], f[4 + 3 * k], f[5 + 3 * k]);
      auto it = index.find(key);
      if (it == index.end())
      {
        it = index.emplace(key, static_cast<int>(m.points.size())).first;
        m.points.emplace_back(scale * std::get<0>(key), scale * std::get<1>(key),
          scale * std::get<2>(key));
      }
      tri[k] = it->second;
    }
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2])
    {
      m.triangles.push_back(tri);
    }
  }
  return m;
}

const TriMesh& radius()
{
  static const TriMesh m =
    readBinaryStl(std::string(LIGAMENT_BONE_DATA) + "/openforge/left_radius.stl", 50.0);
  return m;
}

const TriMesh& ulna()
{
  static const TriMesh m =
    readBinaryStl(std::string(LIGAMENT_BONE_DATA) + "/openforge/left_ulna.stl", 50.0);
  return m;
}

Eigen::Matrix4d rigid(const Eigen::Matrix3d& R, const Vec3& t, double s = 1.0)
{
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = s * R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

Eigen::Matrix3d rot(double deg, Vec3 axis)
{
  return Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

TriMesh moved(const TriMesh& m, const Eigen::Matrix4d& A)
{
  TriMesh out = m;
  out.points = transformPoints(A, m.points);
  if (A.topLeftCorner<3, 3>().determinant() < 0)
  {
    for (auto& t : out.triangles)
      std::swap(t[1], t[2]); // keep it outward-oriented, as a mirrored bone would be
  }
  return out;
}

double maxEntryDifference(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b)
{
  return (a - b).cwiseAbs().maxCoeff();
}

/// Moving = A * fixed; the result must be A^-1 to 1e-6 with RMS below 1e-6.
void expectRecovered(const TriMesh& bone, const Eigen::Matrix4d& A, RigidAlignmentOptions opt,
  const std::string& what)
{
  const RigidAlignmentResult r = alignRigid(moved(bone, A), bone, opt);
  const Eigen::Matrix4d expected = A.inverse();
  EXPECT_LT(maxEntryDifference(r.transform, expected), 1e-6)
    << what << "\nfound\n" << r.transform << "\nexpected\n" << expected;
  EXPECT_LT(r.rmsDistance, 1e-6) << what;
  EXPECT_TRUE(r.converged) << what;
  EXPECT_EQ(r.mirrored, (A.topLeftCorner<3, 3>().determinant() < 0)) << what;
  EXPECT_NEAR(r.scale, std::cbrt(std::abs(expected.topLeftCorner<3, 3>().determinant())), 1e-9)
    << what;
}
} // namespace

TEST(RigidAlignment, ReaderGivesTheOpenforgeBones)
{
  EXPECT_EQ(radius().points.size(), 318u);
  EXPECT_EQ(ulna().points.size(), 414u);
}

TEST(RigidAlignment, RecoversGeneralRigidTransforms)
{
  RigidAlignmentOptions opt;
  expectRecovered(radius(), rigid(rot(37, { 1, 2, 3 }), { 12.5, -40.0, 7.25 }), opt, "radius 37");
  expectRecovered(ulna(), rigid(rot(115, { -2, 1, 0.5 }), { -3, 20, 150 }), opt, "ulna 115");
  expectRecovered(radius(), Eigen::Matrix4d::Identity(), opt, "identity");
}

TEST(RigidAlignment, RecoversHundredEightyDegreeAxisFlips)
{
  RigidAlignmentOptions opt;
  for (const Vec3& axis : { Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0) })
  {
    expectRecovered(radius(), rigid(rot(180, axis), { 5, 6, -7 }), opt, "radius flip");
    expectRecovered(ulna(), rigid(rot(20, { 0, 1, 1 }) * rot(180, axis), { -9, 0, 30 }), opt,
      "ulna flip");
  }
}

TEST(RigidAlignment, MirrorOnAndAutomatic)
{
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = -1; // a left bone made right
  const Eigen::Matrix4d A = rigid(rot(60, { 1, -1, 2 }) * S, { 30, -10, 5 });
  RigidAlignmentOptions opt;
  opt.mirror = MirrorMode::On;
  expectRecovered(radius(), A, opt, "mirror on");
  expectRecovered(ulna(), rigid(rot(180, Vec3::UnitZ()) * S, { 1, 2, 3 }), opt,
    "mirror on with flip");
  opt.mirror = MirrorMode::Auto;
  expectRecovered(radius(), A, opt, "mirror auto");
  expectRecovered(radius(), rigid(rot(60, { 1, -1, 2 }), { 30, -10, 5 }), opt,
    "mirror auto, no mirror needed");
  const RigidAlignmentResult autoR = alignRigid(moved(radius(), A), radius(), opt);
  EXPECT_EQ(autoR.candidateRms.size(), 10u); // 8 sign candidates + the input pose twice
  // Without mirroring a mirrored bone cannot fit.
  opt.mirror = MirrorMode::Off;
  const RigidAlignmentResult off = alignRigid(moved(radius(), A), radius(), opt);
  EXPECT_FALSE(off.mirrored);
  EXPECT_EQ(off.candidateRms.size(), 5u); // 4 sign candidates + the input pose
  EXPECT_GT(off.rmsDistance, 0.1);
}

TEST(RigidAlignment, RecoversScaleWhenAllowed)
{
  RigidAlignmentOptions opt;
  opt.allowScaling = true;
  expectRecovered(radius(), rigid(rot(50, { 3, 1, -1 }), { 4, 5, 6 }, 1.25), opt, "scale 1.25");
  expectRecovered(ulna(), rigid(rot(180, Vec3::UnitY()), { -4, 0, 2 }, 0.7), opt, "scale 0.7");
  const RigidAlignmentResult r =
    alignRigid(moved(radius(), rigid(rot(10, { 0, 0, 1 }), { 1, 1, 1 }, 1.25)), radius(), opt);
  EXPECT_NEAR(r.scale, 0.8, 1e-9);
  // Without scaling the scale stays 1 and the fit is not exact.
  opt.allowScaling = false;
  const RigidAlignmentResult fixedScale =
    alignRigid(moved(radius(), rigid(rot(10, { 0, 0, 1 }), { 1, 1, 1 }, 1.25)), radius(), opt);
  EXPECT_NEAR(fixedScale.scale, 1.0, 1e-12);
  EXPECT_GT(fixedScale.rmsDistance, 0.1);
}

TEST(RigidAlignment, PartialOverlapWithTrimming)
{
  // Fixed: the radius without the triangles of its top 20 % along the main (largest) axis.
  const TriMesh& full = radius();
  Vec3 lo = full.points[0], hi = full.points[0];
  for (const auto& p : full.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const double cut = lo[axis] + 0.8 * (hi[axis] - lo[axis]);
  TriMesh partial;
  partial.points = full.points;
  for (const auto& t : full.triangles)
  {
    if (std::max({ full.points[t[0]][axis], full.points[t[1]][axis], full.points[t[2]][axis] }) <
      cut)
      partial.triangles.push_back(t);
  }
  std::size_t used = 0;
  {
    std::vector<bool> u(full.points.size(), false);
    for (const auto& t : partial.triangles)
      u[t[0]] = u[t[1]] = u[t[2]] = true;
    for (bool b : u)
      used += b;
  }
  const double overlap = static_cast<double>(used) / full.points.size();
  ASSERT_GT(overlap, 0.5);
  ASSERT_LT(overlap, 0.95);

  const Eigen::Matrix4d A = rigid(rot(12, { 1, 0, 1 }), { 4, -3, 2 });
  RigidAlignmentOptions opt;
  opt.trimFraction = std::floor(100 * (overlap - 0.05)) / 100;
  for (bool pca : { false, true })
  {
    opt.usePrincipalAxes = pca;
    const RigidAlignmentResult r = alignRigid(moved(full, A), partial, opt);
    EXPECT_LT(maxEntryDifference(r.transform, A.inverse()), 1e-6)
      << "principal axes " << pca << " trim " << opt.trimFraction << "\n" << r.transform;
    EXPECT_LT(r.rmsDistance, 1e-6);
    EXPECT_GT(r.rmsDistanceAll, 1.0); // the cut-off part is far from Fixed
  }
  // Without trimming the cut-off part pulls the fit away.
  opt.trimFraction = 1.0;
  opt.usePrincipalAxes = false;
  const RigidAlignmentResult untrimmed = alignRigid(moved(full, A), partial, opt);
  EXPECT_GT(maxEntryDifference(untrimmed.transform, A.inverse()), 1e-3);
}

TEST(RigidAlignment, ExactClosestPointsAndThreadsGiveTheSameResult)
{
  const Eigen::Matrix4d A = rigid(rot(80, { 1, 1, 1 }), { 10, 20, 30 });
  RigidAlignmentOptions opt;
  opt.threads = 1;
  const RigidAlignmentResult one = alignRigid(moved(ulna(), A), ulna(), opt);
  opt.threads = 2;
  const RigidAlignmentResult two = alignRigid(moved(ulna(), A), ulna(), opt);
  EXPECT_EQ(one.transform, two.transform);
  EXPECT_EQ(one.iterations, two.iterations);
  opt.exactClosestPoints = true;
  expectRecovered(ulna(), A, opt, "exact closest points (CGAL AABB)");
}

TEST(RigidAlignment, ReportsProgress)
{
  std::vector<double> seen;
  RigidAlignmentOptions opt;
  opt.progress = [&](double f) { seen.push_back(f); };
  alignRigid(moved(radius(), rigid(rot(30, { 0, 1, 0 }), { 1, 0, 0 })), radius(), opt);
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  for (std::size_t i = 1; i < seen.size(); ++i)
    EXPECT_GE(seen[i], seen[i - 1]);
}

TEST(RigidAlignment, Errors)
{
  const TriMesh& bone = radius();
  EXPECT_NE(messageOf([&] { alignRigid(TriMesh{}, bone); }).find("Moving is empty"),
    std::string::npos)
    << messageOf([&] { alignRigid(TriMesh{}, bone); });
  EXPECT_NE(messageOf([&] { alignRigid(bone, TriMesh{}); }).find("Fixed"), std::string::npos);

  TriMesh nan = bone;
  nan.points[7].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string nanMsg = messageOf([&] { alignRigid(nan, bone); });
  EXPECT_NE(nanMsg.find("Moving"), std::string::npos) << nanMsg;
  EXPECT_NE(nanMsg.find("non-finite"), std::string::npos) << nanMsg;

  // Metre-scaled Moving against a mm Fixed.
  const TriMesh metres = moved(bone, rigid(Eigen::Matrix3d::Identity(), Vec3::Zero(), 0.001));
  const std::string mMsg = messageOf([&] { alignRigid(metres, bone); });
  EXPECT_NE(mMsg.find("metres"), std::string::npos) << mMsg;
  // Centimetres (10x smaller, still over 10 units) against mm: refused without scaling.
  const TriMesh cm = moved(ulna(), rigid(Eigen::Matrix3d::Identity(), Vec3::Zero(), 0.1));
  const std::string cmMsg = messageOf([&] { alignRigid(cm, ulna()); });
  EXPECT_NE(cmMsg.find("different units"), std::string::npos) << cmMsg;
  EXPECT_NE(cmMsg.find("AllowScaling"), std::string::npos) << cmMsg;
  RigidAlignmentOptions scaling;
  scaling.allowScaling = true;
  const RigidAlignmentResult cmR = alignRigid(cm, ulna(), scaling);
  EXPECT_NEAR(cmR.scale, 10.0, 1e-6);
  EXPECT_FALSE(cmR.warnings.empty());

  auto optMsg = [&](auto set) {
    RigidAlignmentOptions o;
    set(o);
    return messageOf([&] { alignRigid(bone, bone, o); });
  };
  EXPECT_NE(optMsg([](RigidAlignmentOptions& o) { o.maxIterations = 0; }).find("MaximumIterations"),
    std::string::npos);
  EXPECT_NE(optMsg([](RigidAlignmentOptions& o) { o.trimFraction = 0; }).find("TrimFraction"),
    std::string::npos);
  EXPECT_NE(optMsg([](RigidAlignmentOptions& o) { o.trimFraction = 1.5; }).find("TrimFraction"),
    std::string::npos);
  EXPECT_NE(optMsg([](RigidAlignmentOptions& o) { o.tolerance = 0; }).find("Tolerance"),
    std::string::npos);
  EXPECT_NE(optMsg([](RigidAlignmentOptions& o) { o.tolerance = -1; }).find("Tolerance"),
    std::string::npos);
}

TEST(RigidAlignment, LandmarkTransformIsUmeyama)
{
  const TriMesh& bone = ulna();
  std::vector<Vec3> from;
  for (int i : { 3, 50, 120, 200, 333 })
    from.push_back(bone.points[static_cast<std::size_t>(i)]);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(1, 1) = -1;
  for (const auto& A : { rigid(rot(140, { 1, 2, 2 }), { 1, 2, 3 }),
         rigid(rot(33, { 0, 1, 0 }), { -7, 0, 70 }, 1.7), rigid(rot(90, { 1, 0, 0 }) * S, { 5, 5, 5 }) })
  {
    const bool mirrored = A.topLeftCorner<3, 3>().determinant() < 0;
    const Eigen::Matrix4d T = landmarkTransform(from, transformPoints(A, from), true, mirrored);
    EXPECT_LT(maxEntryDifference(T, A), 1e-9) << T << "\nexpected\n" << A;
  }
}

TEST(RigidAlignment, LandmarkInitialisation)
{
  const TriMesh& bone = radius();
  // Landmarks picked with about 1 mm of error: ICP still recovers the exact transform.
  std::vector<Vec3> fixedLm, movingLm;
  const Eigen::Matrix4d A = rigid(rot(165, { 2, -1, 1 }), { 40, 10, -20 });
  int k = 0;
  for (int i : { 10, 90, 170, 250, 300 })
  {
    const Vec3& p = bone.points[static_cast<std::size_t>(i)];
    fixedLm.push_back(p + Vec3(0.6, -0.5, 0.4) * ((k++ % 2) ? 1.0 : -1.0));
    movingLm.push_back(transformPoints(A, { p })[0]);
  }
  RigidAlignmentOptions opt;
  opt.movingLandmarks = movingLm;
  opt.fixedLandmarks = fixedLm;
  const RigidAlignmentResult r = alignRigid(moved(bone, A), bone, opt);
  EXPECT_EQ(r.initialisation, "landmarks");
  EXPECT_EQ(r.candidate, -1);
  EXPECT_GT(r.landmarkRms, 0.1);
  EXPECT_LT(r.landmarkRms, 1.5);
  EXPECT_LT(maxEntryDifference(r.transform, A.inverse()), 1e-6) << r.transform;
  EXPECT_LT(r.rmsDistance, 1e-6);
  // Mirrored bone, automatic mirror: both landmark fits are tried, the mirrored one wins.
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = -1;
  const Eigen::Matrix4d B = rigid(rot(20, { 0, 0, 1 }) * S, { 3, 2, 1 });
  opt.movingLandmarks = transformPoints(B, fixedLm);
  opt.mirror = MirrorMode::Auto;
  const RigidAlignmentResult m = alignRigid(moved(bone, B), bone, opt);
  EXPECT_TRUE(m.mirrored);
  EXPECT_EQ(m.candidateRms.size(), 2u);
  EXPECT_LT(maxEntryDifference(m.transform, B.inverse()), 1e-6) << m.transform;

  // Errors.
  RigidAlignmentOptions bad;
  bad.movingLandmarks = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0) };
  bad.fixedLandmarks = bad.movingLandmarks;
  EXPECT_NE(messageOf([&] { alignRigid(bone, bone, bad); }).find("one line"), std::string::npos);
  bad.fixedLandmarks.pop_back();
  EXPECT_NE(messageOf([&] { alignRigid(bone, bone, bad); }).find("same landmarks"),
    std::string::npos);
  bad.movingLandmarks.pop_back();
  EXPECT_NE(messageOf([&] { alignRigid(bone, bone, bad); }).find("at least 3"),
    std::string::npos);
}

TEST(RigidAlignment, LandmarkWeightedIcp)
{
  // The landmark pairs as weighted point-to-point correspondences in every ICP step.
  const TriMesh& bone = radius();
  const Eigen::Matrix4d A = rigid(rot(35, { 1, 2, -1 }), { 12, -7, 30 });
  std::vector<Vec3> fixedLm, movingLm, noisyLm;
  int k = 0;
  for (int i : { 10, 90, 170, 250, 300 })
  {
    const Vec3& p = bone.points[static_cast<std::size_t>(i)];
    fixedLm.push_back(p);
    noisyLm.push_back(p + Vec3(0.6, -0.5, 0.4) * ((k++ % 2) ? 1.0 : -1.0));
    movingLm.push_back(transformPoints(A, { p })[0]);
  }
  RigidAlignmentOptions opt;
  opt.movingLandmarks = movingLm;
  opt.fixedLandmarks = fixedLm;
  opt.landmarkWeight = 1.0;
  // Exact landmarks on an exact copy: the transform exactly, landmarks on their partners.
  const RigidAlignmentResult exact = alignRigid(moved(bone, A), bone, opt);
  EXPECT_LT(maxEntryDifference(exact.transform, A.inverse()), 1e-6) << exact.transform;
  EXPECT_LT(exact.finalLandmarkRms, 1e-6);
  // Noisy landmarks: the larger their weight, the closer the result to their own fit and the
  // further from the surfaces' (exact) transform.
  opt.fixedLandmarks = noisyLm;
  double lastLandmarkRms = std::numeric_limits<double>::infinity(), lastSurfaceRms = 0, kabsch = 0;
  for (double w : { 0.0, 0.1, 1.0, 100.0 })
  {
    opt.landmarkWeight = w;
    const RigidAlignmentResult r = alignRigid(moved(bone, A), bone, opt);
    std::cout << "landmark weight " << w << ": surface RMS " << r.rmsDistance
              << " mm, landmark RMS " << r.finalLandmarkRms << " mm (Kabsch " << r.landmarkRms << ")\n";
    if (w == 0.0)
      EXPECT_LT(r.rmsDistance, 1e-6); // landmarks only start ICP
    EXPECT_LE(r.finalLandmarkRms, lastLandmarkRms + 1e-9);
    EXPECT_GE(r.rmsDistance, lastSurfaceRms - 1e-9);
    EXPECT_GE(r.finalLandmarkRms, r.landmarkRms - 1e-6); // Kabsch is the landmarks' optimum
    lastLandmarkRms = r.finalLandmarkRms;
    lastSurfaceRms = r.rmsDistance;
    kabsch = r.landmarkRms;
  }
  // A large weight: nearly the landmarks' own fit.
  EXPECT_LT(lastLandmarkRms, 1.01 * kabsch);
  EXPECT_GT(lastSurfaceRms, 0.05);
  opt.landmarkWeight = -1;
  EXPECT_NE(messageOf([&] { alignRigid(bone, bone, opt); }).find("landmark weight"), std::string::npos);
}

TEST(RigidAlignment, IsolatedMovingPointsAreIgnored)
{
  const Eigen::Matrix4d A = rigid(rot(70, { 1, 0, 2 }), { 0, 9, -4 });
  TriMesh m = moved(radius(), A);
  m.points.emplace_back(1000, 1000, 1000); // in no triangle
  const RigidAlignmentResult r = alignRigid(m, radius());
  EXPECT_LT(maxEntryDifference(r.transform, A.inverse()), 1e-6);
  EXPECT_LT(r.rmsDistanceAll, 1e-6);
}

namespace
{
/// RMS radius of a surface about its centroid (area weighted, as the initial scale).
double rmsRadius(const TriMesh& m)
{
  return std::sqrt(principalAxes(m, "test").variance.sum());
}

/// Rotation angle (degrees) between the rotation parts of two similarity transforms.
double rotationErrorDegrees(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b)
{
  auto rotation = [](const Eigen::Matrix4d& T) -> Eigen::Matrix3d {
    return T.topLeftCorner<3, 3>() / std::cbrt(T.topLeftCorner<3, 3>().determinant());
  };
  const Eigen::Matrix3d Ra = rotation(a), Rb = rotation(b);
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle() * 180.0 / M_PI;
}

/// The triangles of `m` whose vertices all lie below `fraction` of its z range.
TriMesh cutAlongZ(const TriMesh& m, double fraction)
{
  double lo = m.points[0].z(), hi = lo;
  for (const auto& p : m.points)
  {
    lo = std::min(lo, p.z());
    hi = std::max(hi, p.z());
  }
  const double cut = lo + fraction * (hi - lo);
  TriMesh out;
  out.points = m.points;
  for (const auto& t : m.triangles)
    if (std::max({ m.points[t[0]].z(), m.points[t[1]].z(), m.points[t[2]].z() }) < cut)
      out.triangles.push_back(t);
  return out;
}

// A bone-like analytic surface, 220 mm long.
const TriMesh& shaft()
{
  static const TriMesh m = boneLike(220, 7, 8, 0.8, 2.5);
  return m;
}
} // namespace

TEST(RigidAlignment, ScalingRecoversSimilarityOfBoneLikeMesh)
{
  RigidAlignmentOptions opt;
  opt.allowScaling = true;
  expectRecovered(shaft(), rigid(rot(40, { 1, -2, 1 }), { 3, -8, 12 }, 1.1), opt, "shaft 1.1");
  expectRecovered(shaft(), rigid(rot(170, { 0, 1, 0.2 }), { -5, 2, 40 }, 0.9), opt, "shaft 0.9");
  opt.mirror = MirrorMode::Auto;
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = -1;
  expectRecovered(shaft(), rigid(rot(25, { 1, 1, 0 }) * S, { 1, 2, 3 }, 1.1), opt,
    "shaft mirrored 1.1");
}

TEST(RigidAlignment, ScalingWithPartialOverlapKeepsTheScale)
{
  // Moving = a similarity of the whole shaft, Fixed its lower 80 % (and the other way round):
  // the one-sided fit used to shrink Moving into Fixed.
  const TriMesh partial = cutAlongZ(shaft(), 0.8);
  RigidAlignmentOptions opt;
  opt.allowScaling = true;
  opt.trimFraction = 0.7;
  for (const double s : { 1.1, 0.9 })
  {
    const Eigen::Matrix4d A = rigid(rot(15, { 1, 0, 1 }), { 4, -3, 2 }, s);
    for (bool pca : { false, true })
    {
      opt.usePrincipalAxes = pca;
      const RigidAlignmentResult r = alignRigid(moved(shaft(), A), partial, opt);
      EXPECT_NEAR(r.scale, 1.0 / s, 0.005 / s) << "whole onto part, s " << s << " pca " << pca;
      EXPECT_LT(rotationErrorDegrees(r.transform, A.inverse()), 0.01) << r.transform;
      EXPECT_LT(maxEntryDifference(r.transform, A.inverse()), 1e-6) << r.transform;
      const RigidAlignmentResult back = alignRigid(moved(partial, A), shaft(), opt);
      EXPECT_NEAR(back.scale, 1.0 / s, 0.005 / s) << "part onto whole, s " << s << " pca " << pca;
      EXPECT_LT(maxEntryDifference(back.transform, A.inverse()), 1e-6) << back.transform;
    }
  }
}

TEST(RigidAlignment, ScalingBetweenDifferentShapesDoesNotCollapse)
{
  // A similar but different shaft (more bow and flare, a higher ridge), scaled by 0.9: the
  // recovered scale must stay near 1/0.9; the one-sided fit shrank it towards 0.
  const TriMesh other = boneLike(220, 7, 11, 0.95, 3.5);
  const Eigen::Matrix4d A = rigid(rot(30, { 0, 1, 1 }), { 6, 0, -9 }, 0.9);
  RigidAlignmentOptions opt;
  opt.allowScaling = true;
  opt.maxIterations = 300; // the long, smooth shafts slide slowly along their length
  const TriMesh moving = moved(other, A);
  const RigidAlignmentResult r = alignRigid(moving, shaft(), opt);
  const double ratio = rmsRadius(shaft()) / rmsRadius(moving);
  EXPECT_GT(r.scale, 0.5 * ratio);
  EXPECT_LT(r.scale, 2.0 * ratio);
  EXPECT_NEAR(r.scale, 1.0 / 0.9, 0.01 / 0.9);
  EXPECT_LT(rotationErrorDegrees(r.transform, A.inverse()), 2.0) << r.transform;
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  // A real bone (openforge radius) aligned to the analytic shaft: a plausible scale, and
  // the Moving surface still covers Fixed (its vertices do not all sit on one spot).
  const RigidAlignmentResult real = alignRigid(radius(), shaft(), opt);
  const double realRatio = rmsRadius(shaft()) / rmsRadius(radius());
  EXPECT_GT(real.scale, 0.5 * realRatio) << real.scale << " ratio " << realRatio;
  EXPECT_LT(real.scale, 2.0 * realRatio) << real.scale << " ratio " << realRatio;
  const double alignedRadius =
    rmsRadius(moved(radius(), real.transform));
  EXPECT_GT(alignedRadius, 0.8 * rmsRadius(shaft()));
  EXPECT_LT(alignedRadius, 1.25 * rmsRadius(shaft()));
}
