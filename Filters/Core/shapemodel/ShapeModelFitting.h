// Non-rigid registration: fit a ShapeModel (GP or PCA) to a target surface (Scalismo's
// model fitting). Minimises over the model coefficients alpha
//
//   f(alpha) = 1/N sum_i |x_i(alpha) - c_i(alpha)|^2                       (surface term)
//            + w / L sum_l |x_{p_l}(alpha) - y_l|^2                        (landmark term)
//            + eta * |alpha|^2                                             (prior)
//
// where x(alpha) = mean + basis diag(sqrt(variance)) alpha, c_i the closest point of x_i on
// the target surface (CGAL AABB tree, SpatialSearch.h SurfaceIndex, multi-threaded, each query started
// from the vertex's previous closest point), p_l -> y_l the landmark pairs. L-BFGS-B
// (LBFGS++) with |alpha_j| <= bound, in coarse-to-fine stages of decreasing eta. Units: mm.
#pragma once

#include "GaussianProcess.h"
#include "Mesh.h"
#include "ShapeModel.h"

#include <Eigen/Core>

#include <vector>

namespace ligament
{

class SurfaceIndex;

struct FittingOptions
{
  /// Regularisation weights eta of the stages (Scalismo tutorial: 1e-1, 1e-2, 1e-4, 1e-6).
  std::vector<double> regularisation = { 1e-1, 1e-2, 1e-4, 1e-6 };
  /// L-BFGS-B iterations per stage (same length as regularisation).
  std::vector<int> iterations = { 20, 30, 40, 50 };
  /// Bound on every coefficient (in standard deviations): |alpha_j| <= bound.
  double coefficientBound = 5.0;
  /// Optional landmark pairs: model point id -> target position (mm).
  std::vector<PointObservation> landmarks;
  /// Weight w of the landmark term relative to the surface term (both mean squared mm).
  double landmarkWeight = 1.0;
  /// Starting coefficients (empty = zero = the model mean).
  Eigen::VectorXd initialCoefficients;
  /// Model frame -> target frame (4x4; linear part s x orthogonal, det +-s^3: rigid, possibly
  /// mirrored, with a uniform scale s > 0). The model and the landmark positions above are
  /// compared in the target's frame.
  Eigen::Matrix4d initialPose = Eigen::Matrix4d::Identity();
  /// Optimise the rigid pose (3 rotations, 3 translations) together with the coefficients.
  bool estimatePose = false;
  /// Also optimise one uniform scale of the pose (a similarity: 7 pose parameters, the log
  /// of the scale the seventh; implies estimatePose). For a model without a length mode (a
  /// Gaussian process on one reference bone) fitted to bones of another length.
  bool estimateScale = false;
  /// With estimateScale: the scale stays within [1/maximumScaleChange, maximumScaleChange]
  /// times the initial pose's scale (> 1).
  double maximumScaleChange = 1.5;
  int threads = 0;     ///< closest-point threads; 0 = all hardware threads
  ProgressFn progress; ///< called from the calling thread only
};

struct FittingResult
{
  Eigen::VectorXd coefficients; ///< rank() values (standard deviations)
  TriMesh fitted;               ///< the model instance (model frame): reference triangles and vertex order
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity(); ///< model -> target at the end
  double scale = 1.0; ///< uniform scale of the pose (cube root of |det| of its linear part)
  std::vector<double> residual; ///< per fitted vertex: distance of pose * fitted to the target surface (mm)
  double meanDistance = 0;
  double rmsDistance = 0;
  double maxDistance = 0;
  std::vector<double> landmarkDistance; ///< per landmark pair: |x_p - y| after fitting (mm)
  int iterations = 0;   ///< L-BFGS-B iterations over all stages
  int evaluations = 0;  ///< objective evaluations (closest-point passes)
  double objective = 0; ///< final value of f at the last stage
};

/// Throws InputError for an invalid model or target, stage lists of different lengths or
/// empty, non-positive iteration counts, negative regularisation, a bound <= 0, landmark ids
/// outside the model or non-finite landmark positions, an initial pose that is not rigid.
FittingResult fitShapeModel(
  const ShapeModel& model, const TriMesh& target, const FittingOptions& options = {});

/// Same, with a prebuilt index of the target (reuse when fitting several models to it).
FittingResult fitShapeModel(
  const ShapeModel& model, const SurfaceIndex& target, const FittingOptions& options);

} // namespace ligament
