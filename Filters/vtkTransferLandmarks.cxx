#include "vtkTransferLandmarks.h"

#include "BoneSide.h"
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
/// BuildShapeModel or ShapeModelReader; lvtk::polyDataToModel), or false for a plain surface.
/// The model landmarks are attached to their reference vertex; LandmarkPositions (the
/// reader's follow the instance) are used only when on the vertex.
bool modelOf(vtkPolyData* input, ligament::ShapeModel& m)
{
  if (!lvtk::polyDataToModel(input, kWhat + " input Model", m))
    return false;
  const int n = static_cast<int>(m.reference.points.size());
  for (auto& l : m.landmarks)
  {
    if (l.pointId < 0 || l.pointId >= n)
    {
      throw ligament::InputError(kWhat + " input Model: landmark '" + l.label +
        "' has no valid LandmarkPointIds entry; connect the output of BuildShapeModel or of a "
        "ShapeModelReader unchanged");
    }
    const ligament::Vec3& vertex = m.reference.points[static_cast<std::size_t>(l.pointId)];
    if ((l.position - vertex).norm() >= 1e-3)
      l.position = vertex;
  }
  return true;
}
} // namespace

vtkTransferLandmarks::vtkTransferLandmarks()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPolyData", "vtkPointSet?" },
    { "vtkPolyData", "vtkPolyData" });
}

int vtkTransferLandmarks::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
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
    lr.progress = this->Progress(0.0, 0.2);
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
  LandmarkTransferOptions to = this->TransferOptions;
  // Sides from the field data (BuildShapeModel / ShapeModelReader: the training shapes'
  // side; PrepareBone: the bone's) decide Automatic mirroring (ligament::decideMirror).
  const MirrorDecision side = decideMirror(this->TransferOptions.rigid.mirror,
    lvtk::stringField(modelIn, "Side"), lvtk::stringField(boneIn, "Side"), kWhat);
  if (!side.warning.empty())
    this->Warn(side.warning);
  to.rigid.mirror = side.mirror;
  const std::string& mirrorReason = side.reason;
  to.rigid.threads = opt.threads;
  to.fitting = opt.fitting;
  to.progress = this->Progress(isModel ? 0.0 : 0.2, 1.0);
  to.alignRigidly = opt.alignRigidly;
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
    this->Warn(w);

  lvtk::LabelledPoints transferred;
  for (const auto& t : r.landmarks)
    transferred.emplace_back(t.label, t.position);
  output->ShallowCopy(lvtk::landmarksToPolyData(transferred));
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
  for (vtkAbstractArray* a : { static_cast<vtkAbstractArray*>(boneId.Get()),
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
  lvtk::addField(fd, "PoseEstimation", std::string(poseNames[this->GetPoseEstimation()]));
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
}
