#include "Similarity.h"

#include "Parallel.h"

#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace ligament
{

namespace
{
const char* const kMeshName = "MeshSimilarity input Mesh";
const char* const kReferenceName = "MeshSimilarity input Reference";

/// `progress` with [0, 1] mapped onto [from, to] (empty if progress is empty).
ProgressFn mappedProgress(const ProgressFn& progress, double from, double to)
{
  if (!progress)
  {
    return {};
  }
  return [progress, from, to](double f) { progress(from + (to - from) * f); };
}

/// fn(i) for i in [0, n) on `threads` threads, progress mapped onto [from, to].
template <class Fn>
void parallelFor(std::size_t n, int threads, const ProgressFn& progress, double from,
  double to, const Fn& fn)
{
  detail::parallelChunks(
    n, threads, 1024,
    [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i)
      {
        fn(i);
      }
    },
    mappedProgress(progress, from, to));
}

/// Builds a(), then b(), concurrently when threads > 1 (exceptions rethrown in order a, b).
template <class A, class B>
void buildBoth(int threads, const A& a, const B& b)
{
  if (threads < 2)
  {
    a();
    b();
    return;
  }
  std::exception_ptr errorB;
  std::thread tb([&]() {
    try
    {
      b();
    }
    catch (...)
    {
      errorB = std::current_exception();
    }
  });
  std::exception_ptr errorA;
  try
  {
    a();
  }
  catch (...)
  {
    errorA = std::current_exception();
  }
  tb.join();
  if (errorA)
  {
    std::rethrow_exception(errorA);
  }
  if (errorB)
  {
    std::rethrow_exception(errorB);
  }
}

void requireNonEmpty(const std::vector<Vec3>& points, const char* what)
{
  if (points.empty())
  {
    throw InputError(std::string(what) +
      " is empty (0 points): connect a mesh or point set with at least one point to it");
  }
}

void requireTriangles(const TriMesh& m, const char* what)
{
  if (m.triangles.empty())
  {
    throw InputError(std::string(what) + " has no triangles (" +
      std::to_string(m.points.size()) +
      " points, no surface cells): point-to-surface distance (TargetDistanceMethod = 1) "
      "needs a triangle surface on both inputs; use point-to-point distance "
      "(TargetDistanceMethod = 0) or connect a surface (for a volume mesh, Extract Surface "
      "first)");
  }
  requireTriangleIndices(m, what);
}

void summarise(DirectedDistances& d, double p)
{
  const std::vector<double>& v = d.distance;
  double sum = 0, sum2 = 0, mx = 0;
  for (double x : v)
  {
    sum += x;
    sum2 += x * x;
    mx = std::max(mx, x);
  }
  const double n = static_cast<double>(v.size());
  d.sum = sum;
  d.sumOfSquares = sum2;
  d.mean = sum / n;
  d.rms = std::sqrt(sum2 / n);
  d.max = mx;
  d.percentile = percentile(v, p);
}

SimilarityResult combine(DirectedDistances mr, DirectedDistances rm, double p)
{
  summarise(mr, p);
  summarise(rm, p);
  SimilarityResult r;
  const double n = static_cast<double>(mr.distance.size() + rm.distance.size());
  r.meanEuclideanDistance = mr.mean;
  r.meanSquaredDistance = mr.distance.empty() ? 0.0 : mr.sumOfSquares / static_cast<double>(mr.distance.size());
  r.averageSymmetricSurfaceDistance = (mr.sum + rm.sum) / n;
  r.rmsSymmetricSurfaceDistance = std::sqrt((mr.sumOfSquares + rm.sumOfSquares) / n);
  r.hausdorffDistance = std::max(mr.max, rm.max);
  r.hausdorff95 = std::max(mr.percentile, rm.percentile);
  r.meshToReference = std::move(mr);
  r.referenceToMesh = std::move(rm);
  return r;
}

void checkOptions(const SimilarityOptions& o)
{
  if (!(o.percentile > 0 && o.percentile <= 100))
  {
    std::ostringstream os;
    os << "MeshSimilarity: the percentile for Hausdorff95 is " << o.percentile
       << "; it must be in (0, 100] (95 for the usual HD95)";
    throw InputError(os.str());
  }
}

/// Directed point-to-point distances of `query` to the points indexed by `index`.
std::vector<double> pointToPoint(const std::vector<Vec3>& query, const std::vector<Vec3>& target,
  const PointIndex& index, int threads, const ProgressFn& progress, double from, double to)
{
  std::vector<double> d(query.size());
  parallelFor(query.size(), threads, progress, from, to, [&](std::size_t i) {
    const Vec3& q = query[i];
    const Vec3& c = target[static_cast<std::size_t>(index.nearest(q).first)];
    // Same expression as vtkHausdorffDistancePointSetFilter, so the numbers are identical.
    const double dx = q[0] - c[0], dy = q[1] - c[1], dz = q[2] - c[2];
    d[i] = std::sqrt(dx * dx + dy * dy + dz * dz);
  });
  return d;
}

/// Directed point-to-surface distances. The queries run in Hilbert-curve order and each one
/// starts the AABB-tree search from the previous query's closest point (as CGAL's own
/// approximate_Hausdorff_distance does): the distances are those of independent queries (up
/// to ties between triangles at the same distance), at a fraction of the tree traversal.
std::vector<double> pointToSurface(const std::vector<Vec3>& query, const SurfaceIndex& index,
  int threads, const ProgressFn& progress, double from, double to)
{
  std::vector<double> d(query.size());
  const std::vector<std::size_t> order = spatialOrder(query);
  detail::parallelChunks(
    query.size(), threads, 1024,
    [&](std::size_t lo, std::size_t hi) {
      SurfaceIndex::Hit previous = index.closest(query[order[lo]]);
      d[order[lo]] = previous.distance;
      for (std::size_t k = lo + 1; k < hi; ++k)
      {
        const std::size_t i = order[k];
        previous = index.closest(query[i], previous);
        d[i] = previous.distance;
      }
    },
    mappedProgress(progress, from, to));
  return d;
}

} // namespace

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
  {
    throw InputError("percentile of an empty set of distances");
  }
  if (!(p >= 0 && p <= 100))
  {
    throw InputError("percentile: p = " + std::to_string(p) + " is outside [0, 100]");
  }
  const double h = (p / 100.0) * static_cast<double>(v.size() - 1);
  const std::size_t lo = std::min(static_cast<std::size_t>(std::floor(h)), v.size() - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(lo), v.end());
  const double a = v[lo];
  const double t = h - static_cast<double>(lo);
  if (lo + 1 >= v.size() || t <= 0)
  {
    return a;
  }
  const double b = *std::min_element(v.begin() + static_cast<long>(lo) + 1, v.end());
  return a + t * (b - a);
}

SimilarityResult computeSimilarity(const std::vector<Vec3>& mesh,
  const std::vector<Vec3>& reference, const SimilarityOptions& options)
{
  if (options.method != DistanceMethod::PointToPoint)
  {
    throw InputError("MeshSimilarity: point-to-surface distance needs triangle surfaces; "
                     "pass TriMesh inputs or use point-to-point distance");
  }
  checkOptions(options);
  requireNonEmpty(mesh, kMeshName);
  requireNonEmpty(reference, kReferenceName);
  requireFinitePoints(mesh, kMeshName);
  requireFinitePoints(reference, kReferenceName);
  const int threads = detail::threadCount(options.threads);
  if (options.progress)
  {
    options.progress(0.0);
  }

  std::unique_ptr<PointIndex> meshIndex, referenceIndex;
  buildBoth(
    threads, [&]() { referenceIndex = std::make_unique<PointIndex>(reference); },
    [&]() { meshIndex = std::make_unique<PointIndex>(mesh); });
  const double total = static_cast<double>(mesh.size() + reference.size());
  const double split = 0.05 + 0.9 * static_cast<double>(mesh.size()) / total;
  DirectedDistances mr, rm;
  mr.distance =
    pointToPoint(mesh, reference, *referenceIndex, threads, options.progress, 0.05, split);
  rm.distance = pointToPoint(reference, mesh, *meshIndex, threads, options.progress, split, 0.95);
  SimilarityResult r = combine(std::move(mr), std::move(rm), options.percentile);
  if (options.progress)
  {
    options.progress(1.0);
  }
  return r;
}

SimilarityResult computeSimilarity(
  const TriMesh& mesh, const TriMesh& reference, const SimilarityOptions& options)
{
  if (options.method == DistanceMethod::PointToPoint)
  {
    SimilarityOptions o = options;
    return computeSimilarity(mesh.points, reference.points, o);
  }
  if (options.method != DistanceMethod::PointToSurface)
  {
    throw InputError("MeshSimilarity: unknown distance method " +
      std::to_string(static_cast<int>(options.method)) +
      "; use 0 (point-to-point) or 1 (point-to-surface)");
  }
  checkOptions(options);
  requireNonEmpty(mesh.points, kMeshName);
  requireNonEmpty(reference.points, kReferenceName);
  requireFinitePoints(mesh.points, kMeshName);
  requireFinitePoints(reference.points, kReferenceName);
  requireTriangles(mesh, kMeshName);
  requireTriangles(reference, kReferenceName);
  const int threads = detail::threadCount(options.threads);
  if (options.progress)
  {
    options.progress(0.0);
  }

  auto buildSurface = [](const TriMesh& m, const char* what) {
    try
    {
      return std::make_unique<SurfaceIndex>(m);
    }
    catch (const InputError&)
    {
      throw InputError(std::string(what) +
        ": all its triangles are degenerate (zero area), so there is no surface to measure "
        "the distance to; use point-to-point distance (TargetDistanceMethod = 0) or fix "
        "the mesh");
    }
  };
  std::unique_ptr<SurfaceIndex> meshIndex, referenceIndex;
  buildBoth(
    threads, [&]() { referenceIndex = buildSurface(reference, kReferenceName); },
    [&]() { meshIndex = buildSurface(mesh, kMeshName); });
  const double total = static_cast<double>(mesh.points.size() + reference.points.size());
  const double split = 0.1 + 0.85 * static_cast<double>(mesh.points.size()) / total;
  DirectedDistances mr, rm;
  mr.distance = pointToSurface(mesh.points, *referenceIndex, threads, options.progress, 0.1, split);
  rm.distance = pointToSurface(reference.points, *meshIndex, threads, options.progress, split, 0.95);
  SimilarityResult r = combine(std::move(mr), std::move(rm), options.percentile);
  if (options.progress)
  {
    options.progress(1.0);
  }
  return r;
}

} // namespace ligament
