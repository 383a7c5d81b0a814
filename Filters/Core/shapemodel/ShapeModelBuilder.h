// Statistical shape model building: PCA of meshes in correspondence, and the whole pipeline
// from training meshes without correspondence (rigid alignment to a reference, Gaussian
// process registration of the reference to every shape, PCA), plus leave-one-out
// cross-validation. Units: mm.
#pragma once

#include "GaussianProcess.h"
#include "ProcessGroup.h"
#include "RigidAlignment.h"
#include "ShapeAlignment.h"
#include "ShapeModel.h"
#include "ShapeModelFitting.h"

#include <string>
#include <utility>
#include <vector>

namespace ligament
{

/// Labelled landmarks of one shape: (label, position in mm).
using LandmarkSet = std::vector<std::pair<std::string, Vec3>>;

/// The mixed-units rule (kMaxUnitsRatio, mesh/RigidAlignment.h) on a training collection:
/// throws InputError when the largest extents (mm) of `shapes` differ by more than that
/// factor: "<what>: mixed units: shape i is X mm in its largest extent and shape j Y mm (more
/// than 8x apart); scale them all to millimetres" (i the smallest, j the largest shape).
void requireComparableExtents(const std::vector<TriMesh>& shapes, const std::string& what);

struct PcaOptions
{
  /// Isotropic noise variance (mm^2) of the model (probabilistic PCA, as Statismo's
  /// PCAModelBuilder): subtracted from the sample variances and stored in the model.
  double noiseVariance = 0.0;
  /// At most this many modes (0 = all with positive variance, at most N - 1).
  int maxModes = 0;
  /// The mesh whose triangles and points become the model's reference (its landmarks refer
  /// to its vertices).
  int referenceIndex = 0;
  /// Landmarks of the reference mesh, carried into the model as point ids (the nearest
  /// reference vertex of each position).
  LandmarkSet referenceLandmarks;
};

/// PCA model of N >= 2 meshes in correspondence (same vertex count and order): mean, an
/// orthonormal basis from the SVD of the N x 3N centred data matrix, variances
/// s_i^2 / (N - 1) - noiseVariance (modes with variance <= 1e-12 of the largest dropped).
/// Throws InputError with fewer than 2 meshes, different vertex counts, identical meshes,
/// negative noise or a reference index out of range.
ShapeModel buildPcaModel(const std::vector<TriMesh>& meshes, const PcaOptions& options = {});

struct ModelBuildingOptions
{
  /// Index of the reference shape (its topology becomes the model's); -1 = the first.
  int referenceIndex = 0;
  /// Rigidly align every shape to the reference before registration.
  bool alignRigidly = true;
  /// With >= 3 landmarks: refine their least-squares (Kabsch) fit by landmark-weighted ICP
  /// on the surfaces (true, default), so that the rotation about the line of nearly
  /// collinear landmarks (crest landmarks along the shaft) is set by the bone shape; false:
  /// the landmark fit alone (the behaviour before).
  bool surfaceAlignment = true;
  /// Weight of the landmarks' mean squared distance against the surfaces' mean squared
  /// point-to-plane distance in that ICP (> 0).
  double alignmentLandmarkWeight = 1.0;
  MultiScaleKernelParameters kernel;
  /// Low-rank GP approximation (rank, method, tolerance); progress/threads are set here.
  LowRankOptions lowRank;
  /// Registration schedule and bound; landmarks and progress are filled in per shape.
  FittingOptions fitting;
  /// Noise variance of the final PCA model (mm^2).
  double noiseVariance = 0.0;
  /// Modes kept in the PCA model (0 = all).
  int maxModes = 0;
  int threads = 0;
  ProgressFn progress;
  /// Optional cooperating processes (MPI ranks; every one calls buildShapeModel with the same
  /// shapes and options): process 0 computes the low-rank GP and sends it to the others,
  /// shape s is registered by process s % size, and every process receives all registrations,
  /// so that each ends with the same model as one process alone would. Null: all here.
  ProcessGroup* processes = nullptr;
};

struct ModelBuildingResult
{
  ShapeModel model;   ///< the PCA model (reference = the reference shape, mean = mean shape)
  ShapeModel gpModel; ///< the low-rank GP model used for registration
  int referenceIndex = 0;
  std::vector<RigidMotion> motions;       ///< shape i -> reference frame
  std::vector<TriMesh> aligned;           ///< shape i after its rigid motion
  std::vector<LandmarkSet> alignedLandmarks;
  std::vector<TriMesh> registered;        ///< the reference registered to shape i (correspondence)
  std::vector<double> registrationMeanDistance; ///< mean distance to shape i's surface (mm)
  std::vector<double> registrationRmsDistance;
  std::vector<int> registeredBy; ///< process that registered shape i (0 without processes)
};

/// The pipeline: reference = shapes[referenceIndex]; rigid alignment of every shape to it
/// (the landmarks' Kabsch fit when >= 3 are given, else principal axes + ICP); the
/// multi-scale GP on the reference, low-rank approximated; fitting it to every shape (landmark terms when landmarks are
/// given); PCA of the registered meshes. `landmarks` is empty or has one set per shape, each
/// with every label of the reference set. Throws InputError for < 2 shapes, mixed units
/// (requireComparableExtents), bad kernel parameters, impossible ranks, landmark sets missing
/// or missing labels.
ModelBuildingResult buildShapeModel(const std::vector<TriMesh>& shapes,
  const std::vector<LandmarkSet>& landmarks, const ModelBuildingOptions& options = {});

struct CrossValidationRow
{
  int shape = 0;
  double meanDistance = 0; ///< fitted left-out model instance to the left-out surface (mm)
  double rmsDistance = 0;
  double maxDistance = 0;
  std::vector<double> landmarkError; ///< per label: |fitted model landmark - labelled| (mm)
};

struct CrossValidationResult
{
  std::vector<std::string> landmarkLabels;
  std::vector<CrossValidationRow> rows;
};

/// Leave-one-out: the pipeline once (alignment and registration of all shapes), then for each
/// shape i a PCA model of the other registered shapes, fitted to shape i's surface (no
/// landmark terms), with its surface error and the error of every model landmark. Needs >= 3
/// shapes.
CrossValidationResult crossValidateShapeModel(const std::vector<TriMesh>& shapes,
  const std::vector<LandmarkSet>& landmarks, const ModelBuildingOptions& options = {});

} // namespace ligament
