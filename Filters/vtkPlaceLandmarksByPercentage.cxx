#include "vtkPlaceLandmarksByPercentage.h"

#include "LandmarkPlacement.h"
#include "MeshConversion.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

vtkStandardNewMacro(vtkPlaceLandmarksByPercentage);

vtkPlaceLandmarksByPercentage::vtkPlaceLandmarksByPercentage()
{
  this->SetNumberOfInputPorts(2);
}

vtkPlaceLandmarksByPercentage::~vtkPlaceLandmarksByPercentage() = default;

void vtkPlaceLandmarksByPercentage::AddLabel(const char* label)
{
  this->Labels.emplace_back(label ? label : "");
  this->Modified();
}

void vtkPlaceLandmarksByPercentage::ClearLabels()
{
  if (!this->Labels.empty())
  {
    this->Labels.clear();
    this->Modified();
  }
}

void vtkPlaceLandmarksByPercentage::AddPercentage(double percent)
{
  this->Percentages.push_back(percent);
  this->Modified();
}

void vtkPlaceLandmarksByPercentage::ClearPercentages()
{
  if (!this->Percentages.empty())
  {
    this->Percentages.clear();
    this->Modified();
  }
}

void vtkPlaceLandmarksByPercentage::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Landmarks:";
  for (std::size_t i = 0; i < this->Labels.size(); ++i)
  {
    os << " " << this->Labels[i];
    if (i < this->Percentages.size())
    {
      os << " " << this->Percentages[i] << "%";
    }
  }
  os << "\n"
     << indent << "SlabThickness: " << this->SlabThickness << "\n"
     << indent << "DistalEnd: " << this->DistalEnd << "\n"
     << indent << "DistalHint: " << this->DistalHint[0] << " " << this->DistalHint[1] << " "
     << this->DistalHint[2] << "\n"
     << indent << "MaxBoneGap: " << this->MaxBoneGap << "\n";
}

int vtkPlaceLandmarksByPercentage::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkPlaceLandmarksByPercentage::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

int vtkPlaceLandmarksByPercentage::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    this->UpdateProgress(0.0);
    const ligament::TriMesh bone =
      ligament::vtk::toTriMesh(vtkPolyData::GetData(inputVector[0], 0), "Bone");
    const ligament::TriMesh other =
      ligament::vtk::toTriMesh(vtkPolyData::GetData(inputVector[1], 0), "OtherBone");
    this->UpdateProgress(0.2);

    ligament::PlacementOptions opt;
    opt.labels = this->Labels;
    opt.percentages = this->Percentages;
    opt.slabThickness = this->SlabThickness;
    opt.distalEnd = static_cast<ligament::DistalEndMode>(this->DistalEnd);
    opt.distalHint = ligament::Vec3(this->DistalHint);
    opt.maxBoneGap = this->MaxBoneGap;
    // A bone prepared by PrepareBone carries its length axis and, when known, its distal end.
    vtkFieldData* boneFields = vtkPolyData::GetData(inputVector[0], 0)->GetFieldData();
    ligament::vtk::readField(boneFields, "LengthAxis", opt.lengthAxis);
    ligament::Vec3 distal;
    if (opt.distalEnd == ligament::DistalEndMode::Automatic &&
      ligament::vtk::readField(boneFields, "DistalEnd", distal))
    {
      opt.distalEnd = ligament::DistalEndMode::NearerHint;
      opt.distalHint = distal;
      opt.distalHintSource = "the Bone's field data DistalEnd (PrepareBone)";
    }
    const ligament::PlacementResult r = ligament::placeLandmarksByPercentage(bone, other, opt);
    for (const auto& w : r.warnings)
    {
      vtkWarningMacro(<< w);
    }

    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkStringArray> label;
    label->SetName("Label");
    vtkNew<vtkDoubleArray> percent;
    percent->SetName("PercentOfLength");
    vtkNew<vtkDoubleArray> requested;
    requested->SetName("RequestedPercent");
    vtkNew<vtkIntArray> vertexId;
    vertexId->SetName("BoneVertexId");
    for (const auto& lm : r.landmarks)
    {
      const vtkIdType id = pts->InsertNextPoint(lm.point.data());
      verts->InsertNextCell(1, &id);
      label->InsertNextValue(lm.label);
      percent->InsertNextValue(lm.percent);
      requested->InsertNextValue(lm.requestedPercent);
      vertexId->InsertNextValue(lm.vertexId);
    }
    output->SetPoints(pts);
    output->SetVerts(verts);
    output->GetPointData()->AddArray(label);
    output->GetPointData()->AddArray(percent);
    output->GetPointData()->AddArray(requested);
    output->GetPointData()->AddArray(vertexId);
    output->GetPointData()->SetActiveScalars("PercentOfLength");

    vtkFieldData* fd = output->GetFieldData();
    ligament::vtk::addField(fd, "BoneLength", r.boneLength);
    ligament::vtk::addField(fd, "DistalEnd", r.distalEnd);
    ligament::vtk::addField(fd, "LengthAxis", r.lengthAxis);
    ligament::vtk::addField(fd, "DistalEndMethod", r.distal.method);
    ligament::vtk::addField(fd, "DistalEndReason", r.distal.reason);
    this->UpdateProgress(1.0);
    return 1;
  });
}
