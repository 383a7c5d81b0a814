// Private helpers of the shape-model filters (vtkRegisterShapeModel, vtkBuildShapeModel,
// vtkCrossValidateShapeModel): collections of shapes and landmark sets from VTK, the common
// parameters, and the model as a vtkPolyData. Header-only (inline).
#pragma once

#include "BoneSide.h"
#include "MeshChecks.h"
#include "MeshConversion.h"
#include "ShapeModel.h"
#include "ShapeModelBuilder.h"

#include <vtkAbstractArray.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataObject.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace ligament
{
namespace vtk
{

/// The leaves of a collection (vtkMultiBlockDataSet, vtkPartitionedDataSetCollection, ...) in
/// order, or the data set itself when it is not a collection. Empty leaves are skipped.
inline std::vector<vtkDataObject*> leavesOf(vtkDataObject* input)
{
  std::vector<vtkDataObject*> out;
  if (auto* cd = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(cd->NewIterator());
    it->SkipEmptyNodesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      out.push_back(it->GetCurrentDataObject());
    }
  }
  else if (input)
  {
    out.push_back(input);
  }
  return out;
}

/// Training shapes: every leaf must be a vtkPolyData triangle surface.
inline std::vector<TriMesh> shapesOf(vtkDataObject* input, const std::string& what)
{
  if (!input)
  {
    throw InputError(what + " is missing: connect a collection (multiblock or partitioned data "
                            "set collection) of bone surfaces");
  }
  std::vector<TriMesh> shapes;
  const auto leaves = leavesOf(input);
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    auto* pd = vtkPolyData::SafeDownCast(leaves[i]);
    if (!pd)
    {
      throw InputError(what + ": block " + std::to_string(i) + " is a " +
        leaves[i]->GetClassName() + ", not a surface (vtkPolyData); apply Extract Surface to the "
        "shapes first");
    }
    shapes.push_back(toTriMesh(pd, what + " shape " + std::to_string(i)));
  }
  return shapes;
}

/// One landmark set per leaf of the (optional) landmark collection.
inline std::vector<LandmarkSet> landmarkSetsOf(vtkDataObject* input, const std::string& what)
{
  std::vector<LandmarkSet> out;
  if (!input)
  {
    return out;
  }
  const auto leaves = leavesOf(input);
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    auto* ps = vtkPointSet::SafeDownCast(leaves[i]);
    if (!ps)
    {
      throw InputError(what + ": block " + std::to_string(i) + " is a " +
        leaves[i]->GetClassName() + ", not a point set with a Label array");
    }
    out.push_back(labelledPoints(ps, what + " block " + std::to_string(i)));
  }
  return out;
}

inline void addArray(vtkFieldData* fd, const char* name, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    a->SetValue(static_cast<vtkIdType>(i), values[i]);
  fd->AddArray(a);
}

/// The one shape model -> vtkPolyData conversion (BuildShapeModel, ShapeModelReader): the
/// instance of `weights` (empty: the mean; its points), the reference triangles, point arrays
/// Mode0.. (3 components, basis column * sqrt(variance), mm), field data Variance,
/// NoiseVariance, Rank (int), BuildTime and BuilderName (when set), Side (the builder
/// parameter side, when left/right) and the landmarks (LandmarkLabels, LandmarkPointIds,
/// LandmarkPositions as labelled on the reference). polyDataToModel reads it back.
inline vtkSmartPointer<vtkPolyData> modelToPolyData(
  const ShapeModel& model, const Eigen::VectorXd& weights = Eigen::VectorXd())
{
  auto pd = toPolyData(model.instance(weights));
  const int N = model.numberOfPoints();
  for (int k = 0; k < model.rank(); ++k)
  {
    vtkNew<vtkDoubleArray> mode;
    mode->SetName(("Mode" + std::to_string(k)).c_str());
    mode->SetNumberOfComponents(3);
    mode->SetNumberOfTuples(N);
    const double sd = std::sqrt(model.variance(k));
    for (int i = 0; i < N; ++i)
      for (int c = 0; c < 3; ++c)
        mode->SetComponent(i, c, sd * model.basis(3 * i + c, k));
    pd->GetPointData()->AddArray(mode);
  }
  vtkFieldData* fd = pd->GetFieldData();
  addArray(fd, "Variance", std::vector<double>(model.variance.data(), model.variance.data() + model.rank()));
  addField(fd, "NoiseVariance", model.noiseVariance);
  addIntField(fd, "Rank", model.rank());
  if (!model.buildTime.empty())
    addField(fd, "BuildTime", model.buildTime);
  if (!model.builderName.empty())
    addField(fd, "BuilderName", model.builderName);
  for (const auto& kv : model.builderParameters)
  {
    if (kv.first == "side" && isKnownSide(kv.second))
      addField(fd, "Side", kv.second); // the side of the training shapes
  }
  if (!model.landmarks.empty())
  {
    vtkNew<vtkStringArray> labels;
    labels->SetName("LandmarkLabels");
    vtkNew<vtkIntArray> ids;
    ids->SetName("LandmarkPointIds");
    vtkNew<vtkDoubleArray> positions;
    positions->SetName("LandmarkPositions");
    positions->SetNumberOfComponents(3);
    for (const auto& l : model.landmarks)
    {
      labels->InsertNextValue(l.label);
      ids->InsertNextValue(l.pointId);
      positions->InsertNextTuple(l.position.data());
    }
    fd->AddArray(labels);
    fd->AddArray(ids);
    fd->AddArray(positions);
  }
  return pd;
}

/// A string field data value of a data object, or "" when absent.
inline std::string stringField(vtkDataObject* d, const char* name)
{
  vtkAbstractArray* a = d ? d->GetFieldData()->GetAbstractArray(name) : nullptr;
  return a && a->GetNumberOfValues() > 0 ? a->GetVariantValue(0).ToString() : std::string();
}

/// The one vtkPolyData -> shape model conversion (TransferLandmarks, ShapeModelWriter): the
/// mesh as modelToPolyData writes it, its points the mean. False when the mesh has no
/// Variance field data or no Mode0 point array (a plain surface: `m` has the reference and
/// the mean only); throws InputError naming `what` on inconsistent arrays. Landmarks: the
/// position from LandmarkPositions, else the reference vertex LandmarkPointIds (-1 when
/// absent).
inline bool polyDataToModel(vtkPolyData* input, const std::string& what, ShapeModel& m)
{
  m.reference = toTriMesh(input, what);
  const int n = static_cast<int>(m.reference.points.size());
  m.mean.resize(3 * n);
  for (int i = 0; i < n; ++i)
    m.mean.segment<3>(3 * i) = m.reference.points[static_cast<std::size_t>(i)];
  vtkFieldData* fd = input->GetFieldData();
  vtkDataArray* variance = fd->GetArray("Variance");
  if (!variance || variance->GetNumberOfTuples() == 0 || !input->GetPointData()->GetArray("Mode0"))
  {
    return false;
  }
  const int k = static_cast<int>(variance->GetNumberOfTuples() * variance->GetNumberOfComponents());
  int modes = 0;
  while (input->GetPointData()->GetArray(("Mode" + std::to_string(modes)).c_str()))
    ++modes;
  if (modes != k)
  {
    throw InputError(what + ": the input has " + std::to_string(modes) +
      " point arrays Mode0.. but " + std::to_string(k) + " variances; they must match (one "
      "3-component Mode<j> array per variance): connect the output of BuildShapeModel or of a "
      "ShapeModelReader unchanged");
  }
  m.variance.resize(k);
  m.basis.resize(3 * n, k);
  for (int j = 0; j < k; ++j)
  {
    const double var = variance->GetComponent(j / variance->GetNumberOfComponents(),
      j % variance->GetNumberOfComponents());
    vtkDataArray* mode = input->GetPointData()->GetArray(("Mode" + std::to_string(j)).c_str());
    if (mode->GetNumberOfComponents() != 3)
    {
      throw InputError(what + ": point array Mode" + std::to_string(j) + " has " +
        std::to_string(mode->GetNumberOfComponents()) + " components, expected 3");
    }
    if (!(var > 0) || !std::isfinite(var))
    {
      throw InputError(what + ": Variance of mode " + std::to_string(j) + " is " +
        std::to_string(var) + "; it must be > 0 to unscale Mode" + std::to_string(j));
    }
    m.variance[j] = var;
    const double sd = std::sqrt(var);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d)
        m.basis(3 * i + d, j) = mode->GetComponent(i, d) / sd;
  }
  if (vtkDataArray* noise = fd->GetArray("NoiseVariance"))
    m.noiseVariance = noise->GetNumberOfTuples() ? noise->GetComponent(0, 0) : 0.0;
  m.buildTime = stringField(input, "BuildTime");
  const std::string builder = stringField(input, "BuilderName");
  if (!builder.empty())
    m.builderName = builder;
  // The training shapes' side (BuildShapeModel's Side field data), kept as a builder
  // parameter so that TransferLandmarks can tell whether to mirror the model.
  const std::string side = stringField(input, "Side");
  if (isKnownSide(side))
    m.builderParameters.emplace_back("side", side);
  auto* labels = vtkStringArray::SafeDownCast(fd->GetAbstractArray("LandmarkLabels"));
  vtkDataArray* ids = fd->GetArray("LandmarkPointIds");
  vtkDataArray* positions = fd->GetArray("LandmarkPositions");
  if (!labels)
    return true;
  const vtkIdType nl = labels->GetNumberOfValues();
  if ((ids && ids->GetNumberOfTuples() != nl) ||
    (positions && (positions->GetNumberOfTuples() != nl || positions->GetNumberOfComponents() != 3)))
  {
    throw InputError(what + ": field data LandmarkLabels, LandmarkPointIds and "
                            "LandmarkPositions (3 components) must have one entry per landmark");
  }
  for (vtkIdType i = 0; i < nl; ++i)
  {
    ModelLandmark l;
    l.label = labels->GetValue(i);
    l.pointId = ids ? static_cast<int>(ids->GetComponent(i, 0)) : -1;
    if (positions)
      positions->GetTuple(i, l.position.data());
    else if (l.pointId >= 0 && l.pointId < n)
      l.position = m.reference.points[static_cast<std::size_t>(l.pointId)];
    else
      throw InputError(what + ": landmark '" + l.label +
        "' has neither a position (LandmarkPositions) nor a valid point id");
    m.landmarks.push_back(l);
  }
  return true;
}

/// The parameters every shape-model filter shares (kernel, rank, fitting schedule, threads).
/// The training collection of BuildShapeModel / CrossValidateShapeModel: port 0 the shapes
/// (validated as bone surfaces), optional port 1 one landmark set per shape.
struct TrainingSet
{
  std::vector<TriMesh> shapes;
  std::vector<LandmarkSet> landmarks;
  std::vector<std::string> warnings; ///< from the shapes' field data (trainingFieldChecks)
  std::string side; ///< "left"/"right" when every shape's field data Side says so, else ""
};


/// The training shapes' field data, as PrepareBone writes it:
/// - Side ("left"/"right"; swapped when the shape also carries Mirrored = 1, as RigidAlign's
///   output of a mirrored shape does): shapes of both sides are refused, since the rigid
///   alignment does not mirror and one model of left and right bones is no shape model;
/// - Units: PrepareBone's outputs are in mm (Units names the input's unit, with UnitScale);
///   "normalised" shapes (arbitrary input units scaled to a typical length) have no measured
///   size: refused when mixed with measured shapes, a warning when all are; a Units field
///   other than mm without PrepareBone's UnitScale says the shape was not converted: refused.
/// Returns the warnings; `side` becomes "left"/"right" when every shape has that (effective)
/// Side, else "".
inline std::vector<std::string> trainingFieldChecks(
  vtkDataObject* input, const std::string& filter, std::string* side = nullptr)
{
  std::vector<std::string> warnings;
  std::size_t sided = 0;
  const auto leaves = leavesOf(input);
  std::string left, right, normalised, measured;
  auto add = [](std::string& list, std::size_t i) {
    list += (list.empty() ? "" : ", ") + std::to_string(i);
  };
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    vtkDataObject* d = leaves[i];
    vtkAbstractArray* mirrored = d->GetFieldData()->GetAbstractArray("Mirrored");
    const std::string side = effectiveSide(stringField(d, "Side"),
      mirrored && mirrored->GetNumberOfValues() > 0 && mirrored->GetVariantValue(0).ToDouble() == 1.0);
    if (side == "left" || side == "right")
      ++sided;
    if (side == "left")
      add(left, i);
    else if (side == "right")
      add(right, i);
    const std::string units = stringField(d, "Units");
    const bool prepared = d->GetFieldData()->GetAbstractArray("UnitScale") != nullptr;
    if (units == "normalised")
      add(normalised, i);
    else
      add(measured, i);
    if (!units.empty() && units != "mm" && !prepared)
    {
      throw InputError(filter + ": shape " + std::to_string(i) + " has the field data Units '" +
        units + "' (not converted to millimetres); convert it first (PrepareBone, or a "
        "Transform to mm)");
    }
  }
  if (!left.empty() && !right.empty())
  {
    throw InputError(filter + ": the training shapes are of both sides (field data Side, from "
      "PrepareBone): left " + left + ", right " + right + ". The rigid alignment does not "
      "mirror, so one model of left and right bones would model the mirroring, not the "
      "anatomy: mirror the shapes of one side first (RigidAlign with Mirror On onto a shape of "
      "the other side; its output says Mirrored) or build one model per side");
  }
  if (!normalised.empty() && !measured.empty())
  {
    throw InputError(filter + ": shape(s) " + normalised + " were normalised to a typical length by "
      "PrepareBone (arbitrary input units, Units 'normalised') and shape(s) " + measured +
      " were measured: their sizes are not comparable. Give the normalised shapes' units "
      "(PrepareBone Units or ScaleFactor) or normalise all");
  }
  if (!normalised.empty())
  {
    warnings.push_back(filter + ": every training shape was normalised to a typical length by "
      "PrepareBone (Units 'normalised'): the model has no measured size variation");
  }
  if (side)
  {
    *side = sided == leaves.size() && sided > 0 ? (left.empty() ? "right" : "left") : "";
  }
  return warnings;
}

inline TrainingSet trainingSetOf(vtkInformationVector** inputVector, const std::string& filter)
{
  TrainingSet t;
  t.shapes = shapesOf(vtkDataObject::GetData(inputVector[0], 0), filter + " input Shapes");
  if (inputVector[1]->GetNumberOfInformationObjects() > 0)
  {
    t.landmarks =
      landmarkSetsOf(vtkDataObject::GetData(inputVector[1], 0), filter + " input Landmarks");
  }
  t.warnings = trainingFieldChecks(vtkDataObject::GetData(inputVector[0], 0), filter, &t.side);
  for (std::size_t i = 0; i < t.shapes.size(); ++i)
  {
    requireBoneSurface(t.shapes[i], filter + " shape " + std::to_string(i), nullptr);
  }
  return t;
}

template <class Filter>
ModelBuildingOptions commonOptions(Filter* f)
{
  ModelBuildingOptions o;
  o.kernel.landmarkScale = f->GetLandmarkScale();
  o.kernel.landmarkSigma = f->GetLandmarkSigma();
  o.kernel.boneScale = f->GetBoneScale();
  o.kernel.boneSigma = f->GetBoneSigma();
  o.lowRank.rank = f->GetRank();
  if (f->GetLowRankMethod() != 0 && f->GetLowRankMethod() != 1)
  {
    throw InputError("LowRankMethod must be 0 (pivoted Cholesky) or 1 (Nystrom), got " +
      std::to_string(f->GetLowRankMethod()));
  }
  o.lowRank.method =
    f->GetLowRankMethod() == 1 ? LowRankOptions::Method::Nystrom : LowRankOptions::Method::PivotedCholesky;
  o.fitting.regularisation.clear();
  for (int i = 0; i < f->GetNumberOfRegularisationWeights(); ++i)
    o.fitting.regularisation.push_back(f->GetRegularisationWeight(i));
  o.fitting.iterations.clear();
  for (int i = 0; i < f->GetNumberOfIterationCounts(); ++i)
    o.fitting.iterations.push_back(f->GetIterationCount(i));
  o.fitting.coefficientBound = f->GetCoefficientBound();
  o.fitting.landmarkWeight = f->GetLandmarkWeight();
  o.threads = f->GetNumberOfThreads();
  o.fitting.threads = f->GetNumberOfThreads();
  o.alignRigidly = f->GetAlignRigidly() != 0;
  return o;
}

/// commonOptions plus the model-building ones (reference, noise, modes).
template <class Filter>
ModelBuildingOptions buildingOptions(Filter* f)
{
  ModelBuildingOptions o = commonOptions(f);
  o.referenceIndex = f->GetReferenceIndex();
  o.noiseVariance = f->GetNoiseVariance();
  o.maxModes = f->GetNumberOfModes();
  o.surfaceAlignment = f->GetSurfaceAlignment() != 0;
  o.alignmentLandmarkWeight = f->GetAlignmentLandmarkWeight();
  return o;
}

} // namespace vtk
} // namespace ligament
