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

#ifndef __VTK_WRAP__
#include "ShapeModelBuilder.h"
#endif

#include <vector>

class LIGAMENTMODELINGFILTERS_EXPORT vtkShapeModelAlgorithm : public vtkLigamentAlgorithm
{
public:
  vtkTypeMacro(vtkShapeModelAlgorithm, vtkLigamentAlgorithm);

  /// Variance (mm^2) of the fine, landmark-scale Gaussian kernel term. Default 4.0.
  vtkLigamentOptionMacro(LandmarkScale, double, Options.kernel.landmarkScale);
  /// Length scale (mm) of the fine kernel term. Default 15.0.
  vtkLigamentOptionMacro(LandmarkSigma, double, Options.kernel.landmarkSigma);
  /// Variance (mm^2) of the coarse, bone-scale kernel term. Default 25.0.
  vtkLigamentOptionMacro(BoneScale, double, Options.kernel.boneScale);
  /// Length scale (mm) of the coarse kernel term. Default 80.0.
  vtkLigamentOptionMacro(BoneSigma, double, Options.kernel.boneSigma);
  /// Rank of the low-rank Gaussian process approximation. Default 100.
  vtkLigamentOptionMacro(Rank, int, Options.lowRank.rank);
  /// 0 = pivoted Cholesky, 1 = Nystrom (farthest-point subset). Default 0.
  vtkLigamentOptionMacro(LowRankMethod, int, Options.lowRank.method);
  /// Bound on every model coefficient (standard deviations). Default 5.0.
  vtkLigamentOptionMacro(CoefficientBound, double, Options.fitting.coefficientBound);
  /// Weight of the landmark term relative to the surface term. Default 1.0.
  vtkLigamentOptionMacro(LandmarkWeight, double, Options.fitting.landmarkWeight);
  /// Rigidly align before the non-rigid registration (default set by each filter).
  vtkLigamentOptionMacro(AlignRigidly, int, Options.alignRigidly);
  /// Regularisation weights of the coarse-to-fine fitting stages (default 0.1 0.01 1e-4 1e-6).
  void AddRegularisationWeight(double w);
  void RemoveAllRegularisationWeights();
  int GetNumberOfRegularisationWeights() const { return static_cast<int>(this->Options.fitting.regularisation.size()); }
  double GetRegularisationWeight(int i) const { return this->Options.fitting.regularisation.at(static_cast<std::size_t>(i)); }
  /// L-BFGS-B iterations of the stages (default 20 30 40 50), as many as weights.
  void AddIterationCount(int n);
  void RemoveAllIterationCounts();
  int GetNumberOfIterationCounts() const { return static_cast<int>(this->Options.fitting.iterations.size()); }
  int GetIterationCount(int i) const { return this->Options.fitting.iterations.at(static_cast<std::size_t>(i)); }

  ///@{ Building a model from a collection (BuildShapeModel, CrossValidateShapeModel).
  /// Index of the reference shape in the collection. Default 0.
  vtkLigamentOptionMacro(ReferenceIndex, int, Options.referenceIndex);
  /// Noise variance (mm^2) of the PCA model. Default 0.0.
  vtkLigamentOptionMacro(NoiseVariance, double, Options.noiseVariance);
  /// Modes kept in the PCA model; 0 = all. Default 0.
  vtkLigamentOptionMacro(NumberOfModes, int, Options.maxModes);
  /// With landmarks: refine their Kabsch fit by landmark-weighted ICP on the surfaces.
  /// Default on.
  vtkLigamentOptionMacro(SurfaceAlignment, int, Options.surfaceAlignment);
  /// Weight of the landmarks against the surfaces in that ICP (> 0). Default 1.
  vtkLigamentOptionMacro(AlignmentLandmarkWeight, double, Options.alignmentLandmarkWeight);
  ///@}

protected:
  /// The defaults of ligament::ModelBuildingOptions (Filters/Core/shapemodel/ShapeModelBuilder.h).
  vtkShapeModelAlgorithm();
  ~vtkShapeModelAlgorithm() override = default;

#ifndef __VTK_WRAP__
  /// The properties (defaults: the core's); threads and progress are set per run.
  ligament::ModelBuildingOptions Options;
#endif

private:
  vtkShapeModelAlgorithm(const vtkShapeModelAlgorithm&) = delete;
  void operator=(const vtkShapeModelAlgorithm&) = delete;
};
