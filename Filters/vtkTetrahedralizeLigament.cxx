#include "vtkTetrahedralizeLigament.h"

#include "MeshConversion.h"
#include "Tetrahedralize.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

vtkStandardNewMacro(vtkTetrahedralizeLigament);

namespace
{
void addIntField(vtkFieldData* fd, const char* name, long long value)
{
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(1);
  a->SetValue(0, static_cast<int>(value));
  fd->AddArray(a);
}

bool isIntegral(vtkDataArray* a)
{
  switch (a->GetDataType())
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
    case VTK_INT:
    case VTK_UNSIGNED_INT:
    case VTK_LONG:
    case VTK_UNSIGNED_LONG:
    case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG:
    case VTK_ID_TYPE:
      return true;
    default:
      return false;
  }
}

std::vector<int> intValues(vtkDataArray* a)
{
  std::vector<int> v(static_cast<std::size_t>(a->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    v[static_cast<std::size_t>(i)] = static_cast<int>(a->GetComponent(i, 0));
  return v;
}
} // namespace

void vtkTetrahedralizeLigament::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaxRadiusEdgeRatio: " << this->MaxRadiusEdgeRatio << "\n";
  os << indent << "MinDihedralAngle: " << this->MinDihedralAngle << " deg\n";
  os << indent << "MaxVolume: " << this->MaxVolume << " mm^3\n";
  os << indent << "PreserveBoundary: " << this->PreserveBoundary << "\n";
  os << indent << "TargetEdgeLength: " << this->TargetEdgeLength << " mm\n";
  os << indent << "LabelArrayName: " << this->LabelArrayName << "\n";
}

int vtkTetrahedralizeLigament::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkTetrahedralizeLigament::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

int vtkTetrahedralizeLigament::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
    vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
    const ligament::TriMesh surface =
      ligament::vtk::toTriMesh(input, "TetrahedralizeLigament input surface");

    std::vector<int> labels;
    vtkDataArray* labelArray = this->LabelArrayName.empty()
      ? nullptr
      : input->GetPointData()->GetArray(this->LabelArrayName.c_str());
    if (labelArray && labelArray->GetNumberOfComponents() == 1 && isIntegral(labelArray))
      labels = intValues(labelArray);

    ligament::TetrahedralizeOptions opt;
    opt.maxRadiusEdgeRatio = this->MaxRadiusEdgeRatio;
    opt.minDihedralAngle = this->MinDihedralAngle;
    opt.maxVolume = this->MaxVolume;
    opt.preserveBoundary = this->PreserveBoundary;
    opt.targetEdgeLength = this->TargetEdgeLength;
    const ligament::TetrahedralizeResult r = ligament::tetrahedralizeSurface(
      surface, labels, opt, ligament::vtk::progressOf(this, 0.0, 0.95));

    output->ShallowCopy(ligament::vtk::toUnstructuredGrid(r.mesh));
    const vtkIdType n = output->GetNumberOfPoints();
    // Integer point arrays: values at input vertices, common value on labelled simplices.
    vtkPointData* inPD = input->GetPointData();
    for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* src = inPD->GetArray(a);
      if (!src || !src->GetName() || !isIntegral(src) || src->GetNumberOfComponents() != 1)
        continue;
      const bool isLabel = this->LabelArrayName == src->GetName();
      const std::vector<int> carried = ligament::carryValues(r.origin, intValues(src), isLabel ? 0 : -1);
      auto dst = vtkSmartPointer<vtkDataArray>::Take(src->NewInstance());
      dst->SetName(src->GetName());
      dst->SetNumberOfComponents(1);
      dst->SetNumberOfTuples(n);
      for (vtkIdType i = 0; i < n; ++i)
        dst->SetComponent(i, 0, carried[static_cast<std::size_t>(i)]);
      output->GetPointData()->AddArray(dst);
    }
    vtkNew<vtkIntArray> sourceId;
    sourceId->SetName("SurfacePointId");
    sourceId->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
      sourceId->SetValue(i, r.origin[static_cast<std::size_t>(i)].vertex);
    output->GetPointData()->AddArray(sourceId);

    vtkFieldData* fd = output->GetFieldData();
    fd->ShallowCopy(input->GetFieldData());
    using ligament::vtk::addField;
    addField(fd, "MinRadiusEdgeRatio", r.quality.minRadiusEdgeRatio);
    addField(fd, "MaxRadiusEdgeRatio", r.quality.maxRadiusEdgeRatio);
    addField(fd, "MinDihedralAngle", r.quality.minDihedralAngle);
    addField(fd, "MaxDihedralAngle", r.quality.maxDihedralAngle);
    addField(fd, "Volume", r.quality.volume);
    addField(fd, "SurfaceVolume", r.surfaceVolume);
    addIntField(fd, "NumberOfTetrahedra", static_cast<long long>(r.mesh.tets.size()));
    addIntField(fd, "InvertedTetrahedra", static_cast<long long>(r.quality.inverted));
    addIntField(fd, "NumberOfSteinerPoints", static_cast<long long>(r.steinerPoints));
    addField(fd, "TetGenSwitches", r.switches);
    this->UpdateProgress(1.0);
    return 1;
  });
}
