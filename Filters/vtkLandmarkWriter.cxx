#include "vtkLandmarkWriter.h"

#include "LandmarkIO.h"
#include "MeshConversion.h"

#include <vtkAbstractArray.h>
#include <vtkErrorCode.h>
#include <vtkInformation.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkVariant.h>

vtkStandardNewMacro(vtkLandmarkWriter);

vtkLandmarkWriter::vtkLandmarkWriter() = default;

vtkLandmarkWriter::~vtkLandmarkWriter() = default;

void vtkLandmarkWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}

int vtkLandmarkWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

void vtkLandmarkWriter::WriteLigamentData()
{
  const std::string path = this->RequireFileName("LandmarkWriter");
  const ligament::LandmarkFormat format = ligament::landmarkFormatFromPath(path);
  vtkPointSet* input = vtkPointSet::SafeDownCast(this->GetInput());
  if (!input)
  {
    throw ligament::InputError("LandmarkWriter: no input; connect a point set with a "
                               "string point array Label");
  }
  const std::vector<ligament::Vec3> pts = ligament::vtk::toPoints(input, "LandmarkWriter input");
  vtkAbstractArray* labels = input->GetPointData()->GetAbstractArray("Label");
  std::vector<ligament::Landmark> lms(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
  {
    lms[i].position = pts[i];
    lms[i].label = labels ? labels->GetVariantValue(static_cast<vtkIdType>(i)).ToString()
                          : "L" + std::to_string(i);
  }
  ligament::writeLandmarks(path, lms, format);
}
