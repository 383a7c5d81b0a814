#include "vtkLandmarkReader.h"

#include "LandmarkIO.h"
#include "MeshConversion.h"

#include <vtkCellArray.h>
#include <vtkFieldData.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

vtkStandardNewMacro(vtkLandmarkReader);

vtkLandmarkReader::vtkLandmarkReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkLandmarkReader::~vtkLandmarkReader()
{
  this->SetFileName(nullptr);
}

void vtkLandmarkReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}

int vtkLandmarkReader::CanReadFile(const char* fileName)
{
  return fileName && ligament::isLandmarkFile(fileName) ? 1 : 0;
}

int vtkLandmarkReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // piece 0 holds all landmarks
    }
    if (!this->FileName || !*this->FileName)
    {
      throw ligament::InputError("LandmarkReader: no FileName set; choose a landmark file "
                                 "(.mrk.json, .fcsv, .json, .pp, .csv)");
    }
    const ligament::LandmarkFormat format = ligament::landmarkFormatFromPath(this->FileName);
    const std::vector<ligament::Landmark> lms = ligament::readLandmarks(this->FileName, format);
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkStringArray> labels;
    labels->SetName("Label");
    for (std::size_t i = 0; i < lms.size(); ++i)
    {
      pts->InsertNextPoint(lms[i].position.data());
      const vtkIdType id = static_cast<vtkIdType>(i);
      verts->InsertNextCell(1, &id);
      labels->InsertNextValue(lms[i].label);
    }
    output->SetPoints(pts);
    output->SetVerts(verts);
    output->GetPointData()->AddArray(labels);
    ligament::vtk::addField(
      output->GetFieldData(), "LandmarkFormat", ligament::landmarkFormatName(format));
    return 1;
  });
}
