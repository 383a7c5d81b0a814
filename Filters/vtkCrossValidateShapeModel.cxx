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
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

void vtkCrossValidateShapeModel::PrintSelf(ostream& os, vtkIndent indent)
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

void vtkCrossValidateShapeModel::AddRegularisationWeight(double w)
{
  this->RegularisationWeights.push_back(w);
  this->Modified();
}

void vtkCrossValidateShapeModel::RemoveAllRegularisationWeights()
{
  this->RegularisationWeights.clear();
  this->Modified();
}

void vtkCrossValidateShapeModel::AddIterationCount(int n)
{
  this->IterationCounts.push_back(n);
  this->Modified();
}

void vtkCrossValidateShapeModel::RemoveAllIterationCounts()
{
  this->IterationCounts.clear();
  this->Modified();
}

int vtkCrossValidateShapeModel::FillInputPortInformation(int port, vtkInformation* info)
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

int vtkCrossValidateShapeModel::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

int vtkCrossValidateShapeModel::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    using namespace ligament;
    const std::vector<TriMesh> shapes = lvtk::shapesOf(
      vtkDataObject::GetData(inputVector[0], 0), "CrossValidateShapeModel input Shapes");
    const std::vector<LandmarkSet> landmarks = inputVector[1]->GetNumberOfInformationObjects() > 0
      ? lvtk::landmarkSetsOf(vtkDataObject::GetData(inputVector[1], 0), "CrossValidateShapeModel input Landmarks")
      : std::vector<LandmarkSet>{};
    for (std::size_t i = 0; i < shapes.size(); ++i)
      requireBoneSurface(shapes[i], "CrossValidateShapeModel shape " + std::to_string(i), nullptr);
    ModelBuildingOptions opt = lvtk::buildingOptions(this);
    opt.progress = lvtk::progressOf(this, 0.02, 0.98);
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
  });
}
