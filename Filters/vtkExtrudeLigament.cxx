#include "vtkExtrudeLigament.h"

#include "Extrusion.h"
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

vtkStandardNewMacro(vtkExtrudeLigament);

void vtkExtrudeLigament::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Thickness: " << this->Thickness << " mm\n";
  os << indent << "Centered: " << this->Centered << "\n";
}

int vtkExtrudeLigament::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

int vtkExtrudeLigament::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    const ligament::TriMesh sheet = ligament::vtk::toTriMesh(input, "ExtrudeLigament input sheet");

    ligament::ExtrusionOptions opt;
    opt.thickness = this->Thickness;
    opt.centered = this->Centered;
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

    output->GetFieldData()->ShallowCopy(input->GetFieldData());
    ligament::vtk::addField(output->GetFieldData(), "Thickness", this->Thickness);
    ligament::vtk::addField(output->GetFieldData(), "SheetArea", ligament::surfaceArea(sheet));
    ligament::vtk::addField(output->GetFieldData(), "Volume", ligament::signedVolume(solid.surface));
    this->UpdateProgress(1.0);
    return 1;
  });
}
