/**
 * @class vtkMeshSimilarity
 * @brief Distances between a mesh and a reference: Hausdorff, HD95, ASSD, RMS, mean (mm).
 *
 * Input port 0 (Mesh) and input port 1 (Reference): any vtkPointSet. Output: a copy of Mesh
 * with the point array `Distance` (each Mesh vertex's distance to Reference) and one-tuple
 * field data arrays:
 *  - MeanEuclideanDistance: mean of the Mesh -> Reference distances
 *  - AverageSymmetricSurfaceDistance (ASSD): sum of the distances of both directions divided
 *    by the number of vertices of both inputs
 *  - RMSSymmetricSurfaceDistance: square root of the sum of squared distances of both
 *    directions divided by the number of vertices of both inputs
 *  - HausdorffDistance: max of the two directed maxima
 *  - Hausdorff95: max of the two directed 95th percentiles (linear interpolation between
 *    order statistics, as numpy.percentile's default)
 *  - MeanDistanceMeshToReference, MeanDistanceReferenceToMesh, MaxDistanceMeshToReference
 *    (= vtkHausdorffDistancePointSetFilter's RelativeDistanceAtoB), MaxDistanceReferenceToMesh,
 *    Percentile95MeshToReference, Percentile95ReferenceToMesh, NumberOfMeshPoints,
 *    NumberOfReferencePoints, TargetDistanceMethod (as a string).
 * TargetDistanceMethod 0 (default) measures to the nearest vertex of the other input, like
 * vtkHausdorffDistancePointSetFilter's POINT_TO_POINT (same numbers, multi-threaded);
 * 1 measures to the closest point on the other input's triangles (both inputs need them).
 * The algorithm is ligament::computeSimilarity (Filters/Core/mesh/Similarity.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkMeshSimilarity : public vtkLigamentAlgorithm
{
public:
  static vtkMeshSimilarity* New();
  vtkTypeMacro(vtkMeshSimilarity, vtkLigamentAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum DistanceMethod
  {
    POINT_TO_POINT = 0,
    POINT_TO_SURFACE = 1
  };

  /// 0 = point-to-point (default), 1 = point-to-surface.
  vtkSetClampMacro(TargetDistanceMethod, int, POINT_TO_POINT, POINT_TO_SURFACE);
  vtkGetMacro(TargetDistanceMethod, int);
  void SetTargetDistanceMethodToPointToPoint() { this->SetTargetDistanceMethod(POINT_TO_POINT); }
  void SetTargetDistanceMethodToPointToSurface()
  {
    this->SetTargetDistanceMethod(POINT_TO_SURFACE);
  }

  // NumberOfThreads: see vtkLigamentAlgorithm.

  /// Convenience: the Reference input (port 1).
  void SetReferenceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkMeshSimilarity();
  ~vtkMeshSimilarity() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The output is of the Mesh input's type (a point set).
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int TargetDistanceMethod = POINT_TO_POINT;

private:
  vtkMeshSimilarity(const vtkMeshSimilarity&) = delete;
  void operator=(const vtkMeshSimilarity&) = delete;
};
