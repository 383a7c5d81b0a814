#include "vtkTetrahedralizeLigament.h"

#include "FiberField.h"
#include "MeshConversion.h"
#include "Tetrahedralize.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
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

#include <algorithm>
#include <sstream>

vtkStandardNewMacro(vtkTetrahedralizeLigament);

vtkTetrahedralizeLigament::vtkTetrahedralizeLigament()
{
  this->SetPortTypes({ "vtkPolyData" }, { "vtkUnstructuredGrid" });
}

namespace
{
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

int vtkTetrahedralizeLigament::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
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

  ligament::TetrahedralizeOptions opt = this->Options;
  if (vtkDataArray* th = input->GetFieldData()->GetArray("Thickness"))
    if (th->GetNumberOfTuples() > 0 && th->GetComponent(0, 0) > 0)
      opt.thickness = th->GetComponent(0, 0);
  const ligament::TetrahedralizeResult r = ligament::tetrahedralizeSurface(
    surface, labels, opt, this->Progress(0.0, 0.9));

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
  using ligament::vtk::addIntField;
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
  addIntField(fd, "TetrahedraAboveRadiusEdgeBound", static_cast<long long>(r.quality.aboveBound));
  addField(fd, "ShareAboveRadiusEdgeBound", r.quality.shareAboveBound());
  addIntField(fd, "SurfaceRemeshed", r.remeshing.used ? 1 : 0);
  addField(fd, "RemeshEdgeLength", r.remeshing.used ? r.remeshing.edgeLength : this->Options.targetEdgeLength);
  addField(fd, "FirstPassShareAboveBound",
    r.remeshing.tried ? r.remeshing.firstShare : r.quality.shareAboveBound());
  if (r.remeshing.tried && !r.remeshing.used)
  {
    std::ostringstream os;
    os << "TetrahedralizeLigament: " << 100.0 * r.remeshing.firstShare
       << " % of the tetrahedra exceed the radius-edge bound " << this->Options.maxRadiusEdgeRatio
       << "; quality remeshing at " << r.remeshing.edgeLength << " mm did not help ("
       << r.remeshing.note << "); the first mesh is kept";
    this->Warn(os.str());
  }

  // The fibre direction per element, when the labels mark both contact walls.
  const bool hasA = std::find(r.labels.begin(), r.labels.end(), 1) != r.labels.end();
  const bool hasB = std::find(r.labels.begin(), r.labels.end(), 2) != r.labels.end();
  if (this->ComputeFiberDirection && hasA && hasB)
  {
    try
    {
      const ligament::FiberField ff = ligament::fiberField(r.mesh, r.labels,
        "TetrahedralizeLigament fibre direction", this->Progress(0.9, 0.99));
      vtkNew<vtkDoubleArray> fib;
      fib->SetName("FiberDirection");
      fib->SetNumberOfComponents(3);
      fib->SetNumberOfTuples(static_cast<vtkIdType>(ff.direction.size()));
      for (std::size_t e = 0; e < ff.direction.size(); ++e)
        fib->SetTuple(static_cast<vtkIdType>(e), ff.direction[e].data());
      output->GetCellData()->AddArray(fib);
      addField(fd, "FiberLength", ff.meanLength);
    }
    catch (const ligament::InputError& e)
    {
      this->Warn(std::string("no FiberDirection: ") + e.what());
    }
  }
  this->UpdateProgress(1.0);
  return 1;
}
