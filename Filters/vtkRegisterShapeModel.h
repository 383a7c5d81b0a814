/**
 * @class vtkRegisterShapeModel
 * @brief Non-rigid registration of a reference bone to a target with a Gaussian process
 * morphable model (mm).
 *
 * Input port 0 (Reference) and 1 (Target): triangle surfaces (vtkPolyData). Optional ports 2
 * (ReferenceLandmarks) and 3 (TargetLandmarks): point sets with a string point array `Label`;
 * labels present in both become landmark terms of the fit. A multi-scale Gaussian kernel
 * (LandmarkScale * exp(-d^2/LandmarkSigma^2) + BoneScale * exp(-d^2/BoneSigma^2), per
 * coordinate) is approximated on the reference's vertices (rank Rank) and fitted to the
 * target by L-BFGS-B in coarse-to-fine stages (RegularisationWeights, IterationCounts).
 * Output: the deformed reference (same vertices, order and triangles: correspondence) with
 * the point array `ResidualDistance` (distance of each vertex to the target, mm) and field
 * data RMSDistance, MeanDistance, MaxDistance, Rank, Iterations, Evaluations, Coefficients, LowRankSeconds,
 * FittingSeconds (wall-clock times of the two steps) and,
 * with landmarks, LandmarkDistance and LandmarkLabels; Transform (16, row-major, reference
 * -> target: the pose of the fit) and Scale. With AlignRigidly the reference is first aligned
 * rigidly (with EstimateScale: with a uniform scale) to the target; with EstimatePose /
 * EstimateScale the pose (and scale) is optimised with the shape. The output is the fitted
 * instance placed on the target by that pose. Core: ligament::fitShapeModel
 * (Filters/Core/shapemodel/ShapeModelFitting.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkShapeModelAlgorithm.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkRegisterShapeModel : public vtkShapeModelAlgorithm
{
public:
  static vtkRegisterShapeModel* New();
  vtkTypeMacro(vtkRegisterShapeModel, vtkShapeModelAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // Kernel, low-rank, fitting and model-building parameters: see vtkShapeModelAlgorithm.

  /// Optimise the pose (three rotations, three translations) with the shape coefficients in
  /// every fitting stage (joint pose and shape). Default on.
  vtkSetMacro(EstimatePose, int);
  vtkGetMacro(EstimatePose, int);
  vtkBooleanMacro(EstimatePose, int);
  /// Also one uniform scale (a similarity pose; implies EstimatePose): the Gaussian kernel has
  /// no uniform scale, so without it a reference of another length than the target can only
  /// slide along the shaft. With AlignRigidly the rigid alignment estimates the scale too.
  /// Default on.
  vtkSetMacro(EstimateScale, int);
  vtkGetMacro(EstimateScale, int);
  vtkBooleanMacro(EstimateScale, int);

  /// Convenience: the Target input (port 1).
  void SetTargetConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkRegisterShapeModel();
  ~vtkRegisterShapeModel() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int EstimatePose = 1;
  int EstimateScale = 1;

private:
  vtkRegisterShapeModel(const vtkRegisterShapeModel&) = delete;
  void operator=(const vtkRegisterShapeModel&) = delete;
};
