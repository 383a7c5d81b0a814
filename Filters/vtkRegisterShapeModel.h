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

#include <vtkPolyDataAlgorithm.h>

#include <vector>

class LIGAMENTMODELINGFILTERS_EXPORT vtkRegisterShapeModel : public vtkPolyDataAlgorithm
{
public:
  static vtkRegisterShapeModel* New();
  vtkTypeMacro(vtkRegisterShapeModel, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Variance (mm^2) of the fine, landmark-scale Gaussian kernel term. Default 4.0.
  vtkSetMacro(LandmarkScale, double);
  vtkGetMacro(LandmarkScale, double);
  /// Length scale (mm) of the fine kernel term. Default 15.0.
  vtkSetMacro(LandmarkSigma, double);
  vtkGetMacro(LandmarkSigma, double);
  /// Variance (mm^2) of the coarse, bone-scale kernel term. Default 25.0.
  vtkSetMacro(BoneScale, double);
  vtkGetMacro(BoneScale, double);
  /// Length scale (mm) of the coarse kernel term. Default 80.0.
  vtkSetMacro(BoneSigma, double);
  vtkGetMacro(BoneSigma, double);
  /// Rank of the low-rank Gaussian process approximation. Default 100.
  vtkSetMacro(Rank, int);
  vtkGetMacro(Rank, int);
  /// 0 = pivoted Cholesky, 1 = Nystrom (farthest-point subset). Default 0.
  vtkSetMacro(LowRankMethod, int);
  vtkGetMacro(LowRankMethod, int);
  /// Bound on every model coefficient (standard deviations). Default 5.0.
  vtkSetMacro(CoefficientBound, double);
  vtkGetMacro(CoefficientBound, double);
  /// Weight of the landmark term relative to the surface term. Default 1.0.
  vtkSetMacro(LandmarkWeight, double);
  vtkGetMacro(LandmarkWeight, double);
  /// Threads for the closest-point queries; 0 = all. Default 0.
  vtkSetMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  /// Rigidly align before the non-rigid registration. Default 0.
  vtkSetMacro(AlignRigidly, int);
  vtkGetMacro(AlignRigidly, int);
  /// Regularisation weights of the coarse-to-fine fitting stages (default 0.1 0.01 1e-4 1e-6).
  void AddRegularisationWeight(double w);
  void RemoveAllRegularisationWeights();
  int GetNumberOfRegularisationWeights() const { return static_cast<int>(this->RegularisationWeights.size()); }
  double GetRegularisationWeight(int i) const { return this->RegularisationWeights.at(static_cast<std::size_t>(i)); }
  /// L-BFGS-B iterations of the stages (default 20 30 40 50), as many as weights.
  void AddIterationCount(int n);
  void RemoveAllIterationCounts();
  int GetNumberOfIterationCounts() const { return static_cast<int>(this->IterationCounts.size()); }
  int GetIterationCount(int i) const { return this->IterationCounts.at(static_cast<std::size_t>(i)); }

  /// Convenience: the Target input (port 1).
  void SetTargetConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkRegisterShapeModel();
  ~vtkRegisterShapeModel() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double LandmarkScale = 4.0;
  double LandmarkSigma = 15.0;
  double BoneScale = 25.0;
  double BoneSigma = 80.0;
  int Rank = 100;
  int LowRankMethod = 0;
  double CoefficientBound = 5.0;
  double LandmarkWeight = 1.0;
  int NumberOfThreads = 0;
  int AlignRigidly = 0;
  std::vector<double> RegularisationWeights = { 1e-1, 1e-2, 1e-4, 1e-6 };
  std::vector<int> IterationCounts = { 20, 30, 40, 50 };

private:
  vtkRegisterShapeModel(const vtkRegisterShapeModel&) = delete;
  void operator=(const vtkRegisterShapeModel&) = delete;
};
