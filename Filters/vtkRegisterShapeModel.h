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
 * with landmarks, LandmarkDistance and LandmarkLabels. With AlignRigidly the reference is
 * first aligned rigidly to the target. Core: ligament::fitShapeModel
 * (Filters/Core/ShapeModelFitting.h).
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

  /// Convenience: the Target input (port 1).
  void SetTargetConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkRegisterShapeModel();
  ~vtkRegisterShapeModel() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkRegisterShapeModel(const vtkRegisterShapeModel&) = delete;
  void operator=(const vtkRegisterShapeModel&) = delete;
};
