#include "vtkShapeModelWriter.h"

#include "MeshConversion.h"
#include "ShapeModel.h"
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

vtkShapeModelWriter::~vtkShapeModelWriter()
{
  this->SetFileName(nullptr);
}

void vtkShapeModelWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "WriteLandmarkFile: " << this->WriteLandmarkFile << "\n";
}

int vtkShapeModelWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

namespace
{
std::string stringField(vtkFieldData* fd, const char* name)
{
  auto* a = vtkStringArray::SafeDownCast(fd->GetAbstractArray(name));
  return a && a->GetNumberOfValues() > 0 ? a->GetValue(0) : std::string();
}
} // namespace

void vtkShapeModelWriter::WriteData()
{
  ligament::vtk::guarded(this, [&]() {
    const std::string what = "ShapeModelWriter";
    if (!this->FileName || !*this->FileName)
    {
      throw ligament::InputError(what + ": no FileName set; give the .h5 file to write");
    }
    vtkPolyData* input = vtkPolyData::SafeDownCast(this->GetInput());
    ligament::ShapeModel m;
    m.reference = ligament::vtk::toTriMesh(input, what + " input");
    const int n = static_cast<int>(m.reference.points.size());
    vtkFieldData* fd = input->GetFieldData();
    vtkDataArray* variance = fd->GetArray("Variance");
    if (!variance || variance->GetNumberOfTuples() == 0)
    {
      throw ligament::InputError(what + ": the input has no field data array Variance (one "
                                        "value per mode); connect the output of BuildShapeModel "
                                        "or of a ShapeModelReader");
    }
    // Modes Mode0, Mode1, ... consecutive; as many as variances.
    const int k = static_cast<int>(variance->GetNumberOfTuples() * variance->GetNumberOfComponents());
    int modes = 0;
    while (input->GetPointData()->GetArray(("Mode" + std::to_string(modes)).c_str()))
    {
      ++modes;
    }
    if (modes != k)
    {
      throw ligament::InputError(what + ": the input has " + std::to_string(modes) +
        " point arrays Mode0.. but " + std::to_string(k) +
        " variances; they must match (one 3-component Mode<j> array per variance)");
    }
    m.variance.resize(k);
    m.basis.resize(3 * n, k);
    for (int j = 0; j < k; ++j)
    {
      const double var = variance->GetComponent(j / variance->GetNumberOfComponents(),
        j % variance->GetNumberOfComponents());
      if (!(var > 0) || !std::isfinite(var))
      {
        throw ligament::InputError(what + ": Variance of mode " + std::to_string(j) + " is " +
          std::to_string(var) + "; it must be > 0 to unscale Mode" + std::to_string(j));
      }
      m.variance[j] = var;
      vtkDataArray* mode = input->GetPointData()->GetArray(("Mode" + std::to_string(j)).c_str());
      if (mode->GetNumberOfComponents() != 3)
      {
        throw ligament::InputError(what + ": point array Mode" + std::to_string(j) + " has " +
          std::to_string(mode->GetNumberOfComponents()) + " components, expected 3");
      }
      const double sd = std::sqrt(var);
      for (int i = 0; i < n; ++i)
      {
        for (int d = 0; d < 3; ++d)
        {
          m.basis(3 * i + d, j) = mode->GetComponent(i, d) / sd;
        }
      }
    }
    m.mean.resize(3 * n);
    for (int i = 0; i < n; ++i)
    {
      m.mean.segment<3>(3 * i) = m.reference.points[static_cast<std::size_t>(i)];
    }
    if (vtkDataArray* noise = fd->GetArray("NoiseVariance"))
    {
      m.noiseVariance = noise->GetNumberOfTuples() ? noise->GetComponent(0, 0) : 0.0;
    }
    m.buildTime = stringField(fd, "BuildTime");
    // The training shapes' side (BuildShapeModel's Side field data), kept as a builder
    // parameter so that TransferLandmarks can tell whether to mirror the model.
    const std::string side = stringField(fd, "Side");
    if (side == "left" || side == "right")
    {
      m.builderParameters.emplace_back("side", side);
    }
    const std::string builder = stringField(fd, "BuilderName");
    if (!builder.empty())
    {
      m.builderName = builder;
    }
    auto* labels = vtkStringArray::SafeDownCast(fd->GetAbstractArray("LandmarkLabels"));
    vtkDataArray* ids = fd->GetArray("LandmarkPointIds");
    vtkDataArray* positions = fd->GetArray("LandmarkPositions");
    if (labels)
    {
      const vtkIdType nl = labels->GetNumberOfValues();
      if ((ids && ids->GetNumberOfTuples() != nl) ||
        (positions && (positions->GetNumberOfTuples() != nl || positions->GetNumberOfComponents() != 3)))
      {
        throw ligament::InputError(what + ": field data LandmarkLabels, LandmarkPointIds and "
                                          "LandmarkPositions (3 components) must have one entry "
                                          "per landmark");
      }
      for (vtkIdType i = 0; i < nl; ++i)
      {
        ligament::ModelLandmark l;
        l.label = labels->GetValue(i);
        l.pointId = ids ? static_cast<int>(ids->GetComponent(i, 0)) : -1;
        if (positions)
        {
          positions->GetTuple(i, l.position.data());
        }
        else if (l.pointId >= 0 && l.pointId < n)
        {
          l.position = m.reference.points[static_cast<std::size_t>(l.pointId)];
        }
        else
        {
          throw ligament::InputError(what + ": landmark '" + l.label +
            "' has neither a position (LandmarkPositions) nor a valid point id");
        }
        m.landmarks.push_back(l);
      }
    }
    ligament::writeStatismoModel(m, this->FileName, this->WriteLandmarkFile);
    return 1;
  });
}
