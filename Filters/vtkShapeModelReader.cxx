#include "vtkShapeModelReader.h"

#include "MeshConversion.h"
#include "ShapeModel.h"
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
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(2);
}

vtkShapeModelReader::~vtkShapeModelReader()
{
  this->SetFileName(nullptr);
}

void vtkShapeModelReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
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

int vtkShapeModelReader::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 0 || port == 1)
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
    return 1;
  }
  return 0;
}

int vtkShapeModelReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    vtkPolyData* landmarksOut = vtkPolyData::GetData(outputVector, 1);
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // piece 0 holds the whole model
    }
    if (!this->FileName || !*this->FileName)
    {
      throw ligament::InputError(
        "ShapeModelReader: no FileName set; choose a Statismo shape model (.h5)");
    }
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
        vtkWarningMacro(<< w);
      }
    }
    const ligament::ShapeModel& m = *this->Model;
    const int k = m.rank();
    const int n = m.numberOfPoints();
    for (std::size_t j = static_cast<std::size_t>(k); j < this->ModeWeights.size(); ++j)
    {
      if (this->ModeWeights[j] != 0.0)
      {
        vtkWarningMacro(<< "mode weight " << j << " ignored: the model has " << k << " modes");
        break;
      }
    }
    Eigen::VectorXd w = Eigen::VectorXd::Zero(k);
    for (int j = 0; j < k; ++j)
    {
      w[j] = this->GetModeWeight(j);
    }
    const ligament::TriMesh instance = m.instance(w);
    output->ShallowCopy(ligament::vtk::toPolyData(instance));

    const Eigen::VectorXd sd = m.variance.cwiseSqrt();
    for (int j = 0; j < k; ++j)
    {
      vtkNew<vtkDoubleArray> mode;
      mode->SetName(("Mode" + std::to_string(j)).c_str());
      mode->SetNumberOfComponents(3);
      mode->SetNumberOfTuples(n);
      for (int i = 0; i < n; ++i)
      {
        for (int d = 0; d < 3; ++d)
        {
          mode->SetTypedComponent(i, d, m.basis(3 * i + d, j) * sd[j]);
        }
      }
      output->GetPointData()->AddArray(mode);
    }
    vtkFieldData* fd = output->GetFieldData();
    vtkNew<vtkDoubleArray> variance;
    variance->SetName("Variance");
    variance->SetNumberOfTuples(k);
    vtkNew<vtkDoubleArray> weights;
    weights->SetName("ModeWeights");
    weights->SetNumberOfTuples(k);
    for (int j = 0; j < k; ++j)
    {
      variance->SetValue(j, m.variance[j]);
      weights->SetValue(j, w[j]);
    }
    fd->AddArray(variance);
    fd->AddArray(weights);
    ligament::vtk::addField(fd, "NoiseVariance", m.noiseVariance);
    vtkNew<vtkIntArray> rank;
    rank->SetName("Rank");
    rank->SetNumberOfTuples(1);
    rank->SetValue(0, k);
    fd->AddArray(rank);
    ligament::vtk::addField(fd, "BuildTime", m.buildTime);
    ligament::vtk::addField(fd, "BuilderName", m.builderName);
    for (const auto& kv : m.builderParameters)
    {
      if (kv.first == "side" && (kv.second == "left" || kv.second == "right"))
      {
        ligament::vtk::addField(fd, "Side", kv.second); // the side of the training shapes
      }
    }

    // Landmarks: field data of the instance (so the writer keeps them) and port 1.
    const vtkIdType nl = static_cast<vtkIdType>(m.landmarks.size());
    vtkNew<vtkStringArray> labels;
    vtkNew<vtkIntArray> ids;
    vtkNew<vtkDoubleArray> positions;
    positions->SetNumberOfComponents(3);
    labels->SetNumberOfTuples(nl);
    ids->SetNumberOfTuples(nl);
    positions->SetNumberOfTuples(nl);
    vtkNew<vtkPoints> lmPoints;
    lmPoints->SetDataTypeToDouble();
    lmPoints->SetNumberOfPoints(nl);
    vtkNew<vtkCellArray> verts;
    for (vtkIdType i = 0; i < nl; ++i)
    {
      const auto& l = m.landmarks[static_cast<std::size_t>(i)];
      labels->SetValue(i, l.label);
      ids->SetValue(i, l.pointId);
      positions->SetTuple(i, l.position.data());
      // Attached landmarks follow the instance: position + (instance - reference) at the vertex.
      ligament::Vec3 p = l.position;
      if (l.pointId >= 0)
      {
        p += instance.points[static_cast<std::size_t>(l.pointId)] -
          m.reference.points[static_cast<std::size_t>(l.pointId)];
      }
      lmPoints->SetPoint(i, p.data());
      verts->InsertNextCell(1, &i);
    }
    if (nl > 0)
    {
      labels->SetName("LandmarkLabels");
      ids->SetName("LandmarkPointIds");
      positions->SetName("LandmarkPositions");
      fd->AddArray(labels);
      fd->AddArray(ids);
      fd->AddArray(positions);
    }
    landmarksOut->Initialize();
    landmarksOut->SetPoints(lmPoints);
    landmarksOut->SetVerts(verts);
    vtkNew<vtkStringArray> label;
    label->DeepCopy(labels);
    label->SetName("Label");
    landmarksOut->GetPointData()->AddArray(label);
    vtkNew<vtkIntArray> pointId;
    pointId->DeepCopy(ids);
    pointId->SetName("PointId");
    landmarksOut->GetPointData()->AddArray(pointId);
    return 1;
  });
}
