/**
 * @class vtkTransferLandmarks
 * @brief Transfers the landmarks of a shape model to a patient bone (mm), with their
 * posterior uncertainty.
 *
 * Input port 0 (Model): a PCA / GP model as a mesh (mean points, 3-component point arrays
 * Mode0.. = basis column * sqrt(variance), field data Variance and the model landmarks
 * LandmarkLabels / LandmarkPointIds, optionally LandmarkPositions), as made by
 * BuildShapeModel or read by ShapeModelReader; or a plain reference surface, on which a
 * Gaussian process model is built with the kernel properties (then ModelLandmarks is
 * required). Port 1 (Bone): the patient bone surface. Optional port 2 (ModelLandmarks):
 * labelled points (string point array Label) on the model's mean, attached to the nearest
 * mean vertex; they replace the model's own landmarks.
 *
 * Steps (ligament::transferLandmarks, Filters/Core/shapemodel/LandmarkTransfer.h): rigid alignment of
 * the model mean to the bone (alignRigid; Mirror 0 off, 1 on, 2 automatic), coarse-to-fine
 * model fitting (fitShapeModel), each fitted landmark to the nearest bone vertex.
 * Output 0: labelled points (vertex cells) with point arrays Label, BoneVertexId,
 * ModelPointId, DistanceToFit, FittedPosition, Covariance (9 components, row-major, mm^2),
 * StandardDeviation (sqrt(trace/3), mm), LargestStandardDeviation (mm); field data
 * RMSDistance, RigidRMSDistance, Transform (16, row-major, model -> bone), Mirrored,
 * NoiseStandardDeviation, PoseRefinements, Coefficients, Scale, ScaleEstimation. Output 1: the fitted model in the bone's frame.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkShapeModelAlgorithm.h"

#ifndef __VTK_WRAP__
#include "LandmarkTransfer.h"
#endif

class LIGAMENTMODELINGFILTERS_EXPORT vtkTransferLandmarks : public vtkShapeModelAlgorithm
{
public:
  static vtkTransferLandmarks* New();
  vtkTypeMacro(vtkTransferLandmarks, vtkShapeModelAlgorithm);

  /// 0 off, 1 mirror the model first (left <-> right), 2 try both. Default 0.
  vtkLigamentOptionClampMacro(Mirror, int, TransferOptions.rigid.mirror, 0, 2);
  /// Standard deviation (mm) of the surface observations in the posterior; <= 0 (default):
  /// the RMS fit distance, at least 0.05 mm.
  vtkLigamentOptionMacro(ObservationNoise, double, TransferOptions.observationNoise);
  /// How the pose is estimated after the rigid alignment of the mean: 0 joint (the six rigid
  /// parameters optimised with the shape coefficients), 1 alternating (refits at a fixed pose
  /// and rigid re-alignments, at most MaximumPoseRefinements; default), 2 off (the mean's
  /// rigid pose). Defaults: ligament::LandmarkTransferOptions.
  vtkLigamentOptionClampMacro(PoseEstimation, int, TransferOptions.poseEstimation, 0, 2);
  /// Alternating pose estimation only: at most this many rigid re-alignments of the fitted
  /// model, each followed by a refit. Default 10; 0 = align the mean only.
  vtkLigamentOptionClampMacro(MaximumPoseRefinements, int, TransferOptions.poseRefinements, 0, 100);
  /// One uniform scale estimated with the pose (similarity model -> bone): 0 off, 1 on,
  /// 2 automatic (default): on when the Model is a plain reference surface (the Gaussian
  /// process built on it has no length variation), off for a shape model (a PCA model of
  /// bones of different lengths has its length modes). Field data Scale, ScaleEstimation.
  vtkLigamentOptionClampMacro(EstimateScale, int, EstimateScale, 0, 2);

protected:
  vtkTransferLandmarks();
  ~vtkTransferLandmarks() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

#ifndef __VTK_WRAP__
  /// The transfer properties (defaults: the core's); the rest is set per run.
  ligament::LandmarkTransferOptions TransferOptions;
#endif
  int EstimateScale = 2;

private:
  vtkTransferLandmarks(const vtkTransferLandmarks&) = delete;
  void operator=(const vtkTransferLandmarks&) = delete;
};
