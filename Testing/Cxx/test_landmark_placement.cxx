// PlaceLandmarksByPercentage core: analytic ring-stacked "bones" whose crest, length and
// ends are known exactly.
#include "LandmarkPlacement.h"

#include <gtest/gtest.h>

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
    EXPECT_NEAR(lm.percent, lm.requestedPercent, 1.0) << lm.label;
    // on the crest column: the ring vertex at theta = pi, i.e. facing the ulna (-x)
    EXPECT_NEAR(lm.point.y(), 0.0, 1e-9) << lm.label;
    EXPECT_LT(lm.point.x(), 13.5 - 6.0) << lm.label;
    EXPECT_EQ(r.points[static_cast<std::size_t>(lm.vertexId)], lm.point);
    EXPECT_GT((lm.point - lm.sectionCentroid).dot(lm.otherSectionCentroid - lm.sectionCentroid), 0);
  }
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
  opt.slabThickness = 0;
  EXPECT_NE(message(r, u).find("SlabThickness"), std::string::npos);
}

TEST(LandmarkPlacement, LandmarksOnOneVertexAreWarnedAbout)
{
  // 50.4 and 50.45 % of 240 mm (120.96 and 121.08 mm, 0.12 mm apart): both 2 mm slabs hold
  // only the ring at z = 121 mm (rings 1.98 mm apart), so both land on its crest vertex.
  const TriMesh r = radiusLike(), u = ulnaLike();
  PlacementOptions opt;
  opt.labels = { "A", "B", "C" };
  opt.percentages = { 50.4, 50.45, 70.0 };
  opt.distalEnd = DistalEndMode::MinusAxis;
  const PlacementResult res = placeLandmarksByPercentage(r, u, opt);
  ASSERT_EQ(res.landmarks.size(), 3u);
  EXPECT_EQ(res.landmarks[0].vertexId, res.landmarks[1].vertexId);
  int warned = 0;
  for (const auto& w : res.warnings)
    warned += w.find("landmarks 'A' and 'B' are the same bone vertex") != std::string::npos &&
      w.find("0.12 mm apart on this 240.0 mm bone") != std::string::npos;
  EXPECT_EQ(warned, 1);
  for (const auto& w : res.warnings)
    EXPECT_EQ(w.find("'C'"), std::string::npos) << w;
}
