#include "vtkShapeModelWriter.h"

#include "ShapeModelVtkUtilities.h"
#include "StatismoIO.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <cmath>
#include <ctime>

vtkStandardNewMacro(vtkShapeModelWriter);

vtkShapeModelWriter::vtkShapeModelWriter() = default;

vtkShapeModelWriter::~vtkShapeModelWriter() = default;

void vtkShapeModelWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "WriteLandmarkFile: " << this->WriteLandmarkFile << "\n";
}

int vtkShapeModelWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

void vtkShapeModelWriter::WriteLigamentData()
{
  const std::string what = "ShapeModelWriter";
  const std::string path = this->RequireFileName(what);
  vtkPolyData* input = vtkPolyData::SafeDownCast(this->GetInput());
  ligament::ShapeModel m;
  if (!ligament::vtk::polyDataToModel(input, what + " input", m))
  {
    throw ligament::InputError(what + ": the input has no field data array Variance (one "
                                      "value per mode) and point arrays Mode0..; connect the "
                                      "output of BuildShapeModel or of a ShapeModelReader");
  }
  ligament::writeStatismoModel(m, path, this->WriteLandmarkFile);
}
