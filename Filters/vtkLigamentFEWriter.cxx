#include "vtkLigamentFEWriter.h"

#include "FEExport.h"
#include "MeshConversion.h"

#include <vtkAbstractArray.h>
#include <vtkCellData.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkErrorCode.h>

namespace
{
std::string fieldString(vtkFieldData* fd, const char* name)
{
  if (!fd)
    return {};
  vtkStringArray* a = vtkStringArray::SafeDownCast(fd->GetAbstractArray(name));
  return (a && a->GetNumberOfValues() > 0) ? a->GetValue(0) : std::string();
}

ligament::TetMesh toTetMesh(vtkUnstructuredGrid* ug, const std::string& what)
{
  if (!ug)
    throw ligament::InputError(what + ": no input; connect a tetrahedral mesh (Tetrahedralize "
                                      "Ligament output)");
  ligament::TetMesh m;
  m.points.resize(static_cast<std::size_t>(ug->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < ug->GetNumberOfPoints(); ++i)
    ug->GetPoint(i, m.points[static_cast<std::size_t>(i)].data());
  vtkCellArray* cells = ug->GetCells();
  if (!cells)
    return m;
  m.tets.reserve(static_cast<std::size_t>(ug->GetNumberOfCells()));
  vtkIdType other = 0;
  auto it = ::vtk::TakeSmartPointer(cells->NewIterator());
  vtkIdType c = 0;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++c)
  {
    vtkIdType npts;
    const vtkIdType* ids;
    it->GetCurrentCell(npts, ids);
    if (ug->GetCellType(c) != VTK_TETRA || npts != 4)
    {
      ++other;
      continue;
    }
    m.tets.push_back({ static_cast<int>(ids[0]), static_cast<int>(ids[1]),
      static_cast<int>(ids[2]), static_cast<int>(ids[3]) });
  }
  if (other > 0)
    throw ligament::InputError(what + ": the input has " + std::to_string(other) +
      " cells that are not linear tetrahedra; only VTK_TETRA meshes (Tetrahedralize Ligament "
      "output) can be exported");
  return m;
}
} // namespace

vtkLigamentFEWriter::vtkLigamentFEWriter() = default;
vtkLigamentFEWriter::~vtkLigamentFEWriter() = default;

int vtkLigamentFEWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

void vtkLigamentFEWriter::WriteLigamentData()
{
  const std::string what = this->Format() == 0 ? "FEBio writer" : "Abaqus writer";
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  const ligament::TetMesh mesh = toTetMesh(input, what);
  vtkFieldData* fd = input->GetFieldData();

  std::vector<int> labels;
  vtkDataArray* a = this->LabelArrayName.empty()
    ? nullptr
    : input->GetPointData()->GetArray(this->LabelArrayName.c_str());
  if (a)
  {
    labels.resize(static_cast<std::size_t>(a->GetNumberOfTuples()));
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      labels[static_cast<std::size_t>(i)] = static_cast<int>(a->GetComponent(i, 0));
  }
  auto pick = [&](const std::string& prop, const char* field, const char* fallback) {
    if (!prop.empty())
      return prop;
    const std::string f = fieldString(fd, field);
    return f.empty() ? std::string(fallback) : f;
  };
  const std::string boneA = pick(this->BoneAName, "BoneAName", "BoneA");
  const std::string boneB = pick(this->BoneBName, "BoneBName", "BoneB");
  const std::vector<ligament::FENodeSet> sets =
    ligament::labelNodeSets(labels, { boneA + "_contact", boneB + "_contact" });

  ligament::FEExportOptions opt;
  opt.partName = pick(this->PartName, "LigamentName", "Ligament");
  opt.surfaceName = this->SurfaceName.empty() ? std::string("OuterSurface") : this->SurfaceName;
  const std::string path = this->FileName ? this->FileName : "";
  ligament::FEStaticModel model;
  if (this->FEModel == 1)
  {
    const std::string why = what + " (FEModel static, " + opt.partName + ")";
    if (!a)
      throw ligament::InputError(why + ": the mesh has no point array '" +
        this->LabelArrayName + "' of bone-contact labels (1 bone A, 2 bone B); a complete "
        "model needs them for its boundary conditions and fibre direction; tetrahedralize a "
        "LigamentSheet solid, or set FEModel to Mesh");
    std::vector<ligament::Vec3> fibers;
    vtkDataArray* fa = input->GetCellData()->GetArray("FiberDirection");
    if (fa && fa->GetNumberOfComponents() == 3 &&
      fa->GetNumberOfTuples() == input->GetNumberOfCells())
    {
      fibers.resize(static_cast<std::size_t>(fa->GetNumberOfTuples()));
      for (vtkIdType i = 0; i < fa->GetNumberOfTuples(); ++i)
        fa->GetTuple(i, fibers[static_cast<std::size_t>(i)].data());
    }
    model = ligament::makeStaticModel(mesh, labels, this->Material, this->Strain, fibers, why);
    opt.model = &model;
    opt.heading = "LigamentModeling static model of ligament " + opt.partName +
      " (mm, N, MPa)";
  }
  if (this->Format() == 0)
    ligament::writeFEBio(path, mesh, sets, opt);
  else
    ligament::writeAbaqus(path, mesh, sets, opt);
}
