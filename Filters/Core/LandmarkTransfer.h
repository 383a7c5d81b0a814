// Landmark transfer: a shape model with landmarks (PCA or Gaussian process model) is aligned
// rigidly to a patient bone (alignRigid, optionally mirrored), fitted to it (fitShapeModel,
// coarse to fine), and every model landmark is moved to the patient vertex closest to its
// fitted position. Each transferred landmark carries the posterior covariance of the model
// point given the fit (docs/TransferLandmarks.md):
//
//   C_alpha = (I + J^T J / s2)^-1,   J rows = n_i^T Q_i (point-to-plane, one per fitted vertex)
//   Sigma_l = A Q_l C_alpha Q_l^T A^T
//
// with Q_i the 3 rows of basis * diag(sqrt(variance)) of vertex i, n_i the unit normal of the
// fitted surface at i, s2 the observation noise variance and A the linear part of the rigid
// transform (model -> patient). It is the Gauss-Newton (Laplace) posterior of the fitting
// objective read as a negative log posterior. Units: mm.
#pragma once

#include "Mesh.h"
#include "RigidAlignment.h"
#include "ShapeModel.h"
#include "ShapeModelFitting.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ligament
{

using Mat3d = Eigen::Matrix3d;

/// How the pose of the model is estimated after the rigid alignment of its mean.
enum class PoseEstimation
{
  /// Pose and shape together: the six rigid parameters are optimised with the coefficients
  /// in every fitting stage (FittingOptions::estimatePose).
  Joint = 0,
  /// Alternating: fit the shape at a fixed pose, re-align the fitted instance rigidly (ICP),
  /// refit from the last coefficients; at most poseRefinements rounds. Default: on real pairs
  /// an atlas has not seen, the joint fit can slide a model along a featureless shaft
  /// (py.test_atlas_leave_source_out).
  Alternating = 1,
  /// The pose of the rigid alignment of the mean, kept fixed.
  Off = 2
};

struct LandmarkTransferOptions
{
  /// Rigid alignment of the model mean (moving) to the patient (fixed). Landmark inputs of
  /// the rigid options are not used.
  RigidAlignmentOptions rigid;
  /// false: no rigid step (the model and the bone are already in one frame; no mirror).
  bool alignRigidly = true;
  /// Non-rigid fitting of the model to the patient (its initialPose and estimatePose are set
  /// here from the rigid alignment and poseEstimation).
  FittingOptions fitting;
  PoseEstimation poseEstimation = PoseEstimation::Alternating;
  /// Estimate one uniform scale with the pose (a similarity transform model -> patient): the
  /// rigid alignment of the mean with scaling (RigidAlign's symmetric ICP), then the scale
  /// as a seventh pose parameter of the joint fit (or in every re-alignment of Alternating).
  /// For a model with no length variation (a Gaussian process on one reference bone) and a
  /// patient bone of another length: the Gaussian kernel has no uniform scale, so the fit
  /// could only slide along the shaft. Off (default) for PCA models, which have length modes.
  bool estimateScale = false;
  /// Alternating only: at most this many pose refinements: after each fit, the fitted instance is aligned
  /// rigidly to the patient again (ICP from the current pose) and the model refitted from the
  /// last coefficients, so that pose and shape are estimated together (the rigid alignment
  /// of the mean alone is biased by the patient's shape). Stops early when the pose changes
  /// by less than poseTolerance. >= 0.
  int poseRefinements = 10;
  /// mm (translation, and rotation angle times the model's extent).
  double poseTolerance = 0.01;
  /// Standard deviation (mm) of the surface observations in the posterior; <= 0: the RMS fit
  /// distance, at least minimumNoise.
  double observationNoise = 0.0;
  double minimumNoise = 0.05;
  ProgressFn progress;
};

struct TransferredLandmark
{
  std::string label;
  int modelPointId = -1;
  int boneVertexId = -1;           ///< patient vertex the landmark was moved to
  Vec3 position = Vec3::Zero();    ///< that vertex (patient frame)
  Vec3 fitted = Vec3::Zero();      ///< the fitted model landmark (patient frame)
  double distanceToFit = 0;        ///< |position - fitted| (mm)
  Mat3d covariance = Mat3d::Zero(); ///< posterior covariance of the fitted landmark (mm^2)
  double standardDeviation = 0;    ///< sqrt(trace(covariance) / 3) (mm)
  double largestStandardDeviation = 0; ///< sqrt(largest eigenvalue of covariance) (mm)
};

struct LandmarkTransferResult
{
  std::vector<TransferredLandmark> landmarks;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity(); ///< model -> patient
  double scale = 1.0; ///< uniform scale of the transform (1 unless estimateScale)
  bool mirrored = false;
  double rigidRmsDistance = 0;
  double rmsDistance = 0;          ///< RMS distance of the fitted model to the patient (mm)
  double noiseStandardDeviation = 0; ///< s used in the posterior (mm)
  TriMesh fitted;                  ///< fitted model instance in the patient frame
  Eigen::VectorXd coefficients;
  int poseRefinements = 0;          ///< refinements done (Alternating)
  int fittingIterations = 0;        ///< L-BFGS-B iterations over all fits
  int fittingEvaluations = 0;       ///< objective evaluations (closest-point passes) over all fits
  double rigidSeconds = 0;          ///< wall time of the rigid alignment of the mean
  double fittingSeconds = 0;        ///< wall time of the fitting (and alternating re-alignments)
  std::vector<std::string> warnings;
};

/// Throws InputError for an invalid model, a model without landmarks or with a landmark not
/// attached to a vertex, an invalid patient bone (empty, non-finite, metre-scaled).
LandmarkTransferResult transferLandmarks(
  const ShapeModel& model, const TriMesh& patient, const LandmarkTransferOptions& options = {});

/// Posterior covariance of the coefficients given observations of the model points
/// `pointIds`: along `normals` (point-to-plane, one scalar per point) when normals are given,
/// else all three coordinates; noise variance s2 > 0. (I + J^T J / s2)^-1, k x k.
Eigen::MatrixXd coefficientPosteriorCovariance(const ShapeModel& model,
  const std::vector<int>& pointIds, const std::vector<Vec3>& normals, double noiseVariance);

/// Covariance (3x3, mm^2, model frame) of model point `pointId` under a coefficient
/// covariance: Q_p C Q_p^T.
Mat3d pointCovariance(const ShapeModel& model, const Eigen::MatrixXd& coefficientCovariance, int pointId);

} // namespace ligament
