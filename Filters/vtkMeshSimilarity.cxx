#include "vtkMeshSimilarity.h"

#include "MeshConversion.h"
#include "Similarity.h"

#include <vtkCell.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

vtkStandardNewMacro(vtkMeshSimilarity);

namespace
{
/// Triangles of any point set: vtkPolyData through toTriMesh, other data sets (for example
/// unstructured grids) from their 2D cells.
ligament::TriMesh surfaceOf(vtkPointSet* input, const std::string& what)
{
  if (auto* pd = vtkPolyData::SafeDownCast(input))
  {
    return ligament::vtk::toTriMesh(pd, what);
  }
  ligament::TriMesh m;
  m.points = ligament::vtk::toPoints(input, what);
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> pts;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    input->GetCell(c, cell);
    if (cell->GetCellDimension() != 2)
    {
      continue;
    }
    cell->Triangulate(0, ids, pts);
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); k += 3)
    {
      m.triangles.push_back({ static_cast<int>(ids->GetId(k)),
        static_cast<int>(ids->GetId(k + 1)), static_cast<int>(ids->GetId(k + 2)) });
    }
  }
  return m;
}
} // namespace

vtkMeshSimilarity::vtkMeshSimilarity()
{
  this->SetPortTypes({ "vtkPointSet", "vtkPointSet" }, { "vtkPointSet" });
  this->NumberOfThreads = ligament::SimilarityOptions().threads;
}

void vtkMeshSimilarity::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetDistanceMethod: "
     << (this->TargetDistanceMethod == POINT_TO_POINT ? "PointToPoint" : "PointToSurface")
     << "\n";
}

int vtkMeshSimilarity::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // As vtkPointSetAlgorithm: the output has the Mesh input's type.
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = outInfo->Get(vtkDataObject::DATA_OBJECT());
  if (input && (!output || !output->IsA(input->GetClassName())))
  {
    vtkSmartPointer<vtkDataObject> fresh;
    fresh.TakeReference(input->NewInstance());
    outInfo->Set(vtkDataObject::DATA_OBJECT(), fresh);
  }
  return 1;
}

int vtkMeshSimilarity::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* mesh = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* reference = vtkPointSet::GetData(inputVector[1], 0);
  vtkPointSet* output = vtkPointSet::GetData(outputVector, 0);
  if (!reference)
  {
    throw ligament::InputError("MeshSimilarity input Reference is missing: connect the "
                               "reference mesh or point set to the Reference input");
  }
  ligament::SimilarityOptions opt;
  opt.threads = this->NumberOfThreads;
  opt.progress = ligament::vtk::progressOf(this, 0.05, 0.95);
  ligament::SimilarityResult r;
  if (this->TargetDistanceMethod == POINT_TO_SURFACE)
  {
    opt.method = ligament::DistanceMethod::PointToSurface;
    const ligament::TriMesh m = surfaceOf(mesh, "MeshSimilarity input Mesh");
    this->UpdateProgress(0.02);
    const ligament::TriMesh ref = surfaceOf(reference, "MeshSimilarity input Reference");
    this->UpdateProgress(0.05);
    r = ligament::computeSimilarity(m, ref, opt);
  }
  else
  {
    opt.method = ligament::DistanceMethod::PointToPoint;
    const std::vector<ligament::Vec3> m =
      ligament::vtk::toPoints(mesh, "MeshSimilarity input Mesh");
    const std::vector<ligament::Vec3> ref =
      ligament::vtk::toPoints(reference, "MeshSimilarity input Reference");
    this->UpdateProgress(0.05);
    r = ligament::computeSimilarity(m, ref, opt);
  }

  output->ShallowCopy(mesh);
  vtkNew<vtkDoubleArray> distance;
  distance->SetName("Distance");
  distance->SetNumberOfTuples(static_cast<vtkIdType>(r.meshToReference.distance.size()));
  std::copy(r.meshToReference.distance.begin(), r.meshToReference.distance.end(),
    distance->GetPointer(0));
  output->GetPointData()->AddArray(distance);
  output->GetPointData()->SetActiveScalars("Distance");

  vtkFieldData* fd = output->GetFieldData();
  using ligament::vtk::addField;
  addField(fd, "MeanEuclideanDistance", r.meanEuclideanDistance);
  addField(fd, "MeanSquaredDistance", r.meanSquaredDistance);
  addField(fd, "AverageSymmetricSurfaceDistance", r.averageSymmetricSurfaceDistance);
  addField(fd, "RMSSymmetricSurfaceDistance", r.rmsSymmetricSurfaceDistance);
  addField(fd, "HausdorffDistance", r.hausdorffDistance);
  addField(fd, "Hausdorff95", r.hausdorff95);
  addField(fd, "MeanDistanceMeshToReference", r.meshToReference.mean);
  addField(fd, "MeanDistanceReferenceToMesh", r.referenceToMesh.mean);
  addField(fd, "MaxDistanceMeshToReference", r.meshToReference.max);
  addField(fd, "MaxDistanceReferenceToMesh", r.referenceToMesh.max);
  addField(fd, "Percentile95MeshToReference", r.meshToReference.percentile);
  addField(fd, "Percentile95ReferenceToMesh", r.referenceToMesh.percentile);
  addField(fd, "NumberOfMeshPoints", static_cast<double>(r.meshToReference.distance.size()));
  addField(fd, "NumberOfReferencePoints",
    static_cast<double>(r.referenceToMesh.distance.size()));
  addField(fd, "TargetDistanceMethod",
    std::string(this->TargetDistanceMethod == POINT_TO_POINT ? "PointToPoint"
                                                             : "PointToSurface"));
  this->UpdateProgress(1.0);
  return 1;
}
