// Similarity of two point sets / surfaces: per-vertex distances and the usual summary
// metrics (mean Euclidean distance, ASSD, RMS symmetric distance, Hausdorff, Hausdorff95).
// Units: those of the inputs (millimetres in LigamentModeling).
//
// Definitions (M = mesh, R = reference, d(p, X) = distance of p to X, see DistanceMethod):
//   dMR[i] = d(M_i, R) for every vertex of M,  dRM[j] = d(R_j, M) for every vertex of R
//   MeanEuclideanDistance            = mean(dMR)                      (directed, M -> R)
//   MeanSquaredDistance              = mean(dMR^2)  (mm^2)            (directed, M -> R)
//   AverageSymmetricSurfaceDistance  = (sum dMR + sum dRM) / (|M| + |R|)          (pooled)
//   RMSSymmetricSurfaceDistance      = sqrt((sum dMR^2 + sum dRM^2) / (|M| + |R|)) (pooled)
//   HausdorffDistance                = max(max dMR, max dRM)
//   Hausdorff95                      = max(P95(dMR), P95(dRM))
// where P95 is the 95th percentile with linear interpolation between order statistics
// (the default of numpy.percentile, "type 7"): with the n values sorted v[0] <= ... <=
// v[n-1], h = 0.95 (n - 1), P95 = v[floor h] + (h - floor h) (v[floor h + 1] - v[floor h]).
#pragma once

#include "Mesh.h"

#include <vector>

namespace ligament
{

/// How the distance of a vertex to the other data set is measured.
enum class DistanceMethod
{
  /// Distance to the nearest vertex of the other set (as vtkHausdorffDistancePointSetFilter's
  /// POINT_TO_POINT, and as in the method's evaluation).
  PointToPoint = 0,
  /// Distance to the closest point on the other set's triangles (needs triangles on both).
  PointToSurface = 1
};

struct SimilarityOptions
{
  DistanceMethod method = DistanceMethod::PointToPoint;
  /// Worker threads for the queries; 0 = std::thread::hardware_concurrency().
  int threads = 0;
  /// Percentile used for Hausdorff95, in (0, 100].
  double percentile = 95.0;
  /// Called from the calling thread only, with a fraction in [0, 1].
  ProgressFn progress;
};

/// Distances of the vertices of one set to the other set, and their statistics.
struct DirectedDistances
{
  std::vector<double> distance; ///< one per query vertex
  double mean = 0;
  double max = 0;
  double rms = 0;
  double percentile = 0; ///< SimilarityOptions::percentile-th percentile (linear interpolation)
  double sum = 0;
  double sumOfSquares = 0;
};

struct SimilarityResult
{
  DirectedDistances meshToReference; ///< per vertex of M: distance to R
  DirectedDistances referenceToMesh; ///< per vertex of R: distance to M
  double meanEuclideanDistance = 0;  ///< = meshToReference.mean
  double meanSquaredDistance = 0;    ///< = mean of meshToReference.distance^2 (mm^2)
  double averageSymmetricSurfaceDistance = 0;
  double rmsSymmetricSurfaceDistance = 0;
  double hausdorffDistance = 0;
  double hausdorff95 = 0;
};

/// Similarity of M and R. In PointToPoint mode only the points are used (triangles may be
/// empty); PointToSurface needs at least one non-degenerate triangle on both.
/// Throws InputError for empty inputs, non-finite coordinates, out-of-range triangle indices,
/// point-to-surface without triangles, or a percentile outside (0, 100].
SimilarityResult computeSimilarity(
  const TriMesh& mesh, const TriMesh& reference, const SimilarityOptions& options = {});

/// Point-set overload (always point-to-point; options.method must be PointToPoint).
SimilarityResult computeSimilarity(const std::vector<Vec3>& mesh,
  const std::vector<Vec3>& reference, const SimilarityOptions& options = {});

/// The p-th percentile (p in [0, 100]) of `values` with linear interpolation between order
/// statistics (numpy.percentile's default). Throws InputError when `values` is empty.
double percentile(std::vector<double> values, double p);

} // namespace ligament
