#include "vtkCrossValidateShapeModel.h"

#include "MeshChecks.h"
#include "ShapeModelVtkUtilities.h"

#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkTable.h>

namespace lvtk = ligament::vtk;

vtkStandardNewMacro(vtkCrossValidateShapeModel);

vtkCrossValidateShapeModel::vtkCrossValidateShapeModel()
{
  this->SetPortTypes({ "vtkDataObject", "vtkDataObject?" }, { "vtkTable" });
}


int vtkCrossValidateShapeModel::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using namespace ligament;
  const lvtk::TrainingSet training = lvtk::trainingSetOf(inputVector, "CrossValidateShapeModel");
  for (const auto& w : training.warnings)
  {
    this->Warn(w);
  }
  const std::vector<TriMesh>& shapes = training.shapes;
  const std::vector<LandmarkSet>& landmarks = training.landmarks;
  ModelBuildingOptions opt = lvtk::buildingOptions(this);
  opt.progress = this->Progress(0.02, 0.98);
  const CrossValidationResult r = crossValidateShapeModel(shapes, landmarks, opt);
  vtkTable* output = vtkTable::GetData(outputVector, 0);
  vtkNew<vtkIntArray> shape;
  shape->SetName("Shape");
  auto column = [](const std::string& name) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name.c_str());
    return a;
  };
  auto mean = column("MeanDistance"), rms = column("RMSDistance"), mx = column("MaxDistance");
  std::vector<vtkSmartPointer<vtkDoubleArray>> lm;
  for (const auto& l : r.landmarkLabels)
    lm.push_back(column("LandmarkError_" + l));
  for (const auto& row : r.rows)
  {
    shape->InsertNextValue(row.shape);
    mean->InsertNextValue(row.meanDistance);
    rms->InsertNextValue(row.rmsDistance);
    mx->InsertNextValue(row.maxDistance);
    for (std::size_t l = 0; l < lm.size(); ++l)
      lm[l]->InsertNextValue(row.landmarkError[l]);
  }
  output->AddColumn(shape);
  output->AddColumn(mean);
  output->AddColumn(rms);
  output->AddColumn(mx);
  for (auto& a : lm)
    output->AddColumn(a);
  this->UpdateProgress(1.0);
  return 1;
}
