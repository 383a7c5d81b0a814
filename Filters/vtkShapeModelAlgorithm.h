/**
 * @class vtkShapeModelAlgorithm
 * @brief Abstract base of the shape-model filters: the parameters of the Gaussian process
 * model (multi-scale Gaussian kernel, low-rank approximation) and of its L-BFGS-B fitting.
 *
 * vtkRegisterShapeModel, vtkBuildShapeModel and vtkCrossValidateShapeModel share these; the
 * last two also use ReferenceIndex, NoiseVariance and NumberOfModes (building a PCA model
 * from a collection). Lengths in mm, variances in mm^2. Subclasses declare their ports
 * (vtkLigamentAlgorithm::SetPortTypes).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#include <vector>

class LIGAMENTMODELINGFILTERS_EXPORT vtkShapeModelAlgorithm : public vtkLigamentAlgorithm
{
public:
  vtkTypeMacro(vtkShapeModelAlgorithm, vtkLigamentAlgorithm);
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
  /// Rigidly align before the non-rigid registration (default set by each filter).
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

  ///@{ Building a model from a collection (BuildShapeModel, CrossValidateShapeModel).
  /// Index of the reference shape in the collection. Default 0.
  vtkSetMacro(ReferenceIndex, int);
  vtkGetMacro(ReferenceIndex, int);
  /// Noise variance (mm^2) of the PCA model. Default 0.0.
  vtkSetMacro(NoiseVariance, double);
  vtkGetMacro(NoiseVariance, double);
  /// Modes kept in the PCA model; 0 = all. Default 0.
  vtkSetMacro(NumberOfModes, int);
  vtkGetMacro(NumberOfModes, int);
  /// With landmarks: refine their Kabsch fit by landmark-weighted ICP on the surfaces.
  /// Default on.
  vtkSetMacro(SurfaceAlignment, int);
  vtkGetMacro(SurfaceAlignment, int);
  /// Weight of the landmarks against the surfaces in that ICP (> 0). Default 1.
  vtkSetMacro(AlignmentLandmarkWeight, double);
  vtkGetMacro(AlignmentLandmarkWeight, double);
  ///@}

protected:
  /// The defaults of ligament::ModelBuildingOptions (Filters/Core/shapemodel/ShapeModelBuilder.h).
  vtkShapeModelAlgorithm();
  ~vtkShapeModelAlgorithm() override = default;

  double LandmarkScale;
  double LandmarkSigma;
  double BoneScale;
  double BoneSigma;
  int Rank;
  int LowRankMethod;
  double CoefficientBound;
  double LandmarkWeight;
  int AlignRigidly;
  std::vector<double> RegularisationWeights;
  std::vector<int> IterationCounts;
  int ReferenceIndex;
  double NoiseVariance;
  int NumberOfModes;
  int SurfaceAlignment;
  double AlignmentLandmarkWeight;

private:
  vtkShapeModelAlgorithm(const vtkShapeModelAlgorithm&) = delete;
  void operator=(const vtkShapeModelAlgorithm&) = delete;
};
