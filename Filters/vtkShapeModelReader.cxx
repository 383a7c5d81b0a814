#include "vtkShapeModelReader.h"

#include "ShapeModelVtkUtilities.h"
#include "StatismoIO.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <cmath>
#include <sys/stat.h>

vtkStandardNewMacro(vtkShapeModelReader);

vtkShapeModelReader::vtkShapeModelReader()
{
  this->SetPortTypes({}, { "vtkPolyData", "vtkPolyData" });
}

vtkShapeModelReader::~vtkShapeModelReader() = default;

void vtkShapeModelReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ModeWeights:";
  for (double w : this->ModeWeights)
  {
    os << " " << w;
  }
  os << "\n";
}

int vtkShapeModelReader::CanReadFile(const char* fileName)
{
  return fileName && ligament::isStatismoModelFile(fileName) ? 1 : 0;
}

void vtkShapeModelReader::SetModeWeight(int i, double w)
{
  if (i < 0)
  {
    vtkErrorMacro(<< "mode index " << i << " is negative");
    return;
  }
  if (static_cast<std::size_t>(i) >= this->ModeWeights.size())
  {
    if (w == 0.0)
    {
      return; // missing weights are 0 anyway
    }
    this->ModeWeights.resize(static_cast<std::size_t>(i) + 1, 0.0);
  }
  if (this->ModeWeights[static_cast<std::size_t>(i)] != w)
  {
    this->ModeWeights[static_cast<std::size_t>(i)] = w;
    this->Modified();
  }
}

double vtkShapeModelReader::GetModeWeight(int i) const
{
  return i >= 0 && static_cast<std::size_t>(i) < this->ModeWeights.size()
    ? this->ModeWeights[static_cast<std::size_t>(i)]
    : 0.0;
}

void vtkShapeModelReader::RemoveAllModeWeights()
{
  if (!this->ModeWeights.empty())
  {
    this->ModeWeights.clear();
    this->Modified();
  }
}

int vtkShapeModelReader::RequestLigamentData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* landmarksOut = vtkPolyData::GetData(outputVector, 1);
  this->RequireFileName("ShapeModelReader", "a Statismo shape model (.h5)");
  // Read once; again only when the file name or the file's modification time changes.
  struct stat st;
  // Nanosecond modification time and size: a model re-saved within the same second reloads.
  long long mtime = -1, size = -1;
  if (::stat(this->FileName, &st) == 0)
  {
    mtime = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    size = static_cast<long long>(st.st_size);
  }
  if (!this->Model || this->LoadedFile != this->FileName || this->LoadedMTime != mtime ||
    this->LoadedSize != size)
  {
    this->Model.reset();
    this->LoadWarnings.clear();
    auto model = std::make_unique<ligament::ShapeModel>(
      ligament::readStatismoModel(this->FileName, &this->LoadWarnings));
    this->Model = std::move(model);
    this->LoadedFile = this->FileName;
    this->LoadedMTime = mtime;
    this->LoadedSize = size;
    for (const auto& w : this->LoadWarnings)
    {
      this->Warn(w);
    }
  }
  const ligament::ShapeModel& m = *this->Model;
  const int k = m.rank();
  for (std::size_t j = static_cast<std::size_t>(k); j < this->ModeWeights.size(); ++j)
  {
    if (this->ModeWeights[j] != 0.0)
    {
      this->Warn("mode weight " + std::to_string(j) + " ignored: the model has " +
        std::to_string(k) + " modes");
      break;
    }
  }
  Eigen::VectorXd w = Eigen::VectorXd::Zero(k);
  for (int j = 0; j < k; ++j)
  {
    w[j] = this->GetModeWeight(j);
  }
  output->ShallowCopy(ligament::vtk::modelToPolyData(m, w));
  const ligament::TriMesh instance = m.instance(w);
  vtkNew<vtkDoubleArray> weights;
  weights->SetName("ModeWeights");
  weights->SetNumberOfTuples(k);
  for (int j = 0; j < k; ++j)
    weights->SetValue(j, w[j]);
  output->GetFieldData()->AddArray(weights);

  // Landmarks on port 1 (also in the field data, so the writer keeps them). Attached
  // landmarks follow the instance: position + (instance - reference) at the vertex.
  ligament::vtk::LabelledPoints moved;
  vtkNew<vtkIntArray> ids;
  ids->SetName("PointId");
  for (const auto& l : m.landmarks)
  {
    ligament::Vec3 p = l.position;
    if (l.pointId >= 0)
    {
      p += instance.points[static_cast<std::size_t>(l.pointId)] -
        m.reference.points[static_cast<std::size_t>(l.pointId)];
    }
    moved.emplace_back(l.label, p);
    ids->InsertNextValue(l.pointId);
  }
  landmarksOut->ShallowCopy(ligament::vtk::landmarksToPolyData(moved));
  landmarksOut->GetPointData()->AddArray(ids);
  return 1;
}
