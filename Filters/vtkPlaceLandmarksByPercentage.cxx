#include "vtkPlaceLandmarksByPercentage.h"

#include "LandmarkPlacement.h"
#include "MeshConversion.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkAbstractArray.h>
#include <vtkDataArray.h>

#include <initializer_list>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

vtkStandardNewMacro(vtkPlaceLandmarksByPercentage);

vtkPlaceLandmarksByPercentage::vtkPlaceLandmarksByPercentage()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPolyData", "vtkPointSet?" },
    { "vtkPolyData", "vtkPolyData" });
  const ligament::PlacementOptions d;
  this->SectionSpacing = d.crest.step;
  this->SharpnessWindow = d.crest.window;
  this->FacingHalfAngle = d.crest.facingHalfAngle;
  this->FacingWeight = d.crest.facingWeight;
  this->ContinuityWeight = d.crest.continuityWeight;
  this->DistalEnd = static_cast<int>(d.distalEnd);
  this->MaxBoneGap = d.maxBoneGap;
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
     << indent << "BoneLength: " << this->BoneLength << "\n"
     << indent << "SectionSpacing: " << this->SectionSpacing << "\n"
     << indent << "SharpnessWindow: " << this->SharpnessWindow << "\n"
     << indent << "FacingHalfAngle: " << this->FacingHalfAngle << "\n"
     << indent << "FacingWeight: " << this->FacingWeight << "\n"
     << indent << "ContinuityWeight: " << this->ContinuityWeight << "\n"
     << indent << "DistalEnd: " << this->DistalEnd << "\n"
     << indent << "DistalHint: " << this->DistalHint[0] << " " << this->DistalHint[1] << " "
     << this->DistalHint[2] << "\n"
     << indent << "MaxBoneGap: " << this->MaxBoneGap << "\n";
}

int vtkPlaceLandmarksByPercentage::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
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
  opt.boneLength = this->BoneLength;
  opt.crest.step = this->SectionSpacing;
  opt.crest.window = this->SharpnessWindow;
  opt.crest.facingHalfAngle = this->FacingHalfAngle;
  opt.crest.facingWeight = this->FacingWeight;
  opt.crest.continuityWeight = this->ContinuityWeight;
  opt.distalEnd = static_cast<ligament::DistalEndMode>(this->DistalEnd);
  opt.distalHint = ligament::Vec3(this->DistalHint);
  opt.maxBoneGap = this->MaxBoneGap;
  // A bone prepared by PrepareBone carries its length axis and, when known, its distal end.
  vtkFieldData* boneFields = vtkPolyData::GetData(inputVector[0], 0)->GetFieldData();
  ligament::vtk::readField(boneFields, "LengthAxis", opt.lengthAxis);
  if (vtkDataArray* partial = boneFields ? boneFields->GetArray("PartialBone") : nullptr)
  {
    opt.partialBone = partial->GetNumberOfTuples() > 0 && partial->GetTuple1(0) != 0;
  }
  ligament::Vec3 distal;
  if (opt.distalEnd == ligament::DistalEndMode::Automatic &&
    ligament::vtk::readField(boneFields, "DistalEnd", distal))
  {
    opt.distalEnd = ligament::DistalEndMode::NearerHint;
    opt.distalHint = distal;
    opt.distalHintSource = "the Bone's field data DistalEnd (PrepareBone)";
  }
  vtkPointSet* atHeights = inputVector[2]->GetNumberOfInformationObjects() > 0
    ? vtkPointSet::GetData(inputVector[2], 0)
    : nullptr;
  if (atHeights)
  {
    if (atHeights->GetNumberOfPoints() == 0)
    {
      throw ligament::InputError("PlaceLandmarksByPercentage: AtHeightsOf has no points; "
        "connect the landmarks to move onto the crest, or disconnect it to use Labels and "
        "Percentages");
    }
    auto* labels = vtkStringArray::SafeDownCast(
      atHeights->GetPointData()->GetAbstractArray("Label"));
    if (!labels || labels->GetNumberOfValues() != atHeights->GetNumberOfPoints())
    {
      throw ligament::InputError("PlaceLandmarksByPercentage: AtHeightsOf has no string point "
        "array Label (one per point); connect labelled landmarks, e.g. Transfer Landmarks' "
        "output");
    }
    opt.labels.clear();
    opt.percentages.clear();
    for (vtkIdType i = 0; i < atHeights->GetNumberOfPoints(); ++i)
    {
      double p[3];
      atHeights->GetPoint(i, p);
      opt.labels.push_back(labels->GetValue(i));
      opt.atPoints.emplace_back(p[0], p[1], p[2]);
    }
  }
  const ligament::PlacementResult r = ligament::placeLandmarksByPercentage(bone, other, opt);
  for (const auto& w : r.warnings)
  {
    this->Warn(w);
  }

  ligament::vtk::LabelledPoints placed;
  for (const auto& lm : r.landmarks)
    placed.emplace_back(lm.label, lm.point);
  output->ShallowCopy(ligament::vtk::landmarksToPolyData(placed));
  vtkNew<vtkDoubleArray> percent;
  percent->SetName("PercentOfLength");
  vtkNew<vtkDoubleArray> requested;
  requested->SetName("RequestedPercent");
  vtkNew<vtkIntArray> vertexId;
  vertexId->SetName("BoneVertexId");
  auto named = [](const char* name) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    return a;
  };
  auto vertexDistance = named("VertexDistance");
  auto turning = named("CrestTurning");
  auto facing = named("FacingAngle");
  for (const auto& lm : r.landmarks)
  {
    percent->InsertNextValue(lm.percent);
    requested->InsertNextValue(lm.requestedPercent);
    vertexId->InsertNextValue(lm.vertexId);
    vertexDistance->InsertNextValue(lm.vertexDistance);
    turning->InsertNextValue(lm.turning);
    facing->InsertNextValue(lm.facingAngle);
  }
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{ percent,
         requested, vertexId, vertexDistance, turning, facing })
  {
    output->GetPointData()->AddArray(a);
  }
  if (atHeights)
  {
    auto moved = named("MovedBy");
    for (std::size_t k = 0; k < r.landmarks.size(); ++k)
    {
      moved->InsertNextValue((r.landmarks[k].point - opt.atPoints[k]).norm());
    }
    output->GetPointData()->AddArray(moved);
  }
  output->GetPointData()->SetActiveScalars("PercentOfLength");

  // Output 1: the crest polyline.
  vtkPolyData* crest = vtkPolyData::GetData(outputVector, 1);
  vtkNew<vtkPoints> cpts;
  cpts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> line;
  auto height = named("Height");
  auto cpercent = named("PercentOfLength");
  auto cturning = named("Turning");
  auto cfacing = named("FacingAngle");
  line->InsertNextCell(static_cast<vtkIdType>(r.crest.points.size()));
  for (const auto& c : r.crest.points)
  {
    line->InsertCellPoint(cpts->InsertNextPoint(c.point.data()));
    height->InsertNextValue(c.height);
    cpercent->InsertNextValue(100.0 * c.height / r.boneLength);
    cturning->InsertNextValue(c.turning);
    cfacing->InsertNextValue(c.facingAngle);
  }
  crest->SetPoints(cpts);
  crest->SetLines(line);
  for (vtkAbstractArray* a :
    std::initializer_list<vtkAbstractArray*>{ height, cpercent, cturning, cfacing })
  {
    crest->GetPointData()->AddArray(a);
  }
  crest->GetPointData()->SetActiveScalars("Turning");
  ligament::vtk::addField(crest->GetFieldData(), "BoneLength", r.boneLength);
  ligament::vtk::addField(crest->GetFieldData(), "LengthAxis", r.lengthAxis);
  ligament::vtk::addField(crest->GetFieldData(), "DistalEnd", r.distalEnd);

  vtkFieldData* fd = output->GetFieldData();
  ligament::vtk::addField(fd, "BoneLength", r.boneLength);
  ligament::vtk::addField(fd, "MeasuredLength", r.measuredLength);
  ligament::vtk::addField(fd, "DistalEnd", r.distalEnd);
  ligament::vtk::addField(fd, "LengthAxis", r.lengthAxis);
  ligament::vtk::addField(fd, "DistalEndMethod", r.distal.method);
  ligament::vtk::addField(fd, "DistalEndReason", r.distal.reason);
  this->UpdateProgress(1.0);
  return 1;
}
