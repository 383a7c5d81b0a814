/**
 * @class vtkBuildShapeModel
 * @brief Statistical shape model (PCA) of a collection of bone surfaces, via Gaussian process
 * registration of a reference to every shape (mm).
 *
 * Input port 0 (Shapes): a collection (vtkMultiBlockDataSet or
 * vtkPartitionedDataSetCollection) of triangle surfaces, one leaf per shape. Optional port 1
 * (Landmarks): a collection with one point set per shape (same order) with a string point
 * array `Label`; every label of the reference's set must be in every set. Steps
 * (ligament::buildShapeModel, Filters/Core/ShapeModelBuilder.h): rigid alignment of every
 * shape to shape ReferenceIndex; the multi-scale Gaussian process on the reference, low-rank
 * approximated (Rank); its L-BFGS-B fit to every shape (landmark terms when landmarks are
 * given); PCA of the registered meshes. Output: the mean mesh (the reference's triangles)
 * with point arrays Mode0, Mode1, ... (3 components: basis vector * sqrt(variance), mm) and
 * field data Variance (one value per mode, mm^2), NoiseVariance, Rank, NumberOfShapes,
 * ReferenceIndex, RegistrationMeanDistance and RegistrationRMSDistance (per shape, mm) and,
 * with landmarks, LandmarkLabels and LandmarkPointIds.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <vector>

class LIGAMENTMODELINGFILTERS_EXPORT vtkBuildShapeModel : public vtkPolyDataAlgorithm
{
public:
  static vtkBuildShapeModel* New();
  vtkTypeMacro(vtkBuildShapeModel, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Index of the reference shape in the collection. Default 0.
  vtkSetMacro(ReferenceIndex, int);
  vtkGetMacro(ReferenceIndex, int);
  /// Noise variance (mm^2) of the PCA model. Default 0.0.
  vtkSetMacro(NoiseVariance, double);
  vtkGetMacro(NoiseVariance, double);
  /// Modes kept in the PCA model; 0 = all. Default 0.
  vtkSetMacro(NumberOfModes, int);
  vtkGetMacro(NumberOfModes, int);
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
  /// Rigidly align before the non-rigid registration. Default 1.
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

protected:
  vtkBuildShapeModel();
  ~vtkBuildShapeModel() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int ReferenceIndex = 0;
  double NoiseVariance = 0.0;
  int NumberOfModes = 0;
  double LandmarkScale = 4.0;
  double LandmarkSigma = 15.0;
  double BoneScale = 25.0;
  double BoneSigma = 80.0;
  int Rank = 100;
  int LowRankMethod = 0;
  double CoefficientBound = 5.0;
  double LandmarkWeight = 1.0;
  int NumberOfThreads = 0;
  int AlignRigidly = 1;
  std::vector<double> RegularisationWeights = { 1e-1, 1e-2, 1e-4, 1e-6 };
  std::vector<int> IterationCounts = { 20, 30, 40, 50 };

private:
  vtkBuildShapeModel(const vtkBuildShapeModel&) = delete;
  void operator=(const vtkBuildShapeModel&) = delete;
};
