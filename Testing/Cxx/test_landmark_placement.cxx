// PlaceLandmarksByPercentage core: analytic ring-stacked "bones" whose crest, length and
// ends are known exactly.
#include "LandmarkPlacement.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

using namespace ligament;

namespace
{
/// Closed surface of `rings` rings of `nt` vertices from z0 to z0 + length (poles at both
/// ends), section radius r(t, theta), t = 0 at z0 .. 1, centred at (cx, 0).
TriMesh ringBone(double cx, double z0, double length, int nt, int rings,
  const std::function<double(double, double)>& r)
{
  TriMesh m;
  m.points.emplace_back(cx, 0.0, z0);
  for (int k = 0; k < rings; ++k)
  {
    const double t = (k + 1.0) / (rings + 1.0);
    for (int j = 0; j < nt; ++j)
    {
      const double th = 2 * M_PI * j / nt;
      const double rr = r(t, th);
      m.points.emplace_back(cx + rr * std::cos(th), rr * std::sin(th), z0 + t * length);
    }
  }
  m.points.emplace_back(cx, 0.0, z0 + length);
  const int top = static_cast<int>(m.points.size()) - 1;
  auto v = [&](int k, int j) { return 1 + k * nt + (j % nt); };
  for (int j = 0; j < nt; ++j)
  {
    m.triangles.push_back({ 0, v(0, j + 1), v(0, j) });
    m.triangles.push_back({ top, v(rings - 1, j), v(rings - 1, j + 1) });
  }
  for (int k = 0; k + 1 < rings; ++k)
  {
    for (int j = 0; j < nt; ++j)
    {
      m.triangles.push_back({ v(k, j), v(k, j + 1), v(k + 1, j + 1) });
      m.triangles.push_back({ v(k, j), v(k + 1, j + 1), v(k + 1, j) });
    }
  }
  return m;
}

double ridge(double theta, double centre)
{
  const double d = std::abs(std::remainder(theta - centre, 2 * M_PI));
  return 2.0 * std::max(0.0, 1.0 - d / 0.7);
}

/// Radius-like: 240 mm along z from 0, crest towards -x, large end (flare) at z = 0.
TriMesh radiusLike(double scale = 1.0)
{
  TriMesh m = ringBone(13.5, 0, 240, 24, 120, [](double t, double th) {
    return 6.0 + 8.0 * std::exp(-t / 0.06) + 4.0 * std::exp(-(1 - t) / 0.04) + ridge(th, M_PI);
  });
  for (auto& p : m.points)
  {
    p *= scale;
  }
  return m;
}

/// Ulna-like: 260 mm along z from 9, crest towards +x, large end (olecranon) at the top.
TriMesh ulnaLike(double cx = -13.5)
{
  return ringBone(cx, 9, 260, 24, 130, [](double t, double th) {
    return 6.0 + 2.0 * std::exp(-t / 0.04) + 9.0 * std::exp(-(1 - t) / 0.06) + ridge(th, 0.0);
  });
}
} // namespace

TEST(LandmarkPlacement, CrestVerticesAtThePercentages)
{
  const TriMesh r = radiusLike(), u = ulnaLike();
  PlacementOptions opt;
  opt.labels = { "CBP_R", "CBD_R", "DOB_R" };
  opt.percentages = { 64, 53, 10 };
  opt.distalEnd = DistalEndMode::MinusAxis;
  const PlacementResult res = placeLandmarksByPercentage(r, u, opt);
  ASSERT_EQ(res.landmarks.size(), 3u);
  EXPECT_NEAR(res.boneLength, 240.0, 1e-3); // the ridge tilts the principal axis by ~1e-4
  EXPECT_NEAR(res.lengthAxis.z(), 1.0, 1e-6 + 1e-4);
  EXPECT_NEAR(res.distalEnd.z(), 0.0, 1e-9);
  for (const auto& lm : res.landmarks)
  {
    // exactly at the height asked for (the point lies in that cross-section)
    EXPECT_NEAR(lm.percent, lm.requestedPercent, 1e-6) << lm.label;
    EXPECT_NEAR(lm.point.z(), 2.4 * lm.requestedPercent, 0.01) << lm.label; // axis tilt ~1e-4
    // on the crest: the ridge apex at theta = pi (y = 0), facing the ulna (-x), within the
    // 0.25 mm contour sampling
    EXPECT_NEAR(lm.point.y(), 0.0, 0.15) << lm.label;
    EXPECT_LT(lm.point.x(), 13.5 - 7.5) << lm.label;
    EXPECT_GT(lm.turning, 30.0) << lm.label; // a sharp ridge
    EXPECT_LT(lm.facingAngle, 10.0) << lm.label;
    // the nearest vertex: on the crest column, at most half a ring spacing (0.99 mm) away
    EXPECT_NEAR(r.points[static_cast<std::size_t>(lm.vertexId)].y(), 0.0, 1e-9) << lm.label;
    EXPECT_LT(lm.vertexDistance, 1.0) << lm.label;
    EXPECT_GT((lm.point - lm.sectionCentroid).dot(lm.otherSectionCentroid - lm.sectionCentroid), 0);
  }
  // The crest polyline: continuous, on the ridge over the whole range (3 to 90 %).
  ASSERT_GT(res.crest.points.size(), 200u);
  for (std::size_t k = 0; k < res.crest.points.size(); ++k)
  {
    const auto& c = res.crest.points[k];
    EXPECT_NEAR(c.point.y(), 0.0, 0.15) << "crest point at " << c.height << " mm";
    if (k > 0)
    {
      EXPECT_LT((c.point - res.crest.points[k - 1].point).norm(), 1.5);
    }
  }
}

TEST(LandmarkPlacement, OntoTheCrestAtTheHeightsOfGivenPoints)
{
  // Points off the crest (anterior of the ridge, some outside the bone) go onto the crest at
  // their own heights: the result equals placing at those heights' percentages.
  const TriMesh r = radiusLike(), u = ulnaLike();
  PlacementOptions opt;
  opt.labels = { "CBP_R", "CBD_R", "DOB_R" };
  opt.distalEnd = DistalEndMode::MinusAxis;
  opt.atPoints = { Vec3(0.0, 9.0, 153.6), Vec3(-8.0, -4.0, 127.2), Vec3(3.0, 20.0, 24.0) };
  const PlacementResult res = placeLandmarksByPercentage(r, u, opt);
  PlacementOptions byPercent = opt;
  byPercent.atPoints.clear();
  byPercent.percentages.clear();
  for (const Vec3& p : opt.atPoints)
  {
    byPercent.percentages.push_back(100.0 * (p - res.distalEnd).dot(res.lengthAxis) / res.boneLength);
  }
  const PlacementResult ref = placeLandmarksByPercentage(r, u, byPercent);
  ASSERT_EQ(res.landmarks.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
  {
    const auto& lm = res.landmarks[k];
    EXPECT_EQ(lm.label, opt.labels[k]);
    EXPECT_NEAR(lm.point.z(), opt.atPoints[k].z(), 0.01) << lm.label; // its own height
    EXPECT_NEAR(lm.point.y(), 0.0, 0.15) << lm.label;                 // on the ridge
    EXPECT_LT((lm.point - ref.landmarks[k].point).norm(), 1e-9) << lm.label;
    EXPECT_NEAR(lm.requestedPercent, byPercent.percentages[k], 1e-12);
  }
  // one point per label, finite
  opt.atPoints.pop_back();
  EXPECT_THROW(placeLandmarksByPercentage(r, u, opt), InputError);
  opt.atPoints.push_back(Vec3(0, std::nan(""), 10));
  EXPECT_THROW(placeLandmarksByPercentage(r, u, opt), InputError);
}

TEST(LandmarkPlacement, CrestOfAMirroredPairIsTheMirroredCrest)
{
  TriMesh r = radiusLike(), u = ulnaLike();
  // Twist the ridge along the bone (the crest turns by 40 degrees over the length), so that
  // the crest is not a straight line and not in a symmetry plane.
  for (auto* m : { &r, &u })
  {
    for (auto& p : m->points)
    {
      const double a = 0.7 * p.z() / 260.0, cx = m == &r ? 13.5 : -13.5;
      const double x = p.x() - cx, y = p.y();
      p.x() = cx + std::cos(a) * x - std::sin(a) * y;
      p.y() = std::sin(a) * x + std::cos(a) * y;
    }
  }
  PlacementOptions opt;
  opt.labels = { "A", "B" };
  opt.percentages = { 30, 70 };
  opt.distalEnd = DistalEndMode::MinusAxis;
  const PlacementResult a = placeLandmarksByPercentage(r, u, opt);
  TriMesh rm = r, um = u;
  for (auto* m : { &rm, &um })
  {
    for (auto& p : m->points)
      p.y() = -p.y();
    for (auto& t : m->triangles)
      std::swap(t[1], t[2]);
  }
  const PlacementResult b = placeLandmarksByPercentage(rm, um, opt);
  for (std::size_t k = 0; k < 2; ++k)
  {
    Vec3 mirrored = b.landmarks[k].point;
    mirrored.y() = -mirrored.y();
    EXPECT_LT((mirrored - a.landmarks[k].point).norm(), 0.3) << k;
    // and the twisted ridge is followed: the apex angle at that height
    const double z = a.landmarks[k].point.z(), ang = 0.7 * z / 260.0 + M_PI;
    const Vec3 d = a.landmarks[k].point - Vec3(13.5, 0, z);
    EXPECT_NEAR(std::remainder(std::atan2(d.y(), d.x()) - ang, 2 * M_PI), 0.0, 0.05) << k;
  }
}

TEST(LandmarkPlacement, PartialBoneNeedsItsLengthAndKeepsInside)
{
  // The distal 40 mm of the radius, open at the cut: as PrepareBone marks it (PartialBone).
  const TriMesh whole = radiusLike(), u = ulnaLike();
  TriMesh seg;
  std::vector<int> map(whole.points.size(), -1);
  for (const auto& t : whole.triangles)
  {
    bool keep = true;
    for (int v : t)
      keep = keep && whole.points[static_cast<std::size_t>(v)].z() < 40.0;
    if (!keep)
      continue;
    std::array<int, 3> n{};
    for (int i = 0; i < 3; ++i)
    {
      int& m = map[static_cast<std::size_t>(t[static_cast<std::size_t>(i)])];
      if (m < 0)
      {
        m = static_cast<int>(seg.points.size());
        seg.points.push_back(whole.points[static_cast<std::size_t>(t[static_cast<std::size_t>(i)])]);
      }
      n[static_cast<std::size_t>(i)] = m;
    }
    seg.triangles.push_back(n);
  }
  PlacementOptions opt;
  opt.labels = { "DOB_R" };
  opt.percentages = { 10 };
  opt.distalEnd = DistalEndMode::MinusAxis;
  opt.lengthAxis = Vec3::UnitZ();
  opt.partialBone = true;
  auto message = [&]() {
    try
    {
      placeLandmarksByPercentage(seg, u, opt);
    }
    catch (const InputError& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message().find("partial segment"), std::string::npos) << message();
  opt.boneLength = 240;
  const PlacementResult res = placeLandmarksByPercentage(seg, u, opt);
  EXPECT_NEAR(res.landmarks[0].point.z(), 24.0, 1e-3);
  EXPECT_NEAR(res.landmarks[0].point.y(), 0.0, 0.15);
  EXPECT_NEAR(res.boneLength, 240.0, 1e-12);
  opt.labels = { "DOB_R", "CBD_R" };
  opt.percentages = { 10, 53 };
  EXPECT_NE(message().find("'CBD_R' at 53.0 % of the 240.0 mm bone length lies 127.2 mm from "
                           "the distal end, beyond Bone"), std::string::npos) << message();
}

TEST(LandmarkPlacement, AutomaticDistalEndOfRadiusAndUlna)
{
  const TriMesh r = radiusLike(), u = ulnaLike();
  PlacementOptions opt;
  opt.labels = { "X" };
  opt.percentages = { 50 };
  const PlacementResult pr = placeLandmarksByPercentage(r, u, opt);
  EXPECT_EQ(pr.distal.method, "automatic");
  EXPECT_GT(pr.lengthAxis.z(), 0.99) << pr.distal.reason; // distal at low z
  EXPECT_NEAR(pr.distalEnd.z(), 0.0, 1e-9);
  const PlacementResult pu = placeLandmarksByPercentage(u, r, opt);
  EXPECT_GT(pu.lengthAxis.z(), 0.99) << pu.distal.reason;
  EXPECT_NEAR(pu.distalEnd.z(), 9.0, 1e-9);
  EXPECT_GT(pu.landmarks[0].point.x(), -13.5); // ulnar crest faces +x

  // Flipped upside down (z -> -z): the distal end follows the shape, not the frame.
  TriMesh rf = r, uf = u;
  for (auto* m : { &rf, &uf })
  {
    for (auto& p : m->points)
    {
      p.z() = -p.z();
      p.y() = -p.y();
    }
  }
  const PlacementResult pf = placeLandmarksByPercentage(rf, uf, opt);
  EXPECT_LT(pf.lengthAxis.z(), -0.99) << pf.distal.reason;

  // Explicit +axis and a hint override the detection.
  opt.distalEnd = DistalEndMode::PlusAxis;
  EXPECT_LT(placeLandmarksByPercentage(r, u, opt).lengthAxis.z(), -0.99);
  opt.distalEnd = DistalEndMode::NearerHint;
  opt.distalHint = Vec3(10, 0, 250);
  EXPECT_NEAR(placeLandmarksByPercentage(r, u, opt).distalEnd.z(), 240.0, 1e-9);
}

TEST(LandmarkPlacement, RefusesWhenItCannotTell)
{
  // Two bones of equal length: which is the radius?
  const TriMesh a = ringBone(13.5, 0, 240, 24, 120, [](double t, double) { return 6 + 8 * t; });
  const TriMesh b = ringBone(-13.5, 0, 240, 24, 120, [](double t, double) { return 6 + 8 * t; });
  PlacementOptions opt;
  opt.labels = { "X" };
  opt.percentages = { 50 };
  try
  {
    placeLandmarksByPercentage(a, b, opt);
    FAIL() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("cannot tell the distal end"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("DistalEnd"), std::string::npos) << e.what();
  }
  // A cylinder (ends alike) beside a longer bone.
  const TriMesh c = ringBone(13.5, 0, 240, 24, 120, [](double, double) { return 8.0; });
  EXPECT_THROW(placeLandmarksByPercentage(c, ulnaLike(), opt), InputError);
  opt.distalEnd = DistalEndMode::MinusAxis;
  EXPECT_NO_THROW(placeLandmarksByPercentage(c, ulnaLike(), opt));
}

TEST(LandmarkPlacement, InputErrors)
{
  const TriMesh r = radiusLike(), u = ulnaLike();
  PlacementOptions opt;
  opt.labels = { "A", "B" };
  opt.percentages = { 50 };
  opt.distalEnd = DistalEndMode::MinusAxis;
  auto message = [&](const TriMesh& bone, const TriMesh& other) {
    try
    {
      placeLandmarksByPercentage(bone, other, opt);
    }
    catch (const InputError& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(r, u).find("2 Labels but 1 Percentages"), std::string::npos);
  opt.percentages = { 50, 120 };
  EXPECT_NE(message(r, u).find("outside 0..100"), std::string::npos);
  opt.percentages = { 50, -1 };
  EXPECT_NE(message(r, u).find("outside 0..100"), std::string::npos);
  opt.percentages = { 0, 100 };
  EXPECT_EQ(message(r, u), "no error");
  EXPECT_NE(message(TriMesh(), u).find("Bone is empty"), std::string::npos);
  EXPECT_NE(message(r, TriMesh()).find("OtherBone is empty"), std::string::npos);
  EXPECT_NE(message(radiusLike(0.001), u).find("metres"), std::string::npos);
  EXPECT_NE(message(r, ulnaLike(-500)).find("different frames"), std::string::npos);
  opt.boneLength = -1;
  EXPECT_NE(message(r, u).find("BoneLength must be 0"), std::string::npos);
  opt.boneLength = 0;
  opt.crest.window = 0;
  EXPECT_NE(message(r, u).find("sharpness window must be positive"), std::string::npos);
}

TEST(LandmarkPlacement, LandmarksOnOneVertexAreWarnedAbout)
{
  // 50.4 and 50.45 % of 240 mm (120.96 and 121.08 mm): both on the crest, 0.12 mm apart.
  const TriMesh r = radiusLike(), u = ulnaLike();
  PlacementOptions opt;
  opt.labels = { "A", "B", "C" };
  opt.percentages = { 50.4, 50.45, 70.0 };
  opt.distalEnd = DistalEndMode::MinusAxis;
  const PlacementResult res = placeLandmarksByPercentage(r, u, opt);
  ASSERT_EQ(res.landmarks.size(), 3u);
  EXPECT_NEAR((res.landmarks[0].point - res.landmarks[1].point).norm(), 0.12, 0.01);
  int warned = 0;
  for (const auto& w : res.warnings)
    warned += w.find("landmarks 'A' and 'B' are 0.12 mm apart") != std::string::npos &&
      w.find("a ligament between them has no width") != std::string::npos;
  EXPECT_EQ(warned, 1);
  for (const auto& w : res.warnings)
    EXPECT_EQ(w.find("'C'"), std::string::npos) << w;
}
