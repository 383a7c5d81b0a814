/**
 * @class vtkCrossValidateShapeModel
 * @brief Leave-one-out cross-validation of the shape model that vtkBuildShapeModel builds.
 *
 * Same inputs and parameters as vtkBuildShapeModel (>= 3 shapes). The pipeline (alignment,
 * Gaussian process registration) runs once; then for every shape i a PCA model of the other
 * registered shapes is fitted to shape i (surface only, no landmark terms). Output: a
 * vtkTable with one row per shape: Shape (index), MeanDistance, RMSDistance, MaxDistance (mm,
 * fitted model vertices to the left-out surface) and, with landmarks, one column
 * LandmarkError_<label> per model landmark (mm, fitted model landmark to the labelled one).
 * Core: ligament::crossValidateShapeModel (Filters/Core/shapemodel/ShapeModelBuilder.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkShapeModelAlgorithm.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkCrossValidateShapeModel : public vtkShapeModelAlgorithm
{
public:
  static vtkCrossValidateShapeModel* New();
  vtkTypeMacro(vtkCrossValidateShapeModel, vtkShapeModelAlgorithm);

  // Kernel, low-rank, fitting and model-building parameters: see vtkShapeModelAlgorithm.

protected:
  vtkCrossValidateShapeModel();
  ~vtkCrossValidateShapeModel() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkCrossValidateShapeModel(const vtkCrossValidateShapeModel&) = delete;
  void operator=(const vtkCrossValidateShapeModel&) = delete;
};
