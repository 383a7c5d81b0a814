#include "vtkBuildShapeModel.h"

#include "ControllerProcessGroup.h"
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
  this->SetPortTypes({ "vtkDataObject", "vtkDataObject?" }, { "vtkPolyData" });
}

void vtkBuildShapeModel::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "DistributeRegistrations: " << this->DistributeRegistrations << "\n";
}

int vtkBuildShapeModel::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Every rank that takes part needs every training shape.
  return lvtk::requestWholeInputsOnEveryRank(inputVector, this->GetNumberOfInputPorts());
}

bool vtkBuildShapeModel::ComputesEveryPiece(vtkInformationVector* outputVector)
{
  return this->DistributeRegistrations && lvtk::cooperatingRanks(outputVector) != nullptr;
}

int vtkBuildShapeModel::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Not data parallel: piece 0 holds the whole model. Under MPI the ranks share the
  // registrations (every rank runs buildShapeModel with the same inputs; ComputesEveryPiece),
  // else the other pieces stay empty.
  const auto ranks =
    this->DistributeRegistrations ? lvtk::cooperatingRanks(outputVector) : nullptr;
  using namespace ligament;
  const lvtk::TrainingSet training = lvtk::trainingSetOf(inputVector, "BuildShapeModel");
  for (const auto& w : training.warnings)
  {
    if (!ranks || ranks->rank() == 0) // once, not from every rank
      this->Warn(w);
  }
  const std::vector<TriMesh>& shapes = training.shapes;
  const std::vector<LandmarkSet>& landmarks = training.landmarks;
  ModelBuildingOptions opt = lvtk::buildingOptions(this);
  opt.progress = lvtk::progressOf(this, 0.02, 0.98);
  opt.processes = ranks.get();
  const ModelBuildingResult r = buildShapeModel(shapes, landmarks, opt);
  if (ranks && ranks->rank() > 0)
  {
    this->UpdateProgress(1.0);
    return 1; // rank 0 outputs the model
  }
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  output->ShallowCopy(lvtk::modelToPolyData(r.model));
  vtkFieldData* fd = output->GetFieldData();
  lvtk::addField(fd, "NumberOfShapes", static_cast<double>(shapes.size()));
  lvtk::addField(fd, "ReferenceIndex", static_cast<double>(r.referenceIndex));
  lvtk::addField(fd, "GaussianProcessRank", static_cast<double>(r.gpModel.rank()));
  lvtk::addArray(fd, "RegistrationMeanDistance", r.registrationMeanDistance);
  lvtk::addArray(fd, "RegistrationRMSDistance", r.registrationRmsDistance);
  lvtk::addArray(fd, "RegisteredByRank",
    std::vector<double>(r.registeredBy.begin(), r.registeredBy.end()));
  if (!training.side.empty())
  {
    lvtk::addField(fd, "Side", training.side); // every training shape's side
  }
  this->UpdateProgress(1.0);
  return 1;
}
