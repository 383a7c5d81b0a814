#include "vtkPrepareBone.h"

#include "BonePreparation.h"
#include "MeshConversion.h"

#include <vtkAbstractArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

vtkStandardNewMacro(vtkPrepareBone);

vtkPrepareBone::vtkPrepareBone()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPointSet?", "vtkPolyData?" }, { "vtkPolyData" });
  const ligament::PreparationOptions d;
  this->BoneType = static_cast<int>(d.units.type);
  this->Units = static_cast<int>(d.units.mode);
  this->ScaleFactor = d.units.scale;
  this->FillHoles = static_cast<int>(d.repair.fillHoles);
  this->RemoveSmallComponents = d.repair.removeSmallComponents;
  this->RemoveSpikes = d.repair.removeSpikes;
  this->SpikeFactor = d.repair.spikeFactor;
  this->ResolutionMethod = static_cast<int>(d.resolution.method);
  this->TargetVertices = d.resolution.targetVertices;
  this->TargetEdgeLength = d.resolution.targetEdgeLength;
  this->RemeshingIterations = d.resolution.iterations;
  this->Tolerance = d.resolution.tolerance;
  this->DistalEnd = static_cast<int>(d.anatomy.distal);
  this->Side = static_cast<int>(d.anatomy.side);
  this->SideRatioThreshold = d.anatomy.sideRatioThreshold;
}

vtkPrepareBone::~vtkPrepareBone() = default;

void vtkPrepareBone::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BoneType: " << this->BoneType << "\n"
     << indent << "ExpectedLengthRange: " << this->ExpectedLengthRange[0] << " "
     << this->ExpectedLengthRange[1] << "\n"
     << indent << "Units: " << this->Units << "\n"
     << indent << "ScaleFactor: " << this->ScaleFactor << "\n"
     << indent << "FillHoles: " << this->FillHoles << "\n"
     << indent << "RemoveSmallComponents: " << this->RemoveSmallComponents << "\n"
     << indent << "RemoveSpikes: " << this->RemoveSpikes << "\n"
     << indent << "SpikeFactor: " << this->SpikeFactor << "\n"
     << indent << "ResolutionMethod: " << this->ResolutionMethod << "\n"
     << indent << "TargetVertices: " << this->TargetVertices << "\n"
     << indent << "TargetEdgeLength: " << this->TargetEdgeLength << "\n"
     << indent << "RemeshingIterations: " << this->RemeshingIterations << "\n"
     << indent << "Tolerance: " << this->Tolerance << "\n"
     << indent << "DistalEnd: " << this->DistalEnd << "\n"
     << indent << "DistalHint: " << this->DistalHint[0] << " " << this->DistalHint[1] << " "
     << this->DistalHint[2] << "\n"
     << indent << "DistalLandmark: " << this->DistalLandmark << "\n"
     << indent << "Side: " << this->Side << "\n"
     << indent << "ReferenceSide: " << this->ReferenceSide << "\n"
     << indent << "SideRatioThreshold: " << this->SideRatioThreshold << "\n";
}

namespace
{
/// The point labelled `label` in a landmark set (string point array `Label`).
ligament::Vec3 labelledPoint(vtkPointSet* landmarks, const std::string& label)
{
  if (label.empty())
  {
    throw ligament::InputError("PrepareBone: DistalEnd is 'Nearer to a landmark' but "
      "DistalLandmark is empty; give the label of a landmark near the distal end");
  }
  if (!landmarks)
  {
    throw ligament::InputError("PrepareBone: DistalEnd is 'Nearer to a landmark' but no "
      "Landmarks input is connected");
  }
  auto* labels = vtkStringArray::SafeDownCast(landmarks->GetPointData()->GetAbstractArray("Label"));
  if (!labels)
  {
    throw ligament::InputError("PrepareBone: the Landmarks input has no string point array 'Label'");
  }
  std::string present;
  for (vtkIdType i = 0; i < labels->GetNumberOfValues() && i < landmarks->GetNumberOfPoints(); ++i)
  {
    if (labels->GetValue(i) == label)
    {
      double p[3];
      landmarks->GetPoint(i, p);
      return ligament::Vec3(p);
    }
    present += (present.empty() ? "" : ", ") + labels->GetValue(i);
  }
  throw ligament::InputError("PrepareBone: no landmark labelled '" + label +
    "' in Landmarks (labels present: " + (present.empty() ? "none" : present) + ")");
}
/// The side of the Reference input: given, or its field data Side ("left"/"right").
ligament::BoneSide referenceSideOf(vtkPolyData* reference, int choice)
{
  if (choice == vtkPrepareBone::REFERENCE_LEFT)
  {
    return ligament::BoneSide::Left;
  }
  if (choice == vtkPrepareBone::REFERENCE_RIGHT)
  {
    return ligament::BoneSide::Right;
  }
  vtkAbstractArray* a = reference->GetFieldData()->GetAbstractArray("Side");
  const std::string side =
    a && a->GetNumberOfValues() > 0 ? a->GetVariantValue(0).ToString() : std::string();
  if (side == "left")
  {
    return ligament::BoneSide::Left;
  }
  if (side == "right")
  {
    return ligament::BoneSide::Right;
  }
  throw ligament::InputError("PrepareBone: ReferenceSide is 'from the Reference's field data' "
    "but the Reference input has " + (a ? "Side '" + side + "'" : std::string("no field data Side")) +
    "; set ReferenceSide to Left or Right (the side of the Reference bone)");
}
} // namespace

int vtkPrepareBone::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  this->UpdateProgress(0.0);
  const ligament::TriMesh bone =
    ligament::vtk::toTriMesh(vtkPolyData::GetData(inputVector[0], 0), "Bone");

  ligament::PreparationOptions opt;
  opt.units.type = static_cast<ligament::BoneType>(this->BoneType);
  opt.units.genericRange = { this->ExpectedLengthRange[0], this->ExpectedLengthRange[1] };
  opt.units.mode = static_cast<ligament::UnitMode>(this->Units);
  opt.units.scale = this->ScaleFactor;
  opt.repair.fillHoles = static_cast<ligament::HoleFilling>(this->FillHoles);
  opt.repair.removeSmallComponents = this->RemoveSmallComponents;
  opt.repair.removeSpikes = this->RemoveSpikes;
  opt.repair.spikeFactor = this->SpikeFactor;
  opt.resolution.method = static_cast<ligament::ResolutionMethod>(this->ResolutionMethod);
  opt.resolution.targetVertices = this->TargetVertices;
  opt.resolution.targetEdgeLength = this->TargetEdgeLength;
  opt.resolution.iterations = this->RemeshingIterations;
  opt.resolution.tolerance = this->Tolerance;
  opt.anatomy.side = static_cast<ligament::BoneSide>(this->Side);
  if (this->DistalEnd == NEARER_LANDMARK)
  {
    opt.anatomy.distal = ligament::DistalEndChoice::NearerHint;
    opt.anatomy.distalHint =
      labelledPoint(vtkPointSet::GetData(inputVector[1], 0), this->DistalLandmark);
  }
  else
  {
    opt.anatomy.distal = static_cast<ligament::DistalEndChoice>(this->DistalEnd);
    opt.anatomy.distalHint = ligament::Vec3(this->DistalHint);
  }
  vtkPolyData* referenceData =
    inputVector[2]->GetNumberOfInformationObjects() > 0 ? vtkPolyData::GetData(inputVector[2], 0) : nullptr;
  ligament::TriMesh reference;
  if (referenceData)
  {
    reference = ligament::vtk::toTriMesh(referenceData, "Reference");
    opt.anatomy.sideReference = &reference;
    opt.anatomy.referenceSide = referenceSideOf(referenceData, this->ReferenceSide);
    opt.anatomy.sideRatioThreshold = this->SideRatioThreshold;
  }
  if (!(this->SpikeFactor > 1))
  {
    throw ligament::InputError("PrepareBone: SpikeFactor must be above 1, got " +
      std::to_string(this->SpikeFactor));
  }

  ligament::PreparationReport r;
  const ligament::TriMesh prepared =
    ligament::prepareBone(bone, opt, r, ligament::vtk::progressOf(this, 0.05, 0.95));
  for (const auto& w : r.warnings)
  {
    this->Warn(w);
  }
  vtkOutputWindowDisplayText(("PrepareBone:\n" + r.summary()).c_str());

  output->ShallowCopy(ligament::vtk::toPolyData(prepared));
  vtkFieldData* fd = output->GetFieldData();
  using ligament::vtk::addField;
  addField(fd, "BoneType", std::string(ligament::boneTypeName(opt.units.type)));
  addField(fd, "Units", r.units.unit);
  addField(fd, "UnitScale", r.units.scale);
  addField(fd, "UnitReason", r.units.reason);
  addField(fd, "InputPoints", static_cast<double>(r.inputPoints));
  addField(fd, "InputTriangles", static_cast<double>(r.inputTriangles));
  addField(fd, "MergedPoints", static_cast<double>(r.repair.mergedPoints));
  addField(fd, "DegenerateFaces", static_cast<double>(r.repair.degenerateFaces));
  addField(fd, "DuplicateFaces", static_cast<double>(r.repair.duplicateFaces));
  addField(fd, "NonManifoldSplits", static_cast<double>(r.repair.nonManifoldSplits));
  addField(fd, "StitchedEdges", static_cast<double>(r.repair.stitchedEdges));
  addField(fd, "RemovedComponents", static_cast<double>(r.repair.removedComponents));
  addField(fd, "Spikes", static_cast<double>(r.repair.spikes));
  addField(fd, "ReorientedComponents", static_cast<double>(r.repair.reorientedComponents));
  addField(fd, "HolesFilled", static_cast<double>(r.repair.holesFilled));
  addField(fd, "HolesLeft", static_cast<double>(r.repair.holesLeft));
  addField(fd, "Cuts", static_cast<double>(r.repair.cuts));
  addField(fd, "CutsFilled", static_cast<double>(r.repair.cutsFilled));
  addField(fd, "SelfIntersections", static_cast<double>(r.repair.selfIntersections));
  addField(fd, "ResolutionMethod", r.resolution.method);
  addField(fd, "TargetEdgeLength", r.resolution.edgeLength);
  addField(fd, "HausdorffDistance", r.resolution.hausdorff);
  addField(fd, "MeanDistance", r.resolution.meanDistance);
  addField(fd, "BoneLength", r.anatomy.length);
  addField(fd, "LengthAxis", r.anatomy.axis);
  addField(fd, "LengthAxisMethod", r.anatomy.axisMethod);
  addField(fd, "PartialBone", r.anatomy.partial ? 1.0 : 0.0);
  addField(fd, "DistalEndMethod", r.anatomy.distalMethod);
  addField(fd, "DistalEndReason", r.anatomy.distalReason);
  if (r.anatomy.distalKnown)
  {
    addField(fd, "DistalEnd", r.anatomy.distalEnd);
    addField(fd, "ProximalEnd", r.anatomy.proximalEnd);
  }
  addField(fd, "Side", std::string(ligament::boneSideName(r.anatomy.side)));
  addField(fd, "SideMethod", r.anatomy.sideMethod);
  if (r.anatomy.sideCompared)
  {
    const ligament::SideDecision& sd = r.anatomy.sideDecision;
    addField(fd, "ReferenceSide", std::string(ligament::boneSideName(opt.anatomy.referenceSide)));
    addField(fd, "SideRMSDirect", sd.rmsDirect);
    addField(fd, "SideRMSMirrored", sd.rmsMirrored);
    addField(fd, "SideRatio", sd.ratio);
    addField(fd, "SideRatioThreshold", sd.minRatio);
    addField(fd, "SideFromReference", std::string(sd.determined ? ligament::boneSideName(sd.side) : "undetermined"));
  }
  addField(fd, "BoundaryEdges", static_cast<double>(r.boundaryEdges));
  addField(fd, "Closed", r.closed ? 1.0 : 0.0);
  addField(fd, "Area", r.area);
  if (r.closed)
  {
    addField(fd, "Volume", r.volume);
  }
  addField(fd, "PreparationSummary", r.summary());
  this->UpdateProgress(1.0);
  return 1;
}
