// Similarity metrics: hand-computed small cases, a known translation, point-to-surface against
// analytic distances, brute force on random sets, threads, and the error cases.
#include "Similarity.h"

#include "SpatialSearch.h"
#include "TestMeshes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

using namespace ligament;
using namespace ligament::testing;

namespace
{
std::vector<Vec3> randomPoints(std::size_t n, unsigned seed, double scale)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Vec3> p(n);
  for (auto& x : p)
    x = Vec3(u(rng), u(rng), u(rng));
  return p;
}

std::vector<double> bruteForce(const std::vector<Vec3>& q, const std::vector<Vec3>& t)
{
  std::vector<double> d(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
  {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& c : t)
    {
      const double dx = q[i][0] - c[0], dy = q[i][1] - c[1], dz = q[i][2] - c[2];
      best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    d[i] = best;
  }
  return d;
}

} // namespace

TEST(Similarity, HandComputedPointToPoint)
{
  // M = {(0,0,0), (1,0,0)}, R = {(0,0,0), (0,2,0), (3,0,0)}.
  // M->R: 0, 1.   R->M: 0, 2 (to the origin), 2 (to (1,0,0)).
  const std::vector<Vec3> M = { { 0, 0, 0 }, { 1, 0, 0 } };
  const std::vector<Vec3> R = { { 0, 0, 0 }, { 0, 2, 0 }, { 3, 0, 0 } };
  const SimilarityResult r = computeSimilarity(M, R);
  ASSERT_EQ(r.meshToReference.distance.size(), 2u);
  ASSERT_EQ(r.referenceToMesh.distance.size(), 3u);
  EXPECT_DOUBLE_EQ(r.meshToReference.distance[0], 0.0);
  EXPECT_DOUBLE_EQ(r.meshToReference.distance[1], 1.0);
  EXPECT_DOUBLE_EQ(r.referenceToMesh.distance[0], 0.0);
  EXPECT_DOUBLE_EQ(r.referenceToMesh.distance[1], 2.0);
  EXPECT_DOUBLE_EQ(r.referenceToMesh.distance[2], 2.0);
  EXPECT_DOUBLE_EQ(r.meanEuclideanDistance, 0.5);
  EXPECT_DOUBLE_EQ(r.meanSquaredDistance, 0.5); // (0 + 1) / 2, mm^2
  EXPECT_DOUBLE_EQ(r.meshToReference.mean, 0.5);
  EXPECT_DOUBLE_EQ(r.referenceToMesh.mean, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.meshToReference.max, 1.0);
  EXPECT_DOUBLE_EQ(r.referenceToMesh.max, 2.0);
  EXPECT_DOUBLE_EQ(r.averageSymmetricSurfaceDistance, (1.0 + 4.0) / 5.0);
  EXPECT_DOUBLE_EQ(r.rmsSymmetricSurfaceDistance, std::sqrt((1.0 + 4.0 + 4.0) / 5.0));
  EXPECT_DOUBLE_EQ(r.hausdorffDistance, 2.0);
  // P95 of {0, 1}: h = 0.95 -> 0.95; of {0, 2, 2}: h = 1.9 -> 2.
  EXPECT_DOUBLE_EQ(r.meshToReference.percentile, 0.95);
  EXPECT_DOUBLE_EQ(r.referenceToMesh.percentile, 2.0);
  EXPECT_DOUBLE_EQ(r.hausdorff95, 2.0);
}

TEST(Similarity, IdenticalSetsAreAtDistanceZero)
{
  const auto P = randomPoints(500, 3, 20.0);
  const SimilarityResult r = computeSimilarity(P, P);
  EXPECT_EQ(r.hausdorffDistance, 0.0);
  EXPECT_EQ(r.hausdorff95, 0.0);
  EXPECT_EQ(r.averageSymmetricSurfaceDistance, 0.0);
  EXPECT_EQ(r.rmsSymmetricSurfaceDistance, 0.0);
}

TEST(Similarity, PercentileIsLinearInterpolation)
{
  std::vector<double> v;
  for (int i = 20; i >= 1; --i)
    v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 95), 19.05); // h = 0.95 * 19 = 18.05
  EXPECT_DOUBLE_EQ(percentile(v, 100), 20.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({ 3.0, 1.0, 2.0 }, 50), 2.0);
  EXPECT_DOUBLE_EQ(percentile({ 4.0 }, 95), 4.0);
  EXPECT_THROW(percentile({}, 95), InputError);
}

TEST(Similarity, TranslatedGridGivesTheOffsetEverywhere)
{
  // A 20^3 grid of spacing 1 and its copy moved by o (|o| < 0.5): every nearest neighbour is
  // the moved copy, so every metric is |o|.
  std::vector<Vec3> M;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i)
        M.emplace_back(i, j, k);
  const Vec3 o(0.1, -0.2, 0.15);
  std::vector<Vec3> R = M;
  for (auto& p : R)
    p += o;
  const double t = o.norm();
  for (int threads : { 1, 2, 3 })
  {
    SimilarityOptions opt;
    opt.threads = threads;
    const SimilarityResult r = computeSimilarity(M, R, opt);
    EXPECT_NEAR(r.meanEuclideanDistance, t, 1e-12);
    EXPECT_NEAR(r.meanSquaredDistance, t * t, 1e-12);
    EXPECT_NEAR(r.averageSymmetricSurfaceDistance, t, 1e-12);
    EXPECT_NEAR(r.rmsSymmetricSurfaceDistance, t, 1e-12);
    EXPECT_NEAR(r.hausdorffDistance, t, 1e-12);
    EXPECT_NEAR(r.hausdorff95, t, 1e-12);
    EXPECT_NEAR(r.referenceToMesh.mean, t, 1e-12);
  }
}

TEST(Similarity, MatchesBruteForceAndIsThreadCountIndependent)
{
  const auto M = randomPoints(3000, 1, 30.0);
  const auto R = randomPoints(2500, 2, 25.0);
  const auto bMR = bruteForce(M, R);
  const auto bRM = bruteForce(R, M);
  SimilarityOptions one;
  one.threads = 1;
  SimilarityOptions two;
  two.threads = 2;
  const SimilarityResult a = computeSimilarity(M, R, one);
  const SimilarityResult b = computeSimilarity(M, R, two);
  EXPECT_EQ(a.meshToReference.distance, bMR);
  EXPECT_EQ(a.referenceToMesh.distance, bRM);
  EXPECT_EQ(b.meshToReference.distance, bMR);
  EXPECT_EQ(b.referenceToMesh.distance, bRM);
  EXPECT_EQ(a.hausdorffDistance, b.hausdorffDistance);
  EXPECT_EQ(a.hausdorff95, b.hausdorff95);
  EXPECT_EQ(a.averageSymmetricSurfaceDistance, b.averageSymmetricSurfaceDistance);
  EXPECT_EQ(a.hausdorffDistance,
    std::max(*std::max_element(bMR.begin(), bMR.end()), *std::max_element(bRM.begin(), bRM.end())));
  double sum = 0;
  for (double d : bMR)
    sum += d;
  EXPECT_NEAR(a.meanEuclideanDistance, sum / bMR.size(), 1e-12);
}

TEST(Similarity, PointToSurfaceAboveAPlaneIsAnalytic)
{
  // R: the square [0,10]^2 at z = 0. M: the square [2,8]^2 lifted to z = h.
  // M -> R: exactly h for every vertex (all project inside R).
  // R -> M: distance of (x, y, 0) to the lifted square = sqrt(dx^2 + dy^2 + h^2) with
  // dx = max(0, 2 - x, x - 8), dy likewise.
  const double h = 1.75;
  const TriMesh R = gridSheet(0, 10, 0, 10, 0, 10);
  const TriMesh M = gridSheet(2, 8, 2, 8, h, 7);
  SimilarityOptions opt;
  opt.method = DistanceMethod::PointToSurface;
  const SimilarityResult r = computeSimilarity(M, R, opt);
  for (double d : r.meshToReference.distance)
    EXPECT_NEAR(d, h, 1e-12);
  double sum = 0, sum2 = 0, mx = 0;
  for (std::size_t j = 0; j < R.points.size(); ++j)
  {
    const Vec3& p = R.points[j];
    const double dx = std::max({ 0.0, 2 - p.x(), p.x() - 8 });
    const double dy = std::max({ 0.0, 2 - p.y(), p.y() - 8 });
    const double expected = std::sqrt(dx * dx + dy * dy + h * h);
    EXPECT_NEAR(r.referenceToMesh.distance[j], expected, 1e-9) << "vertex " << j;
    sum += expected;
    sum2 += expected * expected;
    mx = std::max(mx, expected);
  }
  const double n = static_cast<double>(M.points.size() + R.points.size());
  EXPECT_NEAR(r.meanEuclideanDistance, h, 1e-12);
  EXPECT_NEAR(r.hausdorffDistance, mx, 1e-9);
  EXPECT_NEAR(r.hausdorffDistance, std::sqrt(2 * 2 + 2 * 2 + h * h), 1e-9);
  EXPECT_NEAR(r.averageSymmetricSurfaceDistance, (h * M.points.size() + sum) / n, 1e-9);
  EXPECT_NEAR(r.rmsSymmetricSurfaceDistance, std::sqrt((h * h * M.points.size() + sum2) / n), 1e-9);

  // Point-to-surface is never farther than point-to-point.
  const SimilarityResult pp = computeSimilarity(M, R);
  for (std::size_t i = 0; i < M.points.size(); ++i)
    EXPECT_LE(r.meshToReference.distance[i], pp.meshToReference.distance[i] + 1e-12);
  EXPECT_LE(r.hausdorffDistance, pp.hausdorffDistance + 1e-12);
}

TEST(Similarity, PointsAboveAPlaneAtRandomHeights)
{
  // Random points over the middle of a plane: point-to-surface distance = |z|. Enough
  // points (6561) that both threads query the CGAL tree concurrently.
  const TriMesh R = gridSheet(-10, 10, -10, 10, 0, 4);
  TriMesh M = gridSheet(-5, 5, -5, 5, 0, 80);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (auto& p : M.points)
    p.z() = u(rng);
  SimilarityOptions opt;
  opt.method = DistanceMethod::PointToSurface;
  opt.threads = 2;
  const SimilarityResult r = computeSimilarity(M, R, opt);
  for (std::size_t i = 0; i < M.points.size(); ++i)
    EXPECT_NEAR(r.meshToReference.distance[i], std::abs(M.points[i].z()), 1e-12);
  opt.threads = 1;
  const SimilarityResult one = computeSimilarity(M, R, opt);
  EXPECT_EQ(one.meshToReference.distance, r.meshToReference.distance);
  EXPECT_EQ(one.referenceToMesh.distance, r.referenceToMesh.distance);
}

TEST(Similarity, PointToSurfaceMatchesBruteForceOnACurvedSurface)
{
  // The point-to-surface queries run in Hilbert order, each started from the previous
  // query's closest point (SurfaceIndex::closest with a hint). That must not change any
  // distance: compare with CGAL's squared_distance(point, triangle) minimised over every
  // triangle, for two closed cylinders (curved, with caps) crossing each other, and for
  // random points around them.
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const TriMesh M = cylinder(0, 8.0, 40, 48, 30);
  TriMesh R = cylinder(3, 6.0, 50, 40, 25, 0.3);
  for (auto& p : R.points)
    p = Vec3(p.x(), p.z() - 25, p.y() + 20); // along y, through M
  auto brute = [](const std::vector<Vec3>& q, const TriMesh& t) {
    std::vector<K::Triangle_3> tri;
    for (const auto& f : t.triangles)
    {
      auto c = [&](int i) { return K::Point_3(t.points[i].x(), t.points[i].y(), t.points[i].z()); };
      tri.emplace_back(c(f[0]), c(f[1]), c(f[2]));
    }
    std::vector<double> d(q.size());
    for (std::size_t i = 0; i < q.size(); ++i)
    {
      const K::Point_3 p(q[i].x(), q[i].y(), q[i].z());
      double best = std::numeric_limits<double>::infinity();
      for (const auto& x : tri)
        best = std::min(best, CGAL::to_double(CGAL::squared_distance(p, x)));
      d[i] = std::sqrt(best);
    }
    return d;
  };
  SimilarityOptions opt;
  opt.method = DistanceMethod::PointToSurface;
  opt.threads = 2;
  const SimilarityResult r = computeSimilarity(M, R, opt);
  const auto bMR = brute(M.points, R), bRM = brute(R.points, M);
  ASSERT_EQ(r.meshToReference.distance.size(), bMR.size());
  for (std::size_t i = 0; i < bMR.size(); ++i)
    EXPECT_NEAR(r.meshToReference.distance[i], bMR[i], 1e-9 * (1 + bMR[i])) << "M vertex " << i;
  for (std::size_t i = 0; i < bRM.size(); ++i)
    EXPECT_NEAR(r.referenceToMesh.distance[i], bRM[i], 1e-9 * (1 + bRM[i])) << "R vertex " << i;
  opt.threads = 1;
  const SimilarityResult one = computeSimilarity(M, R, opt);
  EXPECT_EQ(one.meshToReference.distance, r.meshToReference.distance);
  EXPECT_EQ(one.referenceToMesh.distance, r.referenceToMesh.distance);

  // SurfaceIndex::closest from any hint (far, near, on another triangle) = without a hint.
  const SurfaceIndex index(R);
  const auto q = randomPoints(2000, 9, 40.0);
  const auto bq = brute(q, R);
  SurfaceIndex::Hit previous = index.closest(q[0]);
  for (std::size_t i = 0; i < q.size(); ++i)
  {
    const SurfaceIndex::Hit plain = index.closest(q[i]);
    const SurfaceIndex::Hit hinted = index.closest(q[i], previous);
    EXPECT_NEAR(plain.distance, bq[i], 1e-9 * (1 + bq[i])) << "query " << i;
    EXPECT_NEAR(hinted.distance, bq[i], 1e-9 * (1 + bq[i])) << "query " << i;
    EXPECT_NEAR((hinted.point - q[i]).norm(), hinted.distance, 1e-12);
    previous = i % 3 ? hinted : index.closest(q[(i * 7919) % q.size()]); // unrelated hints too
  }
  // The Hilbert order is a permutation.
  std::vector<std::size_t> order = spatialOrder(q);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i)
    ASSERT_EQ(order[i], i);
}

TEST(Similarity, ProgressIsMonotoneAndEndsAtOne)
{
  const auto M = randomPoints(10000, 4, 10.0);
  const auto R = randomPoints(8000, 5, 10.0);
  std::vector<double> seen;
  SimilarityOptions opt;
  opt.threads = 2;
  opt.progress = [&](double f) { seen.push_back(f); };
  computeSimilarity(M, R, opt);
  ASSERT_GE(seen.size(), 3u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(Similarity, ErrorsSayWhatIsWrong)
{
  const std::vector<Vec3> P = { { 0, 0, 0 }, { 1, 0, 0 } };
  const std::string empty = messageOf([&] { computeSimilarity(std::vector<Vec3>{}, P); });
  EXPECT_NE(empty.find("Mesh is empty"), std::string::npos) << empty;
  const std::string emptyRef = messageOf([&] { computeSimilarity(P, std::vector<Vec3>{}); });
  EXPECT_NE(emptyRef.find("Reference is empty"), std::string::npos) << emptyRef;

  std::vector<Vec3> nan = P;
  nan[1].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string nanMsg = messageOf([&] { computeSimilarity(P, nan); });
  EXPECT_NE(nanMsg.find("Reference: point 1 has a non-finite coordinate"), std::string::npos)
    << nanMsg;
  std::vector<Vec3> inf = P;
  inf[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(computeSimilarity(inf, P), InputError);

  TriMesh cloud;
  cloud.points = P;
  const TriMesh sheet = gridSheet(0, 1, 0, 1, 0, 1);
  SimilarityOptions surface;
  surface.method = DistanceMethod::PointToSurface;
  const std::string noTri = messageOf([&] { computeSimilarity(sheet, cloud, surface); });
  EXPECT_NE(noTri.find("Reference has no triangles"), std::string::npos) << noTri;
  EXPECT_NE(noTri.find("TargetDistanceMethod = 0"), std::string::npos) << noTri;
  EXPECT_THROW(computeSimilarity(cloud, sheet, surface), InputError);
  EXPECT_NO_THROW(computeSimilarity(cloud, sheet)); // point-to-point needs no triangles

  TriMesh flat = sheet; // all triangles degenerate
  for (auto& p : flat.points)
    p = Vec3(1, 1, 1);
  EXPECT_THROW(computeSimilarity(sheet, flat, surface), InputError);
  TriMesh bad = sheet;
  bad.triangles[0][2] = 99;
  EXPECT_THROW(computeSimilarity(sheet, bad, surface), InputError);

  SimilarityOptions p0;
  p0.percentile = 0;
  EXPECT_THROW(computeSimilarity(P, P, p0), InputError);
}
