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
  this->AlignRigidly = 1;
}

void vtkBuildShapeModel::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}

int vtkBuildShapeModel::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
  return 1;
}

int vtkBuildShapeModel::FillInputPortInformation(int port, vtkInformation* info)
{
  return lvtk::fillTrainingPortInformation(port, info);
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
    const lvtk::TrainingSet training = lvtk::trainingSetOf(inputVector, "BuildShapeModel");
    for (const auto& w : training.warnings)
    {
      vtkWarningMacro(<< w);
    }
    const std::vector<TriMesh>& shapes = training.shapes;
    const std::vector<LandmarkSet>& landmarks = training.landmarks;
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
    if (!training.side.empty())
    {
      lvtk::addField(fd, "Side", training.side); // every training shape's side
    }
    this->UpdateProgress(1.0);
    return 1;
  });
}
