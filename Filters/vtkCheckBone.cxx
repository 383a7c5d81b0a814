#include "vtkCheckBone.h"

#include "BoneAxis.h"
#include "MeshChecks.h"
#include "MeshConversion.h"

#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkCheckBone);

vtkCheckBone::vtkCheckBone()
{
  this->SetPortTypes({ "vtkPolyData" }, { "vtkPolyData" });
}

void vtkCheckBone::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BoneName: " << this->BoneName << "\n";
}

int vtkCheckBone::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const std::string what = this->BoneName.empty() ? std::string("Bone") : this->BoneName;
  const ligament::TriMesh bone = ligament::vtk::toTriMesh(input, what);
  const ligament::SurfaceReport report = ligament::requireBoneSurface(bone, what, nullptr);
  const ligament::BoneFrame frame = ligament::boneMainAxis(bone);
  output->ShallowCopy(input);
  vtkNew<vtkFieldData> fd;
  fd->DeepCopy(input->GetFieldData());
  output->SetFieldData(fd);
  for (const char* name : { "MaxExtent", "MainAxisLength" })
    fd->RemoveArray(name);
  ligament::vtk::addField(fd, "MaxExtent", report.maxExtent());
  ligament::vtk::addField(fd, "MainAxisLength", frame.length);
  return 1;
}
