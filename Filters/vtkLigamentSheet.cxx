#include "vtkLigamentSheet.h"

#include "LigamentSheet.h"
#include "MeshConversion.h"

#include <vtkAbstractArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkAlgorithmOutput.h>
#include <vtkVariant.h>

#include <map>
#include <sstream>

vtkStandardNewMacro(vtkLigamentSheet);

vtkLigamentSheet::vtkLigamentSheet()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPolyData", "vtkPointSet" },
    { "vtkPolyData", "vtkPolyData", "vtkPolyData" });
  const ligament::SheetOptions d;
  this->SetLigamentName(d.name.c_str());
  // The labels the panel starts with: the central band (four landmarks) and the accessory
  // band (mid-points) of Data/iom_definition.json.
  this->SetBoneALandmark1("CBP_R");
  this->SetBoneALandmark2("CBD_R");
  this->SetBoneBLandmark1("CBP_U");
  this->SetBoneBLandmark2("CBD_U");
  this->SetBoneAMidLandmark("AB_R");
  this->SetBoneBMidLandmark("AB_U");
  this->IntraBoneSamples = d.intraBoneSamples;
  this->InterBoneSamples = d.interBoneSamples;
  this->ContactVertices = static_cast<int>(d.contactMode);
  this->MaxContactShift = d.maxContactShift;
  this->MaxLandmarkDistance = d.maxLandmarkDistance;
}

vtkLigamentSheet::~vtkLigamentSheet()
{
  for (char** s : { &this->LigamentName, &this->BoneALandmark1, &this->BoneALandmark2,
         &this->BoneBLandmark1, &this->BoneBLandmark2, &this->BoneAMidLandmark,
         &this->BoneBMidLandmark })
  {
    delete[] * s;
    *s = nullptr;
  }
}

void vtkLigamentSheet::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  auto str = [](const char* s) { return s ? s : "(none)"; };
  os << indent << "LigamentName: " << str(this->LigamentName) << "\n"
     << indent << "EndPointMode: " << this->EndPointMode << "\n"
     << indent << "Landmarks: " << str(this->BoneALandmark1) << " " << str(this->BoneALandmark2)
     << " " << str(this->BoneBLandmark1) << " " << str(this->BoneBLandmark2) << "\n"
     << indent << "MidLandmarks: " << str(this->BoneAMidLandmark) << " "
     << str(this->BoneBMidLandmark) << "\n"
     << indent << "Widths (mm): " << this->BoneAWidth << " " << this->BoneBWidth << "\n"
     << indent << "Samples: " << this->IntraBoneSamples << " x " << this->InterBoneSamples
     << "\n"
     << indent << "ContactVertices: " << this->ContactVertices << "\n"
     << indent << "MaxContactShift: " << this->MaxContactShift << "\n";
}

namespace
{
/// Landmark positions by label, from a point set with a `Label` point array.
std::map<std::string, ligament::Vec3> readLandmarks(vtkPointSet* landmarks)
{
  if (!landmarks || landmarks->GetNumberOfPoints() == 0)
  {
    throw ligament::InputError("LigamentSheet: the Landmarks input is empty; connect a point "
                               "set with a string point array 'Label' (for example a landmark file)");
  }
  const auto points = ligament::vtk::labelledPoints(landmarks, "LigamentSheet: the Landmarks input");
  return std::map<std::string, ligament::Vec3>(points.begin(), points.end());
}

ligament::Vec3 landmark(const std::map<std::string, ligament::Vec3>& all, const char* label,
  const char* property)
{
  if (!label || !*label)
  {
    throw ligament::InputError(std::string("LigamentSheet: property ") + property +
      " is not set; give the label of a landmark in the Landmarks input");
  }
  const auto it = all.find(label);
  if (it == all.end())
  {
    std::ostringstream os;
    os << "LigamentSheet: landmark '" << label << "' (" << property
       << ") is not in the Landmarks input; it has:";
    for (const auto& kv : all)
    {
      os << " " << kv.first;
    }
    throw ligament::InputError(os.str());
  }
  return it->second;
}
} // namespace

vtkStringArray* vtkLigamentSheet::GetLandmarkLabels()
{
  this->LandmarkLabels->Reset();
  if (this->GetNumberOfInputConnections(2) == 0)
  {
    return this->LandmarkLabels;
  }
  // Like ParaView's array-list domains, which read the input's data information: bring the
  // landmark input up to date (a no-op when it has run, as in the GUI after Apply).
  if (vtkAlgorithm* producer = this->GetInputAlgorithm(2, 0))
  {
    producer->Update(this->GetInputConnection(2, 0)->GetIndex());
  }
  auto* ps = vtkPointSet::SafeDownCast(this->GetInputDataObject(2, 0));
  vtkAbstractArray* labels = ps ? ps->GetPointData()->GetAbstractArray("Label") : nullptr;
  if (labels)
  {
    for (vtkIdType i = 0; i < labels->GetNumberOfTuples(); ++i)
    {
      this->LandmarkLabels->InsertNextValue(labels->GetVariantValue(i).ToString());
    }
  }
  return this->LandmarkLabels;
}

int vtkLigamentSheet::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const std::string name = this->LigamentName ? this->LigamentName : "Ligament";
  this->UpdateProgress(0.0);
  ligament::Bone boneA(
    ligament::vtk::toTriMesh(vtkPolyData::GetData(inputVector[0], 0), "BoneA"), "BoneA");
  this->UpdateProgress(0.3);
  ligament::Bone boneB(
    ligament::vtk::toTriMesh(vtkPolyData::GetData(inputVector[1], 0), "BoneB"), "BoneB");
  this->UpdateProgress(0.6);
  const auto all = readLandmarks(vtkPointSet::GetData(inputVector[2], 0));

  ligament::SheetOptions opt;
  opt.name = name;
  opt.intraBoneSamples = this->IntraBoneSamples;
  opt.interBoneSamples = this->InterBoneSamples;
  opt.contactMode = static_cast<ligament::ContactMode>(this->ContactVertices);
  opt.maxContactShift = this->MaxContactShift;
  opt.maxLandmarkDistance = this->MaxLandmarkDistance;

  ligament::SheetCorners corners;
  ligament::Vec3 axisA = boneA.mainAxis(), axisB = boneB.mainAxis();
  // A bone prepared by PrepareBone carries its length axis (for a partial shaft the cut's
  // normal, which its principal axis need not follow): use it when present.
  ligament::vtk::readField(
    vtkPolyData::GetData(inputVector[0], 0)->GetFieldData(), "LengthAxis", axisA);
  ligament::vtk::readField(
    vtkPolyData::GetData(inputVector[1], 0)->GetFieldData(), "LengthAxis", axisB);
  boneA.setMainAxis(axisA); // the cross-sections that contact points move round
  boneB.setMainAxis(axisB);
  if (this->EndPointMode == FOUR_LANDMARKS)
  {
    corners.a1 = landmark(all, this->BoneALandmark1, "BoneALandmark1");
    corners.a2 = landmark(all, this->BoneALandmark2, "BoneALandmark2");
    corners.b1 = landmark(all, this->BoneBLandmark1, "BoneBLandmark1");
    corners.b2 = landmark(all, this->BoneBLandmark2, "BoneBLandmark2");
    opt.cornerLabels = { this->BoneALandmark1, this->BoneALandmark2, this->BoneBLandmark1,
      this->BoneBLandmark2 };
  }
  else
  {
    if (!this->ComputeBoneAxes)
    {
      axisA = ligament::Vec3(this->BoneAAxis);
      axisB = ligament::Vec3(this->BoneBAxis);
    }
    const ligament::Vec3 midA = landmark(all, this->BoneAMidLandmark, "BoneAMidLandmark");
    const ligament::Vec3 midB = landmark(all, this->BoneBMidLandmark, "BoneBMidLandmark");
    corners = ligament::cornersFromMidPoints(
      midA, this->BoneAWidth, axisA, midB, this->BoneBWidth, axisB, boneA, boneB);
    const std::string a = this->BoneAMidLandmark, b = this->BoneBMidLandmark;
    opt.cornerLabels = { a + " (end 1)", a + " (end 2)", b + " (end 1)", b + " (end 2)" };
  }

  const ligament::LigamentSheetResult r =
    ligament::buildLigamentSheet(boneA, boneB, corners, opt);
  for (const auto& w : r.warnings)
  {
    this->Warn(w);
  }

  output->ShallowCopy(ligament::vtk::toPolyData(r.sheet));
  vtkNew<vtkIntArray> contact;
  contact->SetName("BoneContact");
  vtkNew<vtkIntArray> vertexId;
  vertexId->SetName("BoneVertexId");
  contact->SetNumberOfTuples(output->GetNumberOfPoints());
  vertexId->SetNumberOfTuples(output->GetNumberOfPoints());
  for (vtkIdType i = 0; i < output->GetNumberOfPoints(); ++i)
  {
    contact->SetValue(i, r.boneContact[static_cast<std::size_t>(i)]);
    vertexId->SetValue(i, r.boneVertexId[static_cast<std::size_t>(i)]);
  }
  output->GetPointData()->AddArray(contact);
  output->GetPointData()->AddArray(vertexId);
  output->GetPointData()->SetActiveScalars("BoneContact");

  vtkFieldData* fd = output->GetFieldData();
  ligament::vtk::addField(fd, "LigamentName", name);
  ligament::vtk::addField(fd, "WidthA", r.widthA);
  ligament::vtk::addField(fd, "WidthB", r.widthB);
  ligament::vtk::addField(fd, "Length", r.length);
  ligament::vtk::addField(fd, "IntraBoneSamples", static_cast<double>(r.intraBoneSamples));
  ligament::vtk::addField(fd, "MaxContactShift", r.maxContactShift);
  ligament::vtk::addField(fd, "ContactVertices",
    std::string(this->ContactVertices == INSERT ? "inserted"
        : this->ContactVertices == SNAP         ? "snapped"
                                                : "projected"));
  ligament::vtk::addField(fd, "BoneAAxis", axisA);
  ligament::vtk::addField(fd, "BoneBAxis", axisB);
  // Outputs 1 and 2: the bones, refined with the contact points as vertices.
  for (int b = 0; b < 2; ++b)
  {
    vtkPolyData* in = vtkPolyData::GetData(inputVector[b], 0);
    vtkPolyData* out = vtkPolyData::GetData(outputVector, b + 1);
    const ligament::RefinedSurface& refined = b == 0 ? r.refinedA : r.refinedB;
    if (this->ContactVertices != INSERT)
    {
      out->ShallowCopy(in);
      continue;
    }
    std::vector<int> contacts;
    for (std::size_t i = 0; i < r.boneContact.size(); ++i)
    {
      if (r.boneContact[i] == b + 1)
      {
        contacts.push_back(r.boneVertexId[i]);
      }
    }
    out->ShallowCopy(ligament::vtk::toRefinedPolyData(in, refined, contacts));
    ligament::vtk::addField(out->GetFieldData(), "InsertedContactVertices",
      static_cast<double>(refined.inserted));
  }
  this->UpdateProgress(1.0);
  return 1;
}
