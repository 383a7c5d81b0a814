#include "vtkRegisterShapeModel.h"

#include "RigidAlignment.h"
#include "SpatialSearch.h"
#include "MeshChecks.h"
#include "ShapeModelVtkUtilities.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkDataObject.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <Eigen/LU>

#include <chrono>

namespace lvtk = ligament::vtk;

vtkStandardNewMacro(vtkRegisterShapeModel);

vtkRegisterShapeModel::vtkRegisterShapeModel()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPolyData", "vtkPointSet?", "vtkPointSet?" },
    { "vtkPolyData" });
  this->Options.alignRigidly = false;
}

void vtkRegisterShapeModel::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "EstimatePose: " << this->EstimatePose << "\n";
  os << indent << "EstimateScale: " << this->EstimateScale << "\n";
}

int vtkRegisterShapeModel::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using namespace ligament;
  vtkPolyData* refIn = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* targetIn = vtkPolyData::GetData(inputVector[1], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!targetIn)
  {
    throw InputError("RegisterShapeModel input Target is missing: connect the bone surface "
                     "to register the reference to");
  }
  TriMesh reference = lvtk::toTriMesh(refIn, "RegisterShapeModel input Reference");
  const TriMesh target = lvtk::toTriMesh(targetIn, "RegisterShapeModel input Target");
  requireBoneSurface(reference, "RegisterShapeModel input Reference", nullptr);
  requireBoneSurface(target, "RegisterShapeModel input Target", nullptr);
  const LandmarkSet refLm = inputVector[2]->GetNumberOfInformationObjects() > 0
    ? lvtk::labelledPoints(vtkPointSet::GetData(inputVector[2], 0), "RegisterShapeModel input ReferenceLandmarks")
    : LandmarkSet{};
  const LandmarkSet targetLm = inputVector[3]->GetNumberOfInformationObjects() > 0
    ? lvtk::labelledPoints(vtkPointSet::GetData(inputVector[3], 0), "RegisterShapeModel input TargetLandmarks")
    : LandmarkSet{};
  ModelBuildingOptions opt = lvtk::commonOptions(this);
  if (refLm.empty() != targetLm.empty())
  {
    throw InputError("RegisterShapeModel: landmarks are given for only one of Reference and "
                     "Target; connect both ReferenceLandmarks and TargetLandmarks, or neither");
  }
  // Pairs by label (labels in both sets).
  std::vector<std::pair<Vec3, Vec3>> pairs;
  std::vector<std::string> labels;
  for (const auto& [l, p] : refLm)
    for (const auto& [m, q] : targetLm)
      if (l == m)
      {
        pairs.emplace_back(p, q);
        labels.push_back(l);
      }
  if (!refLm.empty() && pairs.empty())
  {
    throw InputError("RegisterShapeModel: no landmark label is in both ReferenceLandmarks and "
                     "TargetLandmarks; use the same labels in both");
  }
  this->UpdateProgress(0.02);
  const bool estimateScale = this->EstimateScale != 0;
  const bool estimatePose = this->EstimatePose != 0 || estimateScale;
  // Pose: reference -> target. The Gaussian process is built on the reference as given
  // (the kernel does not change under a rigid motion, and a scale belongs to the pose).
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  // With the scale but without AlignRigidly (the meshes already in one frame) the start of
  // the scale comes from ICP with scaling from the input pose: the fit's one-sided
  // distances (reference -> target) see little of a target longer than the reference (its
  // uncovered ends), RigidAlign's symmetric ICP sees both.
  if (opt.alignRigidly || estimateScale)
  {
    RigidAlignmentOptions ro;
    ro.threads = opt.threads;
    ro.allowScaling = estimateScale;
    ro.usePrincipalAxes = opt.alignRigidly;
    if (pairs.size() >= 3)
    {
      // landmark-weighted ICP from the landmarks' fit
      for (const auto& pq : pairs)
      {
        ro.movingLandmarks.push_back(pq.first);
        ro.fixedLandmarks.push_back(pq.second);
      }
      ro.landmarkWeight = opt.fitting.landmarkWeight;
    }
    if (estimatePose)
      ro.maxIterations = 30; // the joint fit refines the pose
    const RigidAlignmentResult rigid = alignRigid(reference, target, ro);
    for (const auto& w : rigid.warnings)
      if (!(estimatePose && w.rfind("RigidAlign: ICP did not converge", 0) == 0))
        this->Warn(w);
    pose = rigid.transform;
  }
  this->UpdateProgress(0.05);
  const KernelPtr kernel = makeMultiScaleKernel(opt.kernel);
  LowRankOptions lr = opt.lowRank;
  lr.threads = opt.threads;
  lr.progress = this->Progress(0.05, 0.3);
  const auto t0 = std::chrono::steady_clock::now();
  const ShapeModel model = lowRankApproximation(reference, *kernel, lr);
  const auto t1 = std::chrono::steady_clock::now();
  FittingOptions fo = opt.fitting;
  fo.initialPose = pose;
  fo.estimatePose = estimatePose;
  fo.estimateScale = estimateScale;
  const PointIndex refIndex(reference.points);
  std::vector<Vec3> offsets;
  for (const auto& pq : pairs)
  {
    // offsets in the reference frame, target landmarks in the target frame
    const int id = refIndex.nearest(pq.first).first;
    offsets.push_back(pq.first - reference.points[static_cast<std::size_t>(id)]);
    fo.landmarks.push_back({ id, pq.second - pose.topLeftCorner<3, 3>() * offsets.back() });
  }
  fo.progress = this->Progress(0.3, 0.98);
  const FittingResult fit = fitShapeModel(model, target, fo);
  const auto t2 = std::chrono::steady_clock::now();

  // The fitted instance placed on the target by the fitted pose (identity without pose
  // estimation and rigid alignment).
  TriMesh placed = fit.fitted;
  placed.points = transformPoints(fit.pose, fit.fitted.points);
  if (fit.pose.topLeftCorner<3, 3>().determinant() < 0)
    for (auto& t : placed.triangles)
      std::swap(t[1], t[2]);
  output->ShallowCopy(lvtk::toPolyData(placed));
  vtkNew<vtkDoubleArray> residual;
  residual->SetName("ResidualDistance");
  residual->SetNumberOfTuples(static_cast<vtkIdType>(fit.residual.size()));
  std::copy(fit.residual.begin(), fit.residual.end(), residual->GetPointer(0));
  output->GetPointData()->AddArray(residual);
  output->GetPointData()->SetActiveScalars("ResidualDistance");
  vtkFieldData* fd = output->GetFieldData();
  lvtk::addField(fd, "RMSDistance", fit.rmsDistance);
  lvtk::addField(fd, "MeanDistance", fit.meanDistance);
  lvtk::addField(fd, "MaxDistance", fit.maxDistance);
  lvtk::addField(fd, "Rank", static_cast<double>(model.rank()));
  lvtk::addField(fd, "Scale", fit.scale);
  {
    std::vector<double> T;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        T.push_back(fit.pose(a, b));
    lvtk::addArray(fd, "Transform", T);
  }
  lvtk::addField(fd, "Iterations", static_cast<double>(fit.iterations));
  lvtk::addField(fd, "Evaluations", static_cast<double>(fit.evaluations));
  lvtk::addField(fd, "LowRankSeconds", std::chrono::duration<double>(t1 - t0).count());
  lvtk::addField(fd, "FittingSeconds", std::chrono::duration<double>(t2 - t1).count());
  lvtk::addArray(fd, "Coefficients",
    std::vector<double>(fit.coefficients.data(), fit.coefficients.data() + fit.coefficients.size()));
  if (!pairs.empty())
  {
    std::vector<double> ld;
    for (std::size_t l = 0; l < pairs.size(); ++l)
      ld.push_back((placed.points[static_cast<std::size_t>(fo.landmarks[l].pointId)] +
        fit.pose.topLeftCorner<3, 3>() * offsets[l] - pairs[l].second).norm());
    lvtk::addArray(fd, "LandmarkDistance", ld);
    vtkNew<vtkStringArray> la;
    la->SetName("LandmarkLabels");
    for (const auto& l : labels)
      la->InsertNextValue(l);
    fd->AddArray(la);
  }
  this->UpdateProgress(1.0);
  return 1;
}
