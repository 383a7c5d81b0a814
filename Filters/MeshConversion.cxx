#include "MeshConversion.h"

#include <set>

#include <vtkCellArray.h>
#include <vtkVariant.h>
#include <vtkPointSet.h>
#include <vtkAbstractArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkCellArrayIterator.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

namespace ligament
{
namespace vtk
{

std::vector<Vec3> toPoints(vtkPointSet* input, const std::string& what)
{
  if (!input)
  {
    throw InputError(what + " is missing: connect a data set to this input");
  }
  std::vector<Vec3> pts(static_cast<std::size_t>(input->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    input->GetPoint(i, pts[static_cast<std::size_t>(i)].data());
  }
  return pts;
}

TriMesh toTriMesh(vtkPolyData* input, const std::string& what)
{
  if (!input)
  {
    throw InputError(what + " is missing: connect a triangle surface (vtkPolyData) to it");
  }
  TriMesh m;
  m.points = toPoints(input, what);
  const vtkIdType n = input->GetNumberOfPoints();
  auto addPolygon = [&](vtkIdType npts, const vtkIdType* ids) {
    for (vtkIdType k = 1; k + 1 < npts; ++k)
    {
      if (ids[0] < 0 || ids[0] >= n || ids[k] < 0 || ids[k] >= n || ids[k + 1] < 0 ||
        ids[k + 1] >= n)
      {
        throw InputError(what + ": a polygon references a point id outside 0.." +
          std::to_string(n - 1) + "; the file is corrupt");
      }
      m.triangles.push_back(
        { static_cast<int>(ids[0]), static_cast<int>(ids[k]), static_cast<int>(ids[k + 1]) });
    }
  };
  if (vtkCellArray* polys = input->GetPolys())
  {
    auto it = ::vtk::TakeSmartPointer(polys->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType npts;
      const vtkIdType* ids;
      it->GetCurrentCell(npts, ids);
      addPolygon(npts, ids);
    }
  }
  if (vtkCellArray* strips = input->GetStrips())
  {
    auto it = ::vtk::TakeSmartPointer(strips->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType npts;
      const vtkIdType* ids;
      it->GetCurrentCell(npts, ids);
      for (vtkIdType k = 0; k + 2 < npts; ++k)
      {
        const vtkIdType tri[3] = { ids[k], ids[k + 1 + (k % 2)], ids[k + 2 - (k % 2)] };
        addPolygon(3, tri);
      }
    }
  }
  return m;
}

vtkSmartPointer<vtkPolyData> toPolyData(const TriMesh& mesh)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
  {
    pts->SetPoint(static_cast<vtkIdType>(i), mesh.points[i].data());
  }
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()),
    static_cast<vtkIdType>(3 * mesh.triangles.size()));
  for (const auto& t : mesh.triangles)
  {
    const vtkIdType ids[3] = { t[0], t[1], t[2] };
    polys->InsertNextCell(3, ids);
  }
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  return pd;
}

vtkSmartPointer<vtkPolyData> toRefinedPolyData(
  vtkPolyData* input, const RefinedSurface& refined, const std::vector<int>& contacts)
{
  auto out = toPolyData(refined.mesh);
  const vtkIdType n0 = input->GetNumberOfPoints();
  vtkPointData* in = input->GetPointData();
  vtkPointData* pd = out->GetPointData();
  pd->InterpolateAllocate(in, out->GetNumberOfPoints());
  for (vtkIdType i = 0; i < n0; ++i)
  {
    pd->CopyData(in, i, i);
  }
  vtkNew<vtkIdList> corners;
  corners->SetNumberOfIds(3);
  for (std::size_t k = 0; k < refined.newVertexCorners.size(); ++k)
  {
    double w[3];
    for (int c = 0; c < 3; ++c)
    {
      corners->SetId(c, refined.newVertexCorners[k][static_cast<std::size_t>(c)]);
      w[c] = refined.newVertexWeights[k][static_cast<std::size_t>(c)];
    }
    pd->InterpolatePoint(in, n0 + static_cast<vtkIdType>(k), corners, w);
  }
  // Cell data: each triangle from the input triangle it is part of (the input's polygons are
  // its cells when it has only triangles, as the bones here; otherwise none is copied).
  bool trianglesOnly = input->GetNumberOfCells() == input->GetNumberOfPolys();
  if (trianglesOnly && input->GetPolys())
  {
    trianglesOnly = input->GetPolys()->GetMaxCellSize() == 3;
  }
  if (trianglesOnly && input->GetCellData()->GetNumberOfArrays() > 0)
  {
    vtkCellData* cd = out->GetCellData();
    cd->CopyAllocate(input->GetCellData(), out->GetNumberOfCells());
    for (std::size_t t = 0; t < refined.parentTriangle.size(); ++t)
    {
      cd->CopyData(input->GetCellData(), refined.parentTriangle[t], static_cast<vtkIdType>(t));
    }
  }
  vtkSmartPointer<vtkIntArray> contact = vtkIntArray::SafeDownCast(pd->GetArray("LigamentContact"));
  if (!contact)
  {
    contact = vtkSmartPointer<vtkIntArray>::New();
    contact->SetName("LigamentContact");
    contact->SetNumberOfTuples(out->GetNumberOfPoints());
    contact->FillValue(0);
    pd->AddArray(contact);
  }
  for (std::size_t k = 0; k < refined.newVertexCorners.size(); ++k)
  {
    contact->SetValue(n0 + static_cast<vtkIdType>(k), 0); // not interpolated
  }
  for (const int id : contacts)
  {
    contact->SetValue(id, 1);
  }
  out->GetFieldData()->ShallowCopy(input->GetFieldData());
  return out;
}

vtkSmartPointer<vtkUnstructuredGrid> toUnstructuredGrid(const TetMesh& mesh)
{
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
  {
    pts->SetPoint(static_cast<vtkIdType>(i), mesh.points[i].data());
  }
  ug->SetPoints(pts);
  ug->Allocate(static_cast<vtkIdType>(mesh.tets.size()));
  for (const auto& t : mesh.tets)
  {
    const vtkIdType ids[4] = { t[0], t[1], t[2], t[3] };
    ug->InsertNextCell(VTK_TETRA, 4, ids);
  }
  return ug;
}

void addField(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(1);
  a->SetValue(0, value);
  fd->AddArray(a);
}

void addField(vtkFieldData* fd, const char* name, const std::string& value)
{
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(1);
  a->SetValue(0, value);
  fd->AddArray(a);
}

int requestWholeInputs(
  vtkAlgorithm* self, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int piece = outInfo && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  const int pieces =
    outInfo && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  for (int port = 0; port < self->GetNumberOfInputPorts(); ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* in = inputVector[port]->GetInformationObject(c);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece == 0 ? 0 : piece);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), piece == 0 ? 1 : pieces);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
  return 1;
}

bool isSecondaryPiece(vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  return outInfo && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0;
}

void addField(vtkFieldData* fd, const char* name, const Vec3& value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->InsertNextTuple(value.data());
  fd->AddArray(a);
}

vtkSmartPointer<vtkPolyData> landmarksToPolyData(const LabelledPoints& landmarks)
{
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkStringArray> labels;
  labels->SetName("Label");
  for (const auto& [label, p] : landmarks)
  {
    const vtkIdType id = pts->InsertNextPoint(p.data());
    verts->InsertNextCell(1, &id);
    labels->InsertNextValue(label);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetVerts(verts);
  pd->GetPointData()->AddArray(labels);
  return pd;
}

LabelledPoints labelledPoints(vtkPointSet* ps, const std::string& what)
{
  LabelledPoints out;
  if (!ps || ps->GetNumberOfPoints() == 0)
  {
    return out;
  }
  vtkAbstractArray* labels = ps->GetPointData()->GetAbstractArray("Label");
  if (!labels)
  {
    throw InputError(what + " has no point array 'Label'; name each landmark point with a "
                            "string point array called Label");
  }
  std::set<std::string> seen;
  for (vtkIdType i = 0; i < ps->GetNumberOfPoints(); ++i)
  {
    const std::string label = labels->GetVariantValue(i).ToString();
    if (!seen.insert(label).second)
    {
      throw InputError(what + ": landmark label '" + label + "' appears more than once; labels "
                              "must be unique in each set");
    }
    Vec3 p;
    ps->GetPoint(i, p.data());
    out.emplace_back(label, p);
  }
  return out;
}

void addIntField(vtkFieldData* fd, const char* name, long long value)
{
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(1);
  a->SetValue(0, static_cast<int>(value));
  fd->AddArray(a);
}

bool readField(vtkFieldData* fd, const char* name, Vec3& value)
{
  vtkDataArray* a = fd ? fd->GetArray(name) : nullptr;
  if (!a || a->GetNumberOfComponents() != 3 || a->GetNumberOfTuples() != 1)
  {
    return false;
  }
  const Vec3 v(a->GetComponent(0, 0), a->GetComponent(0, 1), a->GetComponent(0, 2));
  if (!v.allFinite())
  {
    return false;
  }
  value = v;
  return true;
}

ProgressFn progressOf(vtkAlgorithm* self, double from, double to)
{
  return [self, from, to](double f) {
    self->UpdateProgress(from + (to - from) * f);
    if (self->GetAbortExecute())
    {
      self->SetAbortExecute(0); // honoured: the next run starts afresh
      throw AlgorithmError(std::string(self->GetClassName()) + ": aborted by the user");
    }
  };
}

} // namespace vtk
} // namespace ligament
