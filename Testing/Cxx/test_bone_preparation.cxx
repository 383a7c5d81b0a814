// PrepareBone core (Filters/Core/mesh/BonePreparation): analytic shapes of known size (capsule:
// length, area, volume), unit detection, the distal-end rules, partial (cut) bones, a
// catalogue of damaged inputs made from a clean capsule, each repaired or refused with a
// clear message, and the side from a reference bone (real OpenSim bones and mirrored copies;
// symmetric capsules undetermined).
#include "BonePreparation.h"
#include "MeshChecks.h"
#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

using namespace ligament;
using ligament::testing::contains;
using ligament::testing::messageOf;

namespace
{

/// Closed surface of revolution around z from z = 0 to z = top through the rings (z, rho),
/// with a pole vertex at each end, outward oriented.
TriMesh revolution(const std::vector<std::pair<double, double>>& rings, double top, int nt)
{
  TriMesh m;
  m.points.emplace_back(0, 0, 0);
  for (const auto& r : rings)
    for (int i = 0; i < nt; ++i)
    {
      const double t = 2 * M_PI * i / nt;
      m.points.emplace_back(r.second * std::cos(t), r.second * std::sin(t), r.first);
    }
  m.points.emplace_back(0, 0, top);
  const int nr = static_cast<int>(rings.size());
  auto id = [&](int k, int i) { return 1 + k * nt + (i % nt); };
  for (int i = 0; i < nt; ++i)
    m.triangles.push_back({ 0, id(0, i + 1), id(0, i) });
  for (int k = 0; k + 1 < nr; ++k)
    for (int i = 0; i < nt; ++i)
    {
      m.triangles.push_back({ id(k, i), id(k, i + 1), id(k + 1, i + 1) });
      m.triangles.push_back({ id(k, i), id(k + 1, i + 1), id(k + 1, i) });
    }
  const int pole = static_cast<int>(m.points.size()) - 1;
  for (int i = 0; i < nt; ++i)
    m.triangles.push_back({ pole, id(nr - 1, i), id(nr - 1, i + 1) });
  return m;
}

/// Capsule along z: cylinder of radius r and height h between two hemispheres; length h + 2r.
TriMesh capsule(double r, double h, int nt = 64, int nCap = 16, int nCyl = 60)
{
  std::vector<std::pair<double, double>> rings;
  for (int i = 1; i <= nCap; ++i)
  {
    const double a = 0.5 * M_PI * i / nCap;
    rings.emplace_back(r - r * std::cos(a), r * std::sin(a));
  }
  for (int i = 1; i < nCyl; ++i)
    rings.emplace_back(r + h * i / nCyl, r);
  for (int i = nCap; i >= 1; --i)
  {
    const double a = 0.5 * M_PI * i / nCap;
    rings.emplace_back(r + h + r * std::cos(a), r * std::sin(a));
  }
  return revolution(rings, h + 2 * r, nt);
}

/// A bone-like spindle of length 240 mm whose ends differ: section radius 14 mm near z = 0
/// and 8 mm near z = 240 (so the z = 0 end is the larger one).
TriMesh taperedBone()
{
  std::vector<std::pair<double, double>> rings;
  const int n = 80;
  for (int k = 1; k < n; ++k)
  {
    const double z = 240.0 * k / n;
    const double u = 2.0 * z / 240.0 - 1.0; // -1 .. 1
    const double envelope = std::sqrt(std::max(0.0, 1.0 - std::pow(u, 8)));
    const double rho = (14.0 + (8.0 - 14.0) * z / 240.0) * envelope;
    rings.emplace_back(z, rho);
  }
  return revolution(rings, 240.0, 48);
}

void scale(TriMesh& m, double s)
{
  for (auto& p : m.points)
    p *= s;
}

PreparationOptions keepResolution()
{
  PreparationOptions o;
  o.resolution.method = ResolutionMethod::Keep;
  return o;
}

/// Every output must be a manifold, consistently and outward oriented triangle surface.
void expectClean(const TriMesh& m, const PreparationReport& r)
{
  const SurfaceReport s = analyseSurface(m);
  EXPECT_EQ(s.nonManifoldEdges, 0u);
  EXPECT_EQ(s.inconsistentEdges, 0u);
  EXPECT_EQ(s.degenerateTriangles, 0u);
  EXPECT_EQ(r.nonManifoldEdges, 0u);
  if (s.closed())
  {
    EXPECT_GT(s.signedVolume, 0.0) << "closed output must be outward oriented";
  }
}

const double kCapsuleR = 12.0, kCapsuleH = 216.0; // length 240 mm
double capsuleVolume() { return M_PI * kCapsuleR * kCapsuleR * kCapsuleH + 4.0 / 3.0 * M_PI * std::pow(kCapsuleR, 3); }
double capsuleArea() { return 2 * M_PI * kCapsuleR * kCapsuleH + 4 * M_PI * kCapsuleR * kCapsuleR; }

} // namespace

TEST(BonePreparation, CapsuleKeepsLengthAreaVolumeWhenRemeshedTo3000Vertices)
{
  const TriMesh in = capsule(kCapsuleR, kCapsuleH);
  PreparationReport r;
  const TriMesh out = prepareBone(in, PreparationOptions{}, r);
  expectClean(out, r);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.units.unit, "mm");
  EXPECT_DOUBLE_EQ(r.units.scale, 1.0);
  EXPECT_NEAR(r.anatomy.length, 240.0, 1.0);
  EXPECT_NEAR(std::abs(r.anatomy.axis.z()), 1.0, 1e-3);
  EXPECT_NEAR(r.volume, capsuleVolume(), 0.02 * capsuleVolume());
  EXPECT_NEAR(r.area, capsuleArea(), 0.02 * capsuleArea());
  EXPECT_NEAR(static_cast<double>(out.points.size()), 3000.0, 600.0);
  EXPECT_EQ(r.resolution.pointsAfter, out.points.size());
  EXPECT_GT(r.resolution.hausdorff, 0.0);
  EXPECT_LT(r.resolution.hausdorff, 1.0);
  EXPECT_TRUE(r.resolution.withinTolerance);
  // Both ends are the same size: the radius rule cannot tell, and says so.
  EXPECT_FALSE(r.anatomy.distalKnown);
  EXPECT_EQ(r.anatomy.distalMethod, "undetermined");
  EXPECT_FALSE(r.summary().empty());
}

TEST(BonePreparation, DecimationToTargetEdgeLength)
{
  const TriMesh in = capsule(kCapsuleR, kCapsuleH);
  PreparationOptions o;
  o.resolution.method = ResolutionMethod::Decimate;
  o.resolution.targetEdgeLength = 6.0;
  PreparationReport r;
  const TriMesh out = prepareBone(in, o, r);
  expectClean(out, r);
  EXPECT_LT(out.points.size(), in.points.size() / 2);
  EXPECT_NEAR(r.volume, capsuleVolume(), 0.03 * capsuleVolume());
  EXPECT_LT(r.resolution.hausdorff, 1.5);
}

TEST(BonePreparation, UnitsDetectedFromTheLength)
{
  struct Case
  {
    double factor;
    const char* unit;
    double scale;
  };
  for (const Case c : { Case{ 0.001, "m", 1000.0 }, Case{ 0.1, "cm", 10.0 }, Case{ 1000.0, "um", 0.001 } })
  {
    TriMesh m = capsule(kCapsuleR, kCapsuleH, 32, 6, 20);
    scale(m, c.factor);
    PreparationReport r;
    const TriMesh out = prepareBone(m, keepResolution(), r);
    EXPECT_EQ(r.units.unit, c.unit) << c.factor;
    EXPECT_DOUBLE_EQ(r.units.scale, c.scale);
    EXPECT_NEAR(r.anatomy.length, 240.0, 1e-6 * 240.0 + 1e-9) << c.factor;
    EXPECT_TRUE(contains(r.summary(), "units: " + std::string(c.unit)));
  }
}

TEST(BonePreparation, ArbitraryUnitsAreRefusedUnlessGivenOrNormalised)
{
  TriMesh m = capsule(kCapsuleR, kCapsuleH, 32, 6, 20);
  scale(m, 4.7 / 240.0); // as the openforge radius: 4.7 units long
  PreparationReport r;
  const std::string msg = messageOf([&] { prepareBone(m, keepResolution(), r); });
  EXPECT_TRUE(contains(msg, "cannot tell the units")) << msg;
  EXPECT_TRUE(contains(msg, "ScaleFactor")) << msg;

  PreparationOptions o = keepResolution();
  o.units.mode = UnitMode::Explicit;
  o.units.scale = 50.0;
  prepareBone(m, o, r);
  EXPECT_NEAR(r.anatomy.length, 235.0, 1e-6);
  o.units.mode = UnitMode::Normalise;
  prepareBone(m, o, r);
  EXPECT_NEAR(r.anatomy.length, 240.0, 1e-6); // middle of the radius range 190..290
  EXPECT_EQ(r.units.unit, "normalised");
  o.units.mode = UnitMode::Explicit;
  o.units.scale = -1;
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(m, o, r); }), "ScaleFactor must be a positive"));
}

TEST(BonePreparation, GenericBoneUsesTheGivenRange)
{
  TriMesh m = capsule(5.0, 40.0, 32, 6, 20); // 50 mm long
  scale(m, 0.001);
  PreparationOptions o = keepResolution();
  o.units.type = BoneType::Generic;
  o.units.genericRange = { 30.0, 80.0 };
  PreparationReport r;
  prepareBone(m, o, r);
  EXPECT_EQ(r.units.unit, "m");
  EXPECT_NEAR(r.anatomy.length, 50.0, 1e-6);
  EXPECT_EQ(r.anatomy.distalMethod, "undetermined");
  o.units.genericRange = { 80.0, 30.0 };
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(m, o, r); }), "0 < min < max"));
}

TEST(BonePreparation, DistalEndRulesForRadiusAndUlna)
{
  const TriMesh bone = taperedBone(); // larger end at z = 0
  PreparationOptions o = keepResolution();
  PreparationReport r;
  prepareBone(bone, o, r);
  ASSERT_TRUE(r.anatomy.distalKnown) << r.anatomy.distalReason;
  EXPECT_NEAR(r.anatomy.distalEnd.z(), 0.0, 1e-9);    // radius: distal = larger end
  EXPECT_NEAR(r.anatomy.proximalEnd.z(), 240.0, 1e-9);
  EXPECT_NEAR(r.anatomy.axis.z(), 1.0, 1e-6);         // distal -> proximal
  EXPECT_GT(r.anatomy.endSizeMinus, 1.15 * r.anatomy.endSizePlus);

  o.units.type = BoneType::Ulna;
  prepareBone(bone, o, r);
  ASSERT_TRUE(r.anatomy.distalKnown);
  EXPECT_NEAR(r.anatomy.distalEnd.z(), 240.0, 1e-9);  // ulna: distal = smaller end
  EXPECT_NEAR(r.anatomy.axis.z(), -1.0, 1e-6);

  o.anatomy.distal = DistalEndChoice::NearerHint;
  o.anatomy.distalHint = Vec3(0, 0, -5);
  prepareBone(bone, o, r);
  EXPECT_EQ(r.anatomy.distalMethod, "hint");
  EXPECT_NEAR(r.anatomy.distalEnd.z(), 0.0, 1e-9);
  o.anatomy.distalHint = Vec3(0, 0, 120);
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(bone, o, r); }), "about as far from both ends"));

  o.anatomy.distal = DistalEndChoice::PlusAxis;
  o.anatomy.side = BoneSide::Left;
  prepareBone(bone, o, r);
  EXPECT_NEAR(r.anatomy.distalEnd.z(), 240.0, 1e-9);
  EXPECT_EQ(r.anatomy.side, BoneSide::Left);
  EXPECT_EQ(r.anatomy.sideMethod, "given");
}

namespace
{
/// The capsule with its top half cut off (z > zCut removed): an open tube closed at z = 0,
/// like a distal segment from CT. Returns the mesh (unused points removed).
TriMesh cutCapsule(double zCut)
{
  TriMesh full = capsule(kCapsuleR, kCapsuleH, 64, 16, 60);
  TriMesh m;
  std::vector<int> map(full.points.size(), -1);
  for (const auto& t : full.triangles)
  {
    bool keep = true;
    for (int v : t)
      keep = keep && full.points[static_cast<std::size_t>(v)].z() <= zCut;
    if (!keep)
      continue;
    std::array<int, 3> nt{};
    for (int k = 0; k < 3; ++k)
    {
      int& n = map[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      if (n < 0)
      {
        n = static_cast<int>(m.points.size());
        m.points.push_back(full.points[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]);
      }
      nt[static_cast<std::size_t>(k)] = n;
    }
    m.triangles.push_back(nt);
  }
  return m;
}
} // namespace

TEST(BonePreparation, PartialBoneStaysOpenWithItsCutProximal)
{
  // 60 mm distal segment, 24 mm wide: its principal axis is still z, but the axis comes
  // from the cut's normal here.
  const TriMesh tube = cutCapsule(58.8 + 1e-9); // at the 13th shaft ring: z = 12 + 13 x 3.6
  PreparationReport r;
  const TriMesh out = prepareBone(tube, PreparationOptions{}, r);
  expectClean(out, r);
  EXPECT_FALSE(r.closed);
  EXPECT_GT(r.boundaryEdges, 0u);
  EXPECT_EQ(r.repair.cuts, 1u);
  EXPECT_EQ(r.repair.holesFilled, 0u);
  EXPECT_TRUE(r.anatomy.partial);
  EXPECT_EQ(r.anatomy.axisMethod, "cut normal");
  EXPECT_EQ(r.units.unit, "mm");
  EXPECT_NEAR(r.anatomy.length, 58.8, 0.5);
  ASSERT_TRUE(r.anatomy.distalKnown);
  EXPECT_NEAR(r.anatomy.distalEnd.z(), 0.0, 0.5); // the intact end
  EXPECT_NEAR(r.anatomy.axis.z(), 1.0, 1e-3);

  // The same tube in metres is still recognised (partial: the lower bound is relaxed).
  TriMesh metres = tube;
  scale(metres, 0.001);
  prepareBone(metres, keepResolution(), r);
  EXPECT_EQ(r.units.unit, "m");

  // Asked to, the cut is closed; the axis still comes from the (filled) cut.
  PreparationOptions o = keepResolution();
  o.repair.fillHoles = HoleFilling::All;
  const TriMesh closed = prepareBone(tube, o, r);
  expectClean(closed, r);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.repair.cutsFilled, 1u);
  EXPECT_EQ(r.anatomy.axisMethod, "cut normal");
  EXPECT_NEAR(r.anatomy.distalEnd.z(), 0.0, 0.5);
}

TEST(BonePreparation, BoundaryLoopsTellCutsFromHoles)
{
  const TriMesh tube = cutCapsule(58.8 + 1e-9);
  const auto loops = boundaryLoops(tube, 24.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].cut);
  EXPECT_NEAR(loops[0].diameter, 24.0, 0.1);
  EXPECT_NEAR(std::abs(loops[0].areaVector.z()), M_PI * 144.0, 0.01 * M_PI * 144.0);
  // A slit (three quads missing along the length, as in the OpenSim bones) is a hole.
  TriMesh slit = capsule(kCapsuleR, kCapsuleH, 32, 6, 20);
  std::vector<std::array<int, 3>> kept;
  for (std::size_t i = 0; i < slit.triangles.size(); ++i)
  {
    const bool gone = (i >= 32 && (i - 32) / 2 % 32 == 5 && (i - 32) / 64 >= 8 && (i - 32) / 64 <= 10);
    if (!gone)
      kept.push_back(slit.triangles[i]);
  }
  ASSERT_EQ(kept.size(), slit.triangles.size() - 6);
  slit.triangles = kept;
  const auto l2 = boundaryLoops(slit, 24.0);
  ASSERT_EQ(l2.size(), 1u);
  EXPECT_FALSE(l2[0].cut);
}

// ---------------------------------------------------------------- damage catalogue

TEST(BonePreparationDamage, PunchedHolesAreFilled)
{
  TriMesh m = capsule(kCapsuleR, kCapsuleH, 48, 10, 40);
  // Remove the triangles around two vertices of the shaft: two holes.
  const int v1 = 1 + 20 * 48 + 5, v2 = 1 + 30 * 48 + 30;
  std::vector<std::array<int, 3>> kept;
  for (const auto& t : m.triangles)
    if (std::find(t.begin(), t.end(), v1) == t.end() && std::find(t.begin(), t.end(), v2) == t.end())
      kept.push_back(t);
  m.triangles = kept;
  ASSERT_GT(analyseSurface(m).boundaryEdges, 0u);
  PreparationReport r;
  const TriMesh out = prepareBone(m, keepResolution(), r);
  expectClean(out, r);
  EXPECT_EQ(r.repair.holesFilled, 2u);
  EXPECT_EQ(r.repair.cuts, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.volume, capsuleVolume(), 0.01 * capsuleVolume());
  // Not asked to fill: the holes stay, and are reported.
  PreparationOptions o = keepResolution();
  o.repair.fillHoles = HoleFilling::None;
  prepareBone(m, o, r);
  EXPECT_EQ(r.repair.holesLeft, 2u);
  EXPECT_FALSE(r.closed);
}

TEST(BonePreparationDamage, FlippedFacesAreReoriented)
{
  TriMesh m = capsule(kCapsuleR, kCapsuleH, 48, 10, 40);
  std::mt19937 rng(7);
  for (auto& t : m.triangles)
    if (rng() % 10 == 0)
      std::swap(t[1], t[2]);
  ASSERT_GT(analyseSurface(m).inconsistentEdges, 0u);
  PreparationReport r;
  const TriMesh out = prepareBone(m, keepResolution(), r);
  expectClean(out, r);
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.volume, capsuleVolume(), 0.01 * capsuleVolume());
  // All faces inward: flipped back outward.
  TriMesh inward = capsule(kCapsuleR, kCapsuleH, 48, 10, 40);
  for (auto& t : inward.triangles)
    std::swap(t[1], t[2]);
  prepareBone(inward, keepResolution(), r);
  EXPECT_GT(r.volume, 0.0);
}

TEST(BonePreparationDamage, DuplicatedFacesAndPointsAreMerged)
{
  TriMesh m = capsule(kCapsuleR, kCapsuleH, 48, 10, 40);
  const std::size_t n = m.triangles.size();
  for (std::size_t i = 0; i < 50; ++i)
  {
    auto t = m.triangles[i * 7];
    if (i % 2)
      std::swap(t[1], t[2]); // duplicates in both orientations
    m.triangles.push_back(t);
  }
  // Unshare the vertices of every 5th triangle (as STL files store them).
  for (std::size_t i = 0; i < n; i += 5)
    for (int& v : m.triangles[i])
    {
      m.points.push_back(m.points[static_cast<std::size_t>(v)]);
      v = static_cast<int>(m.points.size()) - 1;
    }
  PreparationReport r;
  const TriMesh out = prepareBone(m, keepResolution(), r);
  expectClean(out, r);
  EXPECT_EQ(r.repair.duplicateFaces, 50u);
  EXPECT_GT(r.repair.mergedPoints, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(out.triangles.size(), n);
}

TEST(BonePreparationDamage, NonManifoldFansAreSplit)
{
  TriMesh m = capsule(kCapsuleR, kCapsuleH, 48, 10, 40);
  // Two fins on one edge (four triangles on it) and a second capsule-free fan touching a
  // vertex only (a non-manifold vertex).
  const auto t0 = m.triangles[500];
  const Vec3 mid = 0.5 * (m.points[static_cast<std::size_t>(t0[0])] + m.points[static_cast<std::size_t>(t0[1])]);
  for (double off : { 5.0, 9.0 })
  {
    m.points.push_back(mid + Vec3(mid.x(), mid.y(), 0).normalized() * off + Vec3(0, 0, 1));
    m.triangles.push_back({ t0[0], t0[1], static_cast<int>(m.points.size()) - 1 });
  }
  const int apex = m.triangles[900][0];
  const Vec3 pa = m.points[static_cast<std::size_t>(apex)];
  const Vec3 out1 = pa + Vec3(pa.x(), pa.y(), 0).normalized() * 6.0;
  m.points.push_back(out1 + Vec3(0, 0, 2));
  m.points.push_back(out1 + Vec3(0, 2, 0));
  m.triangles.push_back({ apex, static_cast<int>(m.points.size()) - 2, static_cast<int>(m.points.size()) - 1 });
  ASSERT_GT(analyseSurface(m).nonManifoldEdges, 0u);
  PreparationReport r;
  const TriMesh out = prepareBone(m, keepResolution(), r);
  expectClean(out, r);
  EXPECT_GT(r.repair.nonManifoldSplits, 0u);
  EXPECT_GT(r.repair.removedComponents, 0u); // the split fins are small pieces
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.volume, capsuleVolume(), 0.01 * capsuleVolume());
}

TEST(BonePreparationDamage, SpikesAreRemoved)
{
  TriMesh m = capsule(kCapsuleR, kCapsuleH, 48, 10, 40);
  const std::size_t v = 1 + 20 * 48 + 3;
  const Vec3 p = m.points[v];
  m.points[v] = p + Vec3(p.x(), p.y(), 0).normalized() * 80.0; // an 80 mm spike
  PreparationReport r;
  const TriMesh out = prepareBone(m, PreparationOptions{}, r);
  expectClean(out, r);
  EXPECT_EQ(r.repair.spikes, 1u);
  EXPECT_NEAR(r.anatomy.length, 240.0, 1.0);
  EXPECT_NEAR(r.volume, capsuleVolume(), 0.02 * capsuleVolume());
  EXPECT_TRUE(contains(r.summary(), "spike"));
  // Spike removal off: the spike stays (and is measured).
  PreparationOptions o = keepResolution();
  o.repair.removeSpikes = false;
  const TriMesh spiky = prepareBone(m, o, r);
  EXPECT_EQ(r.repair.spikes, 0u);
  double radial = 0;
  for (const auto& q : spiky.points)
    radial = std::max(radial, std::hypot(q.x(), q.y()));
  EXPECT_GT(radial, 80.0);
}

TEST(BonePreparationDamage, BadInputIsRefusedWithAMessage)
{
  PreparationReport r;
  const PreparationOptions o;
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(TriMesh{}, o, r); }), "is empty"));
  TriMesh nan = capsule(kCapsuleR, kCapsuleH, 16, 4, 10);
  nan.points[10].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(nan, o, r); }), "non-finite"));
  TriMesh inf = capsule(kCapsuleR, kCapsuleH, 16, 4, 10);
  inf.points[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(inf, o, r); }), "non-finite"));
  TriMesh bad = capsule(kCapsuleR, kCapsuleH, 16, 4, 10);
  bad.triangles[2][1] = 100000;
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(bad, o, r); }), "references vertex"));
  TriMesh flat;
  flat.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0) };
  flat.triangles = { { 0, 1, 2 } };
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(flat, o, r); }), "degenerate"));
  PreparationOptions few;
  few.resolution.targetVertices = 3;
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(capsule(kCapsuleR, kCapsuleH, 16, 4, 10), few, r); }),
    "TargetVertices"));
}

// ---------------------------------------------------------------------------------------
// Side from a reference bone (detectSide, prepareBone with AnatomyOptions::sideReference) on
// the OpenSim bones of Data/bones/opensim (metres; r_* and arm_r_* are right
// bones, l_* left ones: the l_ files are the r_ ones mirrored in z; arm_r_* come from another
// model, so they are a different right bone).
namespace
{
/// The numbers between the tags of the DataArray whose opening tag contains `key`, after
/// position `from` (the OpenSim files are ASCII VTK XML).
std::vector<double> asciiArray(const std::string& xml, const std::string& key, std::size_t from = 0)
{
  const std::size_t k = xml.find(key, from);
  if (k == std::string::npos)
    throw std::runtime_error("no " + key + " in the file");
  const std::size_t start = xml.find('>', k) + 1;
  const std::size_t end = xml.find('<', start);
  std::istringstream in(xml.substr(start, end - start));
  std::vector<double> v;
  for (double x; in >> x;)
    v.push_back(x);
  return v;
}

/// An ASCII VTK XML PolyData of triangles (Points, Polys connectivity/offsets), in its units.
TriMesh readAsciiVtp(const std::string& path)
{
  std::ifstream f(path);
  if (!f)
    throw std::runtime_error("cannot open " + path + " (Data/bones of the project)");
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::vector<double> p = asciiArray(xml, "DataArray", xml.find("<Points>"));
  const std::size_t polys = xml.find("<Polys>");
  const std::vector<double> conn = asciiArray(xml, "Name=\"connectivity\"", polys);
  const std::vector<double> offs = asciiArray(xml, "Name=\"offsets\"", polys);
  TriMesh m;
  for (std::size_t i = 0; i + 2 < p.size(); i += 3)
    m.points.emplace_back(p[i], p[i + 1], p[i + 2]);
  std::size_t begin = 0;
  for (const double o : offs)
  {
    const auto end = static_cast<std::size_t>(o);
    for (std::size_t j = begin + 1; j + 1 < end; ++j) // fan (the files hold triangles)
      m.triangles.push_back({ static_cast<int>(conn[begin]), static_cast<int>(conn[j]),
        static_cast<int>(conn[j + 1]) });
    begin = end;
  }
  return m;
}

TriMesh opensim(const std::string& name)
{
  return readAsciiVtp(std::string(LIGAMENT_BONE_DATA) + "/opensim/" + name);
}

/// Mirrored across x = 0 (triangles reversed, so that it stays outward oriented).
TriMesh mirroredX(TriMesh m)
{
  for (auto& p : m.points)
    p.x() = -p.x();
  for (auto& t : m.triangles)
    std::swap(t[1], t[2]);
  return m;
}

bool hasWarning(const PreparationReport& r, const std::string& text)
{
  return std::any_of(
    r.warnings.begin(), r.warnings.end(), [&](const std::string& w) { return contains(w, text); });
}

/// prepareBone (default resolution) with a side reference.
PreparationReport prepareWithReference(const TriMesh& bone, const TriMesh& reference,
  BoneType type, BoneSide referenceSide, BoneSide given = BoneSide::Unknown)
{
  PreparationOptions o;
  o.units.type = type;
  o.anatomy.side = given;
  o.anatomy.sideReference = &reference;
  o.anatomy.referenceSide = referenceSide;
  PreparationReport r;
  prepareBone(bone, o, r);
  return r;
}
} // namespace

TEST(BonePreparationSide, OpenSimBonesTellTheirSideAgainstAReference)
{
  for (const std::string bone : { "radius", "ulna" })
  {
    SCOPED_TRACE(bone);
    const BoneType type = bone == "radius" ? BoneType::Radius : BoneType::Ulna;
    const TriMesh reference = opensim("r_" + bone + ".vtp"); // right, metres: converted
    const TriMesh other = opensim("arm_r_" + bone + ".vtp"); // another right bone
    const PreparationReport right = prepareWithReference(other, reference, type, BoneSide::Right);
    ASSERT_TRUE(right.anatomy.sideCompared);
    const SideDecision& d = right.anatomy.sideDecision;
    EXPECT_TRUE(d.determined) << d.method;
    EXPECT_EQ(right.anatomy.side, BoneSide::Right) << d.method;
    EXPECT_LT(d.rmsDirect * kSideRatioThreshold, d.rmsMirrored) << d.method;
    EXPECT_TRUE(contains(right.anatomy.sideMethod, "reference (RMS mirrored")) << right.anatomy.sideMethod;
    std::cout << bone << " arm_r_ vs r_: " << d.method << "\n";

    // The same bone mirrored must flip the answer, with the two RMS values exchanged about.
    const PreparationReport left =
      prepareWithReference(mirroredX(other), reference, type, BoneSide::Right);
    const SideDecision& m = left.anatomy.sideDecision;
    EXPECT_TRUE(m.determined) << m.method;
    EXPECT_EQ(left.anatomy.side, BoneSide::Left) << m.method;
    EXPECT_LT(m.rmsMirrored * kSideRatioThreshold, m.rmsDirect) << m.method;
    std::cout << bone << " arm_r_ mirrored vs r_: " << m.method << "\n";

    // A left reference: the right bone is the other side of it.
    const PreparationReport vsLeft =
      prepareWithReference(other, opensim("l_" + bone + ".vtp"), type, BoneSide::Left);
    EXPECT_EQ(vsLeft.anatomy.side, BoneSide::Right) << vsLeft.anatomy.sideMethod;

    // A given Side overrides the reference; a disagreeing reference gives a warning.
    const PreparationReport given =
      prepareWithReference(other, reference, type, BoneSide::Right, BoneSide::Left);
    EXPECT_EQ(given.anatomy.side, BoneSide::Left);
    EXPECT_EQ(given.anatomy.sideMethod, "given");
    EXPECT_TRUE(hasWarning(given, "the given Side is left but the Reference says right"));
  }
}

TEST(BonePreparationSide, MirrorSymmetricShapesAreUndetermined)
{
  // Two capsules of different size (both mirror symmetric): the bone and its mirror image fit
  // equally, so the side cannot be told.
  const TriMesh bone = capsule(kCapsuleR, kCapsuleH);
  const TriMesh reference = capsule(13.0, 200.0, 48, 12, 40);
  const SideDecision d = detectSide(bone, reference, BoneSide::Right);
  EXPECT_FALSE(d.determined) << d.method;
  EXPECT_EQ(d.side, BoneSide::Unknown);
  EXPECT_LT(d.ratio, kSideRatioThreshold);
  EXPECT_TRUE(contains(d.method, "undetermined")) << d.method;

  PreparationOptions o;
  o.units.type = BoneType::Generic;
  o.anatomy.sideReference = &reference;
  o.anatomy.referenceSide = BoneSide::Left;
  PreparationReport r;
  std::vector<double> progress;
  prepareBone(bone, o, r, [&](double f) { progress.push_back(f); });
  EXPECT_EQ(r.anatomy.side, BoneSide::Unknown);
  // The two rigid fits report progress between 0.92 and 0.99, the whole run in order.
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_GT(std::count_if(progress.begin(), progress.end(),
              [](double f) { return f > 0.92 && f < 0.99; }), 10);
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
  EXPECT_TRUE(contains(r.anatomy.sideMethod, "undetermined (")) << r.anatomy.sideMethod;
  EXPECT_TRUE(hasWarning(r, "the side is not known"));
}

TEST(BonePreparationSide, BadReferencesAreRefused)
{
  const TriMesh bone = capsule(kCapsuleR, kCapsuleH);
  EXPECT_TRUE(contains(messageOf([&] { detectSide(bone, bone, BoneSide::Unknown); }),
    "side of the Reference bone is not known"));
  EXPECT_TRUE(contains(messageOf([&] { detectSide(bone, bone, BoneSide::Left, 1.0); }),
    "SideRatioThreshold must be above 1"));
  TriMesh tiny = capsule(0.1, 0.5); // 0.7 units long: no unit makes it a radius
  PreparationOptions o;
  o.anatomy.sideReference = &tiny;
  o.anatomy.referenceSide = BoneSide::Left;
  PreparationReport r;
  const std::string msg = messageOf([&] { prepareBone(bone, o, r); });
  EXPECT_TRUE(contains(msg, "the Reference input (used to tell the side)")) << msg;
  const TriMesh empty;
  o.anatomy.sideReference = &empty;
  EXPECT_TRUE(contains(messageOf([&] { prepareBone(bone, o, r); }), "PrepareBone: the Reference input"));
}
