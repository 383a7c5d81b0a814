#include "vtkTransferLandmarks.h"

#include "LandmarkTransfer.h"
#include "MeshChecks.h"
#include "ShapeModelVtkUtilities.h"
#include "SpatialSearch.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <cmath>

namespace lvtk = ligament::vtk;

vtkStandardNewMacro(vtkTransferLandmarks);

namespace
{
const std::string kWhat = "TransferLandmarks";

/// A model given as a mesh with Mode<j> point arrays and Variance field data (the output of
/// BuildShapeModel or ShapeModelReader), or nullptr-model (rank 0) when it has no Variance.
bool modelOf(vtkPolyData* input, ligament::ShapeModel& m)
{
  using ligament::InputError;
  m.reference = lvtk::toTriMesh(input, kWhat + " input Model");
  const int n = static_cast<int>(m.reference.points.size());
  vtkFieldData* fd = input->GetFieldData();
  vtkDataArray* variance = fd->GetArray("Variance");
  m.mean.resize(3 * n);
  for (int i = 0; i < n; ++i)
    m.mean.segment<3>(3 * i) = m.reference.points[static_cast<std::size_t>(i)];
  if (!variance || variance->GetNumberOfTuples() == 0 || !input->GetPointData()->GetArray("Mode0"))
  {
    return false;
  }
  const int k = static_cast<int>(variance->GetNumberOfTuples() * variance->GetNumberOfComponents());
  m.variance.resize(k);
  m.basis.resize(3 * n, k);
  for (int j = 0; j < k; ++j)
  {
    const double var = variance->GetComponent(j / variance->GetNumberOfComponents(),
      j % variance->GetNumberOfComponents());
    vtkDataArray* mode = input->GetPointData()->GetArray(("Mode" + std::to_string(j)).c_str());
    if (!mode || mode->GetNumberOfComponents() != 3)
    {
      throw InputError(kWhat + " input Model: field data Variance has " + std::to_string(k) +
        " values but point array Mode" + std::to_string(j) + " is missing or not 3 components; "
        "connect the output of BuildShapeModel or of a ShapeModelReader unchanged");
    }
    if (!(var > 0) || !std::isfinite(var))
    {
      throw InputError(kWhat + " input Model: Variance of mode " + std::to_string(j) + " is " +
        std::to_string(var) + "; it must be > 0");
    }
    m.variance[j] = var;
    const double sd = std::sqrt(var);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d)
        m.basis(3 * i + d, j) = mode->GetComponent(i, d) / sd;
  }
  if (vtkDataArray* noise = fd->GetArray("NoiseVariance"))
    m.noiseVariance = noise->GetNumberOfTuples() ? noise->GetComponent(0, 0) : 0.0;
  auto* labels = vtkStringArray::SafeDownCast(fd->GetAbstractArray("LandmarkLabels"));
  vtkDataArray* ids = fd->GetArray("LandmarkPointIds");
  vtkDataArray* positions = fd->GetArray("LandmarkPositions");
  if (labels)
  {
    const vtkIdType nl = labels->GetNumberOfValues();
    if (!ids || ids->GetNumberOfTuples() != nl)
    {
      throw InputError(kWhat + " input Model: field data LandmarkLabels and LandmarkPointIds "
                               "must have one entry per landmark");
    }
    for (vtkIdType i = 0; i < nl; ++i)
    {
      ligament::ModelLandmark l;
      l.label = labels->GetValue(i);
      l.pointId = static_cast<int>(ids->GetComponent(i, 0));
      if (l.pointId >= 0 && l.pointId < n)
        l.position = m.reference.points[static_cast<std::size_t>(l.pointId)];
      // LandmarkPositions of the reader follow the instance: use them only when they are on
      // the mean (weights 0) and attached, else the vertex itself.
      if (positions && positions->GetNumberOfTuples() == nl && positions->GetNumberOfComponents() == 3)
      {
        ligament::Vec3 p;
        positions->GetTuple(i, p.data());
        if (l.pointId >= 0 && l.pointId < n && (p - l.position).norm() < 1e-3)
          l.position = p;
      }
      m.landmarks.push_back(l);
    }
  }
  return true;
}
} // namespace

vtkTransferLandmarks::vtkTransferLandmarks()
{
  this->SetNumberOfInputPorts(3);
  this->SetNumberOfOutputPorts(2);
  this->AlignRigidly = 1;
}

void vtkTransferLandmarks::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mirror: " << this->Mirror << "\n";
  os << indent << "ObservationNoise: " << this->ObservationNoise << "\n";
  os << indent << "PoseEstimation: " << this->PoseEstimation << "\n";
  os << indent << "MaximumPoseRefinements: " << this->MaximumPoseRefinements << "\n";
  os << indent << "EstimateScale: " << this->EstimateScale << "\n";
}

int vtkTransferLandmarks::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0 || port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

int vtkTransferLandmarks::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
  return 1;
}

int vtkTransferLandmarks::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return lvtk::guarded(this, [&]() {
    if (lvtk::isSecondaryPiece(outputVector))
    {
      return 1;
    }
    using namespace ligament;
    vtkPolyData* modelIn = vtkPolyData::GetData(inputVector[0], 0);
    vtkPolyData* boneIn = vtkPolyData::GetData(inputVector[1], 0);
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    vtkPolyData* fittedOut = vtkPolyData::GetData(outputVector, 1);
    if (!boneIn)
    {
      throw InputError(kWhat + " input Bone is missing: connect the patient bone surface (mm)");
    }
    ShapeModel model;
    const bool isModel = modelOf(modelIn, model);
    const TriMesh bone = lvtk::toTriMesh(boneIn, kWhat + " input Bone");
    requireBoneSurface(model.reference, kWhat + " input Model", nullptr);
    requireBoneSurface(bone, kWhat + " input Bone", nullptr);
    const LandmarkSet given = inputVector[2]->GetNumberOfInformationObjects() > 0
      ? lvtk::labelledPoints(vtkPointSet::GetData(inputVector[2], 0), kWhat + " input ModelLandmarks")
      : LandmarkSet{};
    ModelBuildingOptions opt = lvtk::commonOptions(this);
    if (!isModel)
    {
      if (given.empty())
      {
        throw InputError(kWhat + ": the Model input is a plain surface (no Mode0.. point arrays "
                                 "and Variance field data) and ModelLandmarks is not connected; "
                                 "connect the labelled landmarks of the reference, or a shape "
                                 "model with landmarks (BuildShapeModel, ShapeModelReader)");
      }
      const KernelPtr kernel = makeMultiScaleKernel(opt.kernel);
      LowRankOptions lr = opt.lowRank;
      lr.threads = opt.threads;
      lr.progress = lvtk::progressOf(this, 0.0, 0.2);
      const TriMesh reference = model.reference;
      model = lowRankApproximation(reference, *kernel, lr);
    }
    if (!given.empty())
    {
      model.landmarks.clear();
      const TriMesh mean = model.instance(Eigen::VectorXd());
      const PointIndex index(mean.points);
      for (const auto& [label, p] : given)
      {
        ModelLandmark l;
        l.label = label;
        l.pointId = index.nearest(p).first;
        l.position = model.reference.points[static_cast<std::size_t>(l.pointId)] +
          (p - mean.points[static_cast<std::size_t>(l.pointId)]);
        model.landmarks.push_back(l);
      }
    }
    LandmarkTransferOptions to;
    to.rigid.mirror = static_cast<MirrorMode>(this->Mirror);
    // Sides from the field data (BuildShapeModel / ShapeModelReader: the training shapes'
    // side; PrepareBone: the bone's): when both are known they decide Automatic mirroring,
    // and a Mirror setting that contradicts them is reported.
    const std::string modelSide = lvtk::stringField(modelIn, "Side");
    const std::string boneSide = lvtk::stringField(boneIn, "Side");
    const bool sidesKnown = (modelSide == "left" || modelSide == "right") &&
      (boneSide == "left" || boneSide == "right");
    std::string mirrorReason = this->Mirror == 2 ? "automatic (better rigid fit)" : "given";
    if (sidesKnown)
    {
      const bool mirror = modelSide != boneSide;
      const std::string sides = "the model is of " + modelSide + " bones and the bone is a " +
        boneSide + " one (field data Side)";
      if (this->Mirror == 2)
      {
        to.rigid.mirror = mirror ? MirrorMode::On : MirrorMode::Off;
        mirrorReason = "from the sides: " + sides;
      }
      else if ((this->Mirror == 1) != mirror)
      {
        vtkWarningMacro(<< kWhat << ": Mirror is " << (this->Mirror ? "On" : "Off") << " but "
                        << sides << "; set Mirror to " << (mirror ? "On" : "Off")
                        << " or Automatic, or check the Side of the inputs");
      }
    }
    to.rigid.threads = opt.threads;
    to.fitting = opt.fitting;
    to.observationNoise = this->ObservationNoise;
    to.progress = lvtk::progressOf(this, isModel ? 0.0 : 0.2, 1.0);
    to.alignRigidly = opt.alignRigidly;
    to.poseEstimation = static_cast<ligament::PoseEstimation>(this->PoseEstimation);
    to.poseRefinements = this->MaximumPoseRefinements;
    // Scale: automatic = on for a Gaussian process built here on a plain reference surface
    // (its kernel has no uniform scale), off for a shape model (PCA models of bones of
    // different lengths carry the length as modes).
    to.estimateScale = this->EstimateScale == 1 || (this->EstimateScale == 2 && !isModel);
    const std::string scaleReason = std::string(to.estimateScale ? "on" : "off") +
      (this->EstimateScale != 2 ? " (given)"
        : isModel ? " (automatic: a shape model, whose modes carry the length)"
                  : " (automatic: a Gaussian process on a plain reference surface)");
    const LandmarkTransferResult r = transferLandmarks(model, bone, to);
    for (const auto& w : r.warnings)
      vtkWarningMacro(<< w);

    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkStringArray> label;
    label->SetName("Label");
    vtkNew<vtkIntArray> boneId, modelId;
    boneId->SetName("BoneVertexId");
    modelId->SetName("ModelPointId");
    vtkNew<vtkDoubleArray> dist, fittedPos, cov, sd, sdMax;
    dist->SetName("DistanceToFit");
    fittedPos->SetName("FittedPosition");
    fittedPos->SetNumberOfComponents(3);
    cov->SetName("Covariance");
    cov->SetNumberOfComponents(9);
    sd->SetName("StandardDeviation");
    sdMax->SetName("LargestStandardDeviation");
    for (const auto& t : r.landmarks)
    {
      const vtkIdType id = pts->InsertNextPoint(t.position.data());
      verts->InsertNextCell(1, &id);
      label->InsertNextValue(t.label);
      boneId->InsertNextValue(t.boneVertexId);
      modelId->InsertNextValue(t.modelPointId);
      dist->InsertNextValue(t.distanceToFit);
      fittedPos->InsertNextTuple(t.fitted.data());
      double c[9];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          c[3 * a + b] = t.covariance(a, b);
      cov->InsertNextTuple(c);
      sd->InsertNextValue(t.standardDeviation);
      sdMax->InsertNextValue(t.largestStandardDeviation);
    }
    output->SetPoints(pts);
    output->SetVerts(verts);
    for (vtkAbstractArray* a : { static_cast<vtkAbstractArray*>(label.Get()), static_cast<vtkAbstractArray*>(boneId.Get()),
           static_cast<vtkAbstractArray*>(modelId.Get()), static_cast<vtkAbstractArray*>(dist.Get()),
           static_cast<vtkAbstractArray*>(fittedPos.Get()), static_cast<vtkAbstractArray*>(cov.Get()),
           static_cast<vtkAbstractArray*>(sd.Get()), static_cast<vtkAbstractArray*>(sdMax.Get()) })
      output->GetPointData()->AddArray(a);
    output->GetPointData()->SetActiveScalars("StandardDeviation");
    vtkFieldData* fd = output->GetFieldData();
    lvtk::addField(fd, "RMSDistance", r.rmsDistance);
    lvtk::addField(fd, "RigidRMSDistance", r.rigidRmsDistance);
    lvtk::addField(fd, "Mirrored", r.mirrored ? 1.0 : 0.0);
    lvtk::addField(fd, "Scale", r.scale);
    lvtk::addField(fd, "ScaleEstimation", scaleReason);
    lvtk::addField(fd, "MirrorReason", mirrorReason);
    lvtk::addField(fd, "NoiseStandardDeviation", r.noiseStandardDeviation);
    lvtk::addField(fd, "PoseRefinements", static_cast<double>(r.poseRefinements));
    lvtk::addField(fd, "RigidSeconds", r.rigidSeconds);
    lvtk::addField(fd, "FittingSeconds", r.fittingSeconds);
    lvtk::addField(fd, "FittingIterations", static_cast<double>(r.fittingIterations));
    lvtk::addField(fd, "FittingEvaluations", static_cast<double>(r.fittingEvaluations));
    static const char* const poseNames[] = { "joint", "alternating", "off" };
    lvtk::addField(fd, "PoseEstimation", std::string(poseNames[this->PoseEstimation]));
    std::vector<double> T;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        T.push_back(r.transform(a, b));
    lvtk::addArray(fd, "Transform", T);
    lvtk::addArray(fd, "Coefficients",
      std::vector<double>(r.coefficients.data(), r.coefficients.data() + r.coefficients.size()));

    fittedOut->ShallowCopy(lvtk::toPolyData(r.fitted));
    fittedOut->GetFieldData()->ShallowCopy(fd);
    this->UpdateProgress(1.0);
    return 1;
  });
}
