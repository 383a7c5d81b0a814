#include "vtkLandmarkReader.h"

#include "LandmarkIO.h"
#include "MeshConversion.h"

#include <vtkCellArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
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
  this->SetPortTypes({}, { "vtkPolyData" });
}

vtkLandmarkReader::~vtkLandmarkReader() = default;

int vtkLandmarkReader::CanReadFile(const char* fileName)
{
  return fileName && ligament::isLandmarkFile(fileName) ? 1 : 0;
}

int vtkLandmarkReader::RequestLigamentData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const std::string path =
    this->RequireFileName("LandmarkReader", "a landmark file (.mrk.json, .fcsv, .json, .pp, .csv)");
  const ligament::LandmarkFormat format = ligament::landmarkFormatFromPath(path);
  const std::vector<ligament::Landmark> lms = ligament::readLandmarks(path, format);
  ligament::vtk::LabelledPoints points;
  for (const auto& l : lms)
    points.emplace_back(l.label, l.position);
  output->ShallowCopy(ligament::vtk::landmarksToPolyData(points));
  ligament::vtk::addField(
    output->GetFieldData(), "LandmarkFormat", ligament::landmarkFormatName(format));
  return 1;
}
