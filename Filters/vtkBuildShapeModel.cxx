#include "vtkBuildShapeModel.h"

#include "MeshChecks.h"
#include "ShapeModelVtkUtilities.h"

#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

namespace lvtk = ligament::vtk;

vtkStandardNewMacro(vtkBuildShapeModel);

vtkBuildShapeModel::vtkBuildShapeModel()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

void vtkBuildShapeModel::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ReferenceIndex: " << this->ReferenceIndex << "\n";
  os << indent << "NoiseVariance: " << this->NoiseVariance << "\n";
  os << indent << "NumberOfModes: " << this->NumberOfModes << "\n";
  os << indent << "LandmarkScale: " << this->LandmarkScale << "\n";
  os << indent << "LandmarkSigma: " << this->LandmarkSigma << "\n";
  os << indent << "BoneScale: " << this->BoneScale << "\n";
  os << indent << "BoneSigma: " << this->BoneSigma << "\n";
  os << indent << "Rank: " << this->Rank << "\n";
  os << indent << "LowRankMethod: " << this->LowRankMethod << "\n";
  os << indent << "CoefficientBound: " << this->CoefficientBound << "\n";
  os << indent << "LandmarkWeight: " << this->LandmarkWeight << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "AlignRigidly: " << this->AlignRigidly << "\n";
}

void vtkBuildShapeModel::AddRegularisationWeight(double w)
{
  this->RegularisationWeights.push_back(w);
  this->Modified();
}

void vtkBuildShapeModel::RemoveAllRegularisationWeights()
{
  this->RegularisationWeights.clear();
  this->Modified();
}

void vtkBuildShapeModel::AddIterationCount(int n)
{
  this->IterationCounts.push_back(n);
  this->Modified();
}

void vtkBuildShapeModel::RemoveAllIterationCounts()
{
  this->IterationCounts.clear();
  this->Modified();
}

int vtkBuildShapeModel::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
    return 1;
  }
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

int vtkBuildShapeModel::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

int vtkBuildShapeModel::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    using namespace ligament;
    const std::vector<TriMesh> shapes =
      lvtk::shapesOf(vtkDataObject::GetData(inputVector[0], 0), "BuildShapeModel input Shapes");
    const std::vector<LandmarkSet> landmarks = inputVector[1]->GetNumberOfInformationObjects() > 0
      ? lvtk::landmarkSetsOf(vtkDataObject::GetData(inputVector[1], 0), "BuildShapeModel input Landmarks")
      : std::vector<LandmarkSet>{};
    for (std::size_t i = 0; i < shapes.size(); ++i)
      requireBoneSurface(shapes[i], "BuildShapeModel shape " + std::to_string(i), nullptr);
    ModelBuildingOptions opt = lvtk::buildingOptions(this);
    opt.progress = lvtk::progressOf(this, 0.02, 0.98);
    const ModelBuildingResult r = buildShapeModel(shapes, landmarks, opt);
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    output->ShallowCopy(lvtk::modelToPolyData(r.model));
    vtkFieldData* fd = output->GetFieldData();
    lvtk::addField(fd, "NumberOfShapes", static_cast<double>(shapes.size()));
    lvtk::addField(fd, "ReferenceIndex", static_cast<double>(r.referenceIndex));
    lvtk::addField(fd, "GaussianProcessRank", static_cast<double>(r.gpModel.rank()));
    lvtk::addArray(fd, "RegistrationMeanDistance", r.registrationMeanDistance);
    lvtk::addArray(fd, "RegistrationRMSDistance", r.registrationRmsDistance);
    this->UpdateProgress(1.0);
    return 1;
  });
}
