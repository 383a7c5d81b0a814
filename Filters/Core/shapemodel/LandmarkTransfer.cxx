#include "LandmarkTransfer.h"

#include "GaussianProcess.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace ligament
{

Eigen::MatrixXd coefficientPosteriorCovariance(const ShapeModel& model,
  const std::vector<int>& pointIds, const std::vector<Vec3>& normals, double noiseVariance)
{
  if (!(noiseVariance > 0) || !std::isfinite(noiseVariance))
  {
    throw InputError("posterior covariance: the observation noise variance must be > 0 (mm^2)");
  }
  if (!normals.empty() && normals.size() != pointIds.size())
  {
    throw InputError("posterior covariance: give one normal per observed point, or none");
  }
  const int k = model.rank();
  const Eigen::VectorXd sd = model.variance.cwiseSqrt();
  const int rows = normals.empty() ? 3 : 1;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(pointIds.size()) * rows, k);
  for (std::size_t o = 0; o < pointIds.size(); ++o)
  {
    const int p = pointIds[o];
    if (p < 0 || p >= model.numberOfPoints())
    {
      throw InputError("posterior covariance: point id " + std::to_string(p) +
        " is outside the model (" + std::to_string(model.numberOfPoints()) + " points)");
    }
    const Eigen::MatrixXd Qp = model.basis.middleRows(3 * p, 3) * sd.asDiagonal();
    if (normals.empty())
      J.middleRows(3 * static_cast<Eigen::Index>(o), 3) = Qp;
    else
      J.row(static_cast<Eigen::Index>(o)) = normals[o].transpose() * Qp;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(k, k);
  H.noalias() += (J.transpose() * J) / noiseVariance;
  const Eigen::MatrixXd C = H.ldlt().solve(Eigen::MatrixXd::Identity(k, k));
  return 0.5 * (C + C.transpose());
}

Mat3d pointCovariance(const ShapeModel& model, const Eigen::MatrixXd& coefficientCovariance, int pointId)
{
  if (pointId < 0 || pointId >= model.numberOfPoints())
  {
    throw InputError("point covariance: point id " + std::to_string(pointId) + " is outside the model");
  }
  const Eigen::MatrixXd Qp = model.basis.middleRows(3 * pointId, 3) * model.variance.cwiseSqrt().asDiagonal();
  const Mat3d S = Qp * coefficientCovariance * Qp.transpose();
  return 0.5 * (S + S.transpose());
}

LandmarkTransferResult transferLandmarks(
  const ShapeModel& model, const TriMesh& patient, const LandmarkTransferOptions& options)
{
  requireValidModel(model, "TransferLandmarks input Model");
  if (model.landmarks.empty())
  {
    throw InputError("TransferLandmarks: the model has no landmarks; build it with landmarks "
                     "(BuildShapeModel with a Landmarks input), or connect ModelLandmarks "
                     "(labelled points on the model's mean)");
  }
  for (const auto& l : model.landmarks)
  {
    if (l.pointId < 0 || l.pointId >= model.numberOfPoints())
    {
      throw InputError("TransferLandmarks: model landmark '" + l.label +
        "' is not attached to a model vertex (point id " + std::to_string(l.pointId) +
        "); give the model landmarks with their vertex ids (LandmarkPointIds)");
    }
  }
  LandmarkTransferResult r;
  requireBoneSurface(patient, "TransferLandmarks input Bone", &r.warnings);
  const TriMesh mean = model.instance(Eigen::VectorXd());
  auto progress = [&](double f) {
    if (options.progress)
      options.progress(f);
  };

  // 1. Rigid: the model mean onto the patient.
  RigidAlignmentOptions ro = options.rigid;
  ro.movingLandmarks.clear();
  ro.fixedLandmarks.clear();
  ro.allowScaling = options.estimateScale;
  ro.progress = [&](double f) { progress(0.2 * f); };
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  const auto rigidStart = Clock::now();
  const bool joint = options.alignRigidly && options.poseEstimation == PoseEstimation::Joint;
  if (joint)
  {
    // The joint fit refines the pose: ICP only has to bring the mean near it.
    ro.maxIterations = std::min(ro.maxIterations, 30);
  }
  if (options.alignRigidly)
  {
    const RigidAlignmentResult rigid = alignRigid(mean, patient, ro);
    r.transform = rigid.transform;
    r.mirrored = rigid.mirrored;
    r.rigidRmsDistance = rigid.rmsDistance;
    for (const auto& w : rigid.warnings)
      if (!(joint && !rigid.converged && w.rfind("RigidAlign: ICP did not converge", 0) == 0))
        r.warnings.push_back(w);
  }

  r.rigidSeconds = seconds(rigidStart);
  const auto fittingStart = Clock::now();

  // 2. Fit: the model instance, placed on the patient by the pose, against one closest-point
  // tree of the patient. Joint: pose and shape in one optimisation; Alternating: fits at a
  // fixed pose alternating with rigid re-alignments of the fitted instance.
  if (options.poseRefinements < 0)
  {
    throw InputError("TransferLandmarks: the number of pose refinements must be >= 0");
  }
  const SurfaceIndex target(patient);
  FittingOptions fo = options.fitting;
  fo.landmarks.clear();
  fo.estimatePose = joint;
  fo.estimateScale = joint && options.estimateScale;
  const int rounds = options.alignRigidly && options.poseEstimation == PoseEstimation::Alternating
    ? options.poseRefinements + 1
    : 1;
  bool converged = false;
  Vec3 patientCentre = Vec3::Zero();
  for (const auto& p : patient.points)
    patientCentre += p;
  patientCentre /= static_cast<double>(patient.points.size());
  const SurfaceReport meanReport = analyseSurface(mean);
  const double extent = (meanReport.boundsMax - meanReport.boundsMin).norm();
  FittingResult fit;
  for (int round = 0; round < rounds && !converged; ++round)
  {
    if (round > 0)
    {
      RigidAlignmentOptions refine = ro;
      refine.mirror = MirrorMode::Off; // the mirror is already in the transform
      refine.usePrincipalAxes = false;
      refine.progress = nullptr;
      TriMesh current = fit.fitted;
      current.points = transformPoints(r.transform, fit.fitted.points);
      if (r.mirrored)
        for (auto& t : current.triangles)
          std::swap(t[1], t[2]);
      const RigidAlignmentResult d = alignRigid(current, patient, refine);
      r.transform = d.transform * r.transform;
      fo.initialCoefficients = fit.coefficients;
      r.poseRefinements = round;
      // Pose change: translation at the model's centre plus rotation angle x extent.
      const Eigen::Matrix3d dR = d.transform.topLeftCorner<3, 3>() / d.scale;
      const double angle = std::acos(std::max(-1.0, std::min(1.0, (dR.trace() - 1.0) / 2.0)));
      const double change = (d.transform.topRightCorner<3, 1>() + (dR - Eigen::Matrix3d::Identity()) * patientCentre).norm() +
        angle * extent;
      converged = change < options.poseTolerance; // then this refit is the last
    }
    fo.initialPose = r.transform;
    const double from = 0.2 + 0.7 * round / rounds,
                 to = converged ? 0.9 : 0.2 + 0.7 * (round + 1) / rounds;
    fo.progress = [&](double f) { progress(from + (to - from) * f); };
    fit = fitShapeModel(model, target, fo);
    r.transform = fit.pose;
    r.fittingIterations += fit.iterations;
    r.fittingEvaluations += fit.evaluations;
  }
  r.fittingSeconds = seconds(fittingStart);
  r.scale = std::cbrt(std::abs(r.transform.topLeftCorner<3, 3>().determinant()));
  r.coefficients = fit.coefficients;
  r.rmsDistance = fit.rmsDistance;
  r.fitted = fit.fitted;
  r.fitted.points = transformPoints(r.transform, fit.fitted.points);

  // 3. Posterior of the coefficients given the fitted surface (point-to-plane observations).
  double s = options.observationNoise;
  if (!(s > 0))
    s = std::max(fit.rmsDistance, options.minimumNoise);
  r.noiseStandardDeviation = s;
  const std::vector<Vec3> normals = vertexNormals(fit.fitted);
  std::vector<int> ids;
  std::vector<Vec3> ns;
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (normals[i].squaredNorm() > 0)
    {
      ids.push_back(static_cast<int>(i));
      ns.push_back(normals[i]);
    }
  const Eigen::MatrixXd C = coefficientPosteriorCovariance(model, ids, ns, s * s);
  progress(0.95);

  // 4. Landmarks to the nearest patient vertex.
  const Mat3d A = r.transform.topLeftCorner<3, 3>();
  const PointIndex index(patient.points);
  for (const auto& l : model.landmarks)
  {
    TransferredLandmark t;
    t.label = l.label;
    t.modelPointId = l.pointId;
    const Vec3 offset = l.position - model.reference.points[static_cast<std::size_t>(l.pointId)];
    const Vec3 inModel = fit.fitted.points[static_cast<std::size_t>(l.pointId)] + offset;
    t.fitted = A * inModel + r.transform.topRightCorner<3, 1>();
    const auto [v, d2] = index.nearest(t.fitted);
    t.boneVertexId = v;
    t.position = patient.points[static_cast<std::size_t>(v)];
    t.distanceToFit = std::sqrt(d2);
    t.covariance = A * pointCovariance(model, C, l.pointId) * A.transpose();
    t.standardDeviation = std::sqrt(std::max(0.0, t.covariance.trace() / 3.0));
    const Eigen::SelfAdjointEigenSolver<Mat3d> es(t.covariance, Eigen::EigenvaluesOnly);
    t.largestStandardDeviation = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
    r.landmarks.push_back(t);
  }
  progress(1.0);
  return r;
}

} // namespace ligament
