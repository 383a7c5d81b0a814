#include "vtkExtrudeLigament.h"

#include "Extrusion.h"
#include "LigamentSheet.h"
#include "MeshChecks.h"
#include "MeshConversion.h"

#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <memory>

vtkStandardNewMacro(vtkExtrudeLigament);

vtkExtrudeLigament::vtkExtrudeLigament()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPolyData?", "vtkPolyData?" },
    { "vtkPolyData", "vtkPolyData", "vtkPolyData" });
}

int vtkExtrudeLigament::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const ligament::TriMesh sheet = ligament::vtk::toTriMesh(input, "ExtrudeLigament input sheet");

  ligament::ExtrusionOptions opt = this->Options;
  // Optional bones (ports 1 and 2): conform the solid to them.
  auto optional = [&](int port) -> vtkPolyData* {
    return inputVector[port]->GetNumberOfInformationObjects() > 0
      ? vtkPolyData::GetData(inputVector[port], 0)
      : nullptr;
  };
  vtkPolyData* inA = optional(1);
  vtkPolyData* inB = optional(2);
  if ((inA == nullptr) != (inB == nullptr))
  {
    throw ligament::InputError("ExtrudeLigament: connect both bones (BoneA and BoneB, for "
                               "example Ligament Sheet's outputs 1 and 2) or neither");
  }
  std::unique_ptr<ligament::Bone> boneA, boneB;
  if (inA)
  {
    boneA = std::make_unique<ligament::Bone>(ligament::vtk::toTriMesh(inA, "BoneA"), "BoneA");
    boneB = std::make_unique<ligament::Bone>(ligament::vtk::toTriMesh(inB, "BoneB"), "BoneB");
    vtkIntArray* contact = vtkIntArray::SafeDownCast(input->GetPointData()->GetArray("BoneContact"));
    if (!contact || contact->GetNumberOfTuples() != input->GetNumberOfPoints())
    {
      throw ligament::InputError("ExtrudeLigament: with bones, the sheet needs its integer "
                                 "point array BoneContact (Ligament Sheet's output)");
    }
    opt.boneA = boneA.get();
    opt.boneB = boneB.get();
    opt.contact.resize(static_cast<std::size_t>(input->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
    {
      opt.contact[static_cast<std::size_t>(i)] = contact->GetValue(i);
    }
  }
  this->UpdateProgress(0.1);
  const ligament::ExtrudedSolid solid = ligament::extrudeSheet(sheet, opt);

  output->ShallowCopy(ligament::vtk::toPolyData(solid.surface));
  // Carry the sheet's point arrays to both layers.
  vtkNew<vtkIdList> from;
  vtkNew<vtkIdList> to;
  for (std::size_t i = 0; i < solid.sourceVertex.size(); ++i)
  {
    from->InsertNextId(solid.sourceVertex[i]);
    to->InsertNextId(static_cast<vtkIdType>(i));
  }
  output->GetPointData()->CopyAllocate(input->GetPointData(), output->GetNumberOfPoints());
  output->GetPointData()->CopyData(input->GetPointData(), from, to);
  vtkNew<vtkIntArray> layer;
  layer->SetName("Layer");
  layer->SetNumberOfTuples(output->GetNumberOfPoints());
  for (std::size_t i = 0; i < solid.layer.size(); ++i)
  {
    layer->SetValue(static_cast<vtkIdType>(i), solid.layer[i]);
  }
  output->GetPointData()->AddArray(layer);
  if (inA)
  {
    // The contact vertices: the sheet's own and the footprints lie on their bone (with their
    // vertex of the output bones); the others (no footprint laid there) are not in contact.
    vtkIntArray* ids = vtkIntArray::SafeDownCast(output->GetPointData()->GetArray("BoneVertexId"));
    vtkIntArray* contact = vtkIntArray::SafeDownCast(output->GetPointData()->GetArray("BoneContact"));
    for (std::size_t i = 0; i < solid.footprintVertexId.size(); ++i)
    {
      const vtkIdType v = static_cast<vtkIdType>(i);
      if (opt.contact[static_cast<std::size_t>(solid.sourceVertex[i])] == 0)
      {
        continue;
      }
      if (!solid.contactOnBone[i])
      {
        if (ids)
          ids->SetValue(v, -1);
        if (contact)
          contact->SetValue(v, 0);
      }
      else if (ids && solid.footprintVertexId[i] >= 0)
      {
        ids->SetValue(v, solid.footprintVertexId[i]);
      }
    }
  }
  for (int b = 0; b < 2; ++b)
  {
    vtkPolyData* in = b == 0 ? inA : inB;
    vtkPolyData* out = vtkPolyData::GetData(outputVector, b + 1);
    if (!in)
    {
      out->Initialize();
      continue;
    }
    std::vector<int> footprint;
    for (std::size_t i = 0; i < solid.footprintVertexId.size(); ++i)
    {
      if (solid.footprintVertexId[i] >= 0 &&
        opt.contact[static_cast<std::size_t>(solid.sourceVertex[i])] == b + 1)
      {
        footprint.push_back(solid.footprintVertexId[i]);
      }
    }
    out->ShallowCopy(ligament::vtk::toRefinedPolyData(in, b == 0 ? solid.refinedA : solid.refinedB, footprint));
  }

  output->GetFieldData()->ShallowCopy(input->GetFieldData());
  ligament::vtk::addField(output->GetFieldData(), "Thickness", this->Options.thickness);
  ligament::vtk::addField(output->GetFieldData(), "SheetArea", ligament::surfaceArea(sheet));
  ligament::vtk::addField(output->GetFieldData(), "Volume", ligament::signedVolume(solid.surface));
  ligament::vtk::addField(output->GetFieldData(), "MeasuredThickness", solid.thicknessMedian);
  ligament::vtk::addField(output->GetFieldData(), "MinThickness", solid.thicknessMin);
  ligament::vtk::addField(output->GetFieldData(), "MaxThickness", solid.thicknessMax);
  if (inA)
  {
    ligament::vtk::addField(output->GetFieldData(), "Footprint", solid.footprint ? 1.0 : 0.0);
    ligament::vtk::addField(output->GetFieldData(), "MovedOntoBone", static_cast<double>(solid.movedOntoBone));
  }
  this->UpdateProgress(1.0);
  return 1;
}
