/**
 * @class vtkBuildShapeModel
 * @brief Statistical shape model (PCA) of a collection of bone surfaces, via Gaussian process
 * registration of a reference to every shape (mm).
 *
 * Input port 0 (Shapes): a collection (vtkMultiBlockDataSet or
 * vtkPartitionedDataSetCollection) of triangle surfaces, one leaf per shape. Optional port 1
 * (Landmarks): a collection with one point set per shape (same order) with a string point
 * array `Label`; every label of the reference's set must be in every set. Steps
 * (ligament::buildShapeModel, Filters/Core/shapemodel/ShapeModelBuilder.h): rigid alignment of every
 * shape to shape ReferenceIndex; the multi-scale Gaussian process on the reference, low-rank
 * approximated (Rank); its L-BFGS-B fit to every shape (landmark terms when landmarks are
 * given); PCA of the registered meshes. Output: the mean mesh (the reference's triangles)
 * with point arrays Mode0, Mode1, ... (3 components: basis vector * sqrt(variance), mm) and
 * field data Variance (one value per mode, mm^2), NoiseVariance, Rank, NumberOfShapes,
 * ReferenceIndex, RegistrationMeanDistance and RegistrationRMSDistance (per shape, mm) and,
 * with landmarks, LandmarkLabels and LandmarkPointIds, and Side when every training shape
 * has the same field data Side. The shapes' field data are checked first
 * (ligament::vtk::trainingFieldChecks: mixed sides, unconverted or mixed normalised units).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkShapeModelAlgorithm.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkBuildShapeModel : public vtkShapeModelAlgorithm
{
public:
  static vtkBuildShapeModel* New();
  vtkTypeMacro(vtkBuildShapeModel, vtkShapeModelAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // Kernel, low-rank, fitting and model-building parameters: see vtkShapeModelAlgorithm.

  /// Under MPI (every rank executing the filter for its piece: pvbatch --symmetric, a
  /// parallel pvserver), share the work: rank 0 computes the low-rank GP, shape s is
  /// registered by rank s % ranks, rank 0 builds the model from all registrations (the same
  /// model as one process). Off: rank 0 does everything. Default on.
  vtkSetMacro(DistributeRegistrations, int);
  vtkGetMacro(DistributeRegistrations, int);
  vtkBooleanMacro(DistributeRegistrations, int);

protected:
  vtkBuildShapeModel();
  ~vtkBuildShapeModel() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Under MPI with DistributeRegistrations every rank takes part.
  bool ComputesEveryPiece(vtkInformationVector* outputVector) override;
  /// Every rank that takes part needs every training shape.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int DistributeRegistrations = 1;

private:
  vtkBuildShapeModel(const vtkBuildShapeModel&) = delete;
  void operator=(const vtkBuildShapeModel&) = delete;
};
