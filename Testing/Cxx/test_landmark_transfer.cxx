// TransferLandmarks core (Filters/Core/LandmarkTransfer.h): a PCA model of synthetic shapes
// transfers its landmarks to a model instance moved by a known rigid transform (and
// mirrored); the posterior covariance against a Monte Carlo estimate; its behaviour with
// more data / less noise; the error cases.
#include "Extrusion.h" // vertexNormals
#include "GaussianProcess.h"
#include "LandmarkTransfer.h"
#include "ShapeAlignment.h"
#include "ShapeModelBuilder.h"

#include "gpmm_synthetic.h"

#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>

using namespace ligament;
using namespace ligament::testing;
using namespace gpmm_test;

namespace
{
const int kLandmarkIds[] = { 0, 40, 150, 300, 450, 600 };

/// boneLike(3) with a smooth bump at (+x, +y, z = 20): no mirror symmetry left, so the
/// principal-axis candidates of the rigid alignment are told apart clearly.
TriMesh asymmetricBone()
{
  TriMesh ref = boneLike(3);
  const Vec3 c(9, 6, 20);
  for (auto& p : ref.points)
  {
    const double f = 1.0 + 0.35 * std::exp(-(p - c).squaredNorm() / 100.0);
    p.x() *= f;
    p.y() *= f;
  }
  return ref;
}

/// A PCA model of 10 GP-deformed bone-like shapes (642 vertices), landmarks on 6 vertices.
ShapeModel syntheticPcaModel()
{
  const TriMesh ref = asymmetricBone();
  const std::vector<TriMesh> shapes = alignedGpSamples(ref, 20, 10, 100);
  PcaOptions po;
  for (int id : kLandmarkIds)
    po.referenceLandmarks.emplace_back("L" + std::to_string(id), shapes[0].points[static_cast<std::size_t>(id)]);
  return buildPcaModel(shapes, po);
}

/// x -> R (M x) + t, M = diag(-1, 1, 1) if mirrored; triangles flipped to stay outward.
TriMesh moved(const TriMesh& m, const Eigen::Matrix4d& T, bool flip)
{
  TriMesh out = m;
  out.points = transformPoints(T, m.points);
  if (flip)
    for (auto& t : out.triangles)
      std::swap(t[1], t[2]);
  return out;
}

Eigen::Matrix4d knownTransform(bool mirror)
{
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  if (mirror)
    R = R * Eigen::Vector3d(-1, 1, 1).asDiagonal();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = Vec3(30, -12, 55);
  return T;
}
} // namespace

TEST(LandmarkTransfer, TransfersToAMovedAndMirroredModelInstance)
{
  const ShapeModel model = syntheticPcaModel();
  ASSERT_EQ(model.landmarks.size(), 6u);
  const TriMesh instance = model.instance(randomCoefficients(model.rank(), 7, 1.5));
  for (bool mirror : { false, true })
  {
    const Eigen::Matrix4d T = knownTransform(mirror);
    const TriMesh patient = moved(instance, T, mirror);
    LandmarkTransferOptions opt;
    opt.rigid.mirror = mirror ? MirrorMode::On : MirrorMode::Off;
    const LandmarkTransferResult r = transferLandmarks(model, patient, opt);
    EXPECT_EQ(r.mirrored, mirror);
    ASSERT_EQ(r.landmarks.size(), 6u);
    std::cout << (mirror ? "mirrored" : "rigid") << ": fit RMS " << r.rmsDistance << " mm, s "
              << r.noiseStandardDeviation << " mm, pose refinements " << r.poseRefinements << "\n";
    EXPECT_LT(r.rmsDistance, 0.2);
    for (std::size_t l = 0; l < r.landmarks.size(); ++l)
    {
      const auto& t = r.landmarks[l];
      const Vec3 truth = patient.points[static_cast<std::size_t>(kLandmarkIds[l])];
      const double err = (t.position - truth).norm();
      std::cout << "  " << t.label << ": error " << err << " mm, fitted " << (t.fitted - truth).norm()
                << " mm, sd " << t.standardDeviation << " (largest " << t.largestStandardDeviation << ") mm\n";
      EXPECT_LT(err, 0.5) << t.label;
      EXPECT_LT((t.fitted - truth).norm(), 0.5) << t.label;
      EXPECT_NEAR(t.distanceToFit, (t.position - t.fitted).norm(), 1e-9);
      EXPECT_GE(t.largestStandardDeviation, t.standardDeviation - 1e-12);
      EXPECT_GT(t.standardDeviation, 0);
    }
    // Allowing both, Automatic finds the right handedness too.
    opt.rigid.mirror = MirrorMode::Auto;
    EXPECT_EQ(transferLandmarks(model, patient, opt).mirrored, mirror);
  }
}

TEST(LandmarkTransfer, JointPoseEstimationRecoversTheTransformBetterThanAlternating)
{
  const ShapeModel model = syntheticPcaModel();
  const Eigen::VectorXd truth = randomCoefficients(model.rank(), 7, 1.5);
  const TriMesh instance = model.instance(truth);
  for (bool mirror : { false, true })
  {
    const Eigen::Matrix4d T = knownTransform(mirror);
    const TriMesh patient = moved(instance, T, mirror);
    LandmarkTransferOptions opt;
    opt.rigid.mirror = mirror ? MirrorMode::On : MirrorMode::Off;
    ASSERT_EQ(opt.poseEstimation, PoseEstimation::Alternating); // the default
    const LandmarkTransferResult alt = transferLandmarks(model, patient, opt);
    opt.poseEstimation = PoseEstimation::Joint;
    const LandmarkTransferResult joint = transferLandmarks(model, patient, opt);
    opt.poseEstimation = PoseEstimation::Off;
    const LandmarkTransferResult off = transferLandmarks(model, patient, opt);
    const Eigen::Matrix3d dR = joint.transform.topLeftCorner<3, 3>() * T.topLeftCorner<3, 3>().transpose();
    const double angle = std::acos(std::min(1.0, (dR.trace() - 1.0) / 2.0)) * 180.0 / M_PI;
    const double shift = (joint.transform.topRightCorner<3, 1>() - T.topRightCorner<3, 1>()).norm();
    std::cout << (mirror ? "mirrored" : "rigid") << ": RMS joint " << joint.rmsDistance << " mm ("
              << joint.fittingEvaluations << " evaluations), alternating " << alt.rmsDistance << " mm ("
              << alt.fittingEvaluations << ", " << alt.poseRefinements << " refinements), off "
              << off.rmsDistance << " mm; joint pose error " << angle << " deg, " << shift << " mm\n";
    EXPECT_EQ(joint.mirrored, mirror);
    EXPECT_EQ(joint.poseRefinements, 0);
    EXPECT_LT(joint.rmsDistance, 0.02);
    EXPECT_LT(angle, 0.2);
    EXPECT_LT(shift, 0.2);
    EXPECT_LE(joint.rmsDistance, alt.rmsDistance);
    EXPECT_LE(alt.rmsDistance, off.rmsDistance + 1e-9);
    EXPECT_LT(joint.fittingEvaluations, alt.fittingEvaluations);
    // The fitted instance in the patient frame lies on the patient vertex for vertex.
    double corr = 0;
    for (std::size_t i = 0; i < patient.points.size(); ++i)
      corr += (joint.fitted.points[i] - patient.points[i]).norm();
    EXPECT_LT(corr / static_cast<double>(patient.points.size()), 0.2);
    for (std::size_t l = 0; l < joint.landmarks.size(); ++l)
      EXPECT_EQ(joint.landmarks[l].boneVertexId, kLandmarkIds[l]) << joint.landmarks[l].label;
  }
}

TEST(LandmarkTransfer, PosteriorMatchesMonteCarlo)
{
  // Small linear-Gaussian case: alpha ~ N(0, I), y_i = n_i^T (Q_i alpha) + e_i, e ~ N(0, s2).
  // The posterior mean estimate alpha_hat = C J^T y / s2 has error covariance C (the
  // posterior covariance): compare the landmark's s.d. with the empirical one.
  const TriMesh ref = boneLike(2); // 162 vertices
  LowRankOptions o;
  o.rank = 12;
  const ShapeModel model = lowRankApproximation(ref, *makeMultiScaleKernel({}), o);
  const std::vector<Vec3> normals = vertexNormals(ref);
  std::vector<int> ids;
  std::vector<Vec3> ns;
  for (int i = 0; i < model.numberOfPoints(); i += 4) // a sparse subset: visible uncertainty
  {
    ids.push_back(i);
    ns.push_back(normals[static_cast<std::size_t>(i)]);
  }
  const double s2 = 1.0;
  const Eigen::MatrixXd C = coefficientPosteriorCovariance(model, ids, ns, s2);
  const int k = model.rank();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(ids.size()), k);
  for (std::size_t o2 = 0; o2 < ids.size(); ++o2)
    J.row(static_cast<Eigen::Index>(o2)) = ns[o2].transpose() * model.basis.middleRows(3 * ids[o2], 3) *
      model.variance.cwiseSqrt().asDiagonal();
  const int p = 81;
  const Eigen::MatrixXd Qp = model.basis.middleRows(3 * p, 3) * model.variance.cwiseSqrt().asDiagonal();
  const Mat3d analytic = pointCovariance(model, C, p);
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Mat3d mc = Mat3d::Zero();
  const int draws = 4000;
  for (int d = 0; d < draws; ++d)
  {
    Eigen::VectorXd a(k), e(J.rows());
    for (int j = 0; j < k; ++j)
      a(j) = g(rng);
    for (Eigen::Index j = 0; j < e.size(); ++j)
      e(j) = std::sqrt(s2) * g(rng);
    const Eigen::VectorXd y = J * a + e;
    const Eigen::VectorXd ahat = C * J.transpose() * y / s2;
    const Vec3 err = Qp * (ahat - a);
    mc += err * err.transpose();
  }
  mc /= draws;
  const double sdA = std::sqrt(analytic.trace() / 3), sdMC = std::sqrt(mc.trace() / 3);
  std::cout << "landmark s.d.: posterior " << sdA << " mm, Monte Carlo " << sdMC << " mm, prior "
            << std::sqrt((Qp * Qp.transpose()).trace() / 3) << " mm\n";
  EXPECT_NEAR(sdMC / sdA, 1.0, 0.2);
  EXPECT_LT(sdA, std::sqrt((Qp * Qp.transpose()).trace() / 3)); // the data shrink the prior
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(std::sqrt(mc(i, i)), std::sqrt(analytic(i, i)), 0.2 * std::sqrt(analytic(i, i)));

  // No data: the prior. More points or less noise: smaller.
  const Eigen::MatrixXd none = coefficientPosteriorCovariance(model, {}, {}, s2);
  EXPECT_NEAR((none - Eigen::MatrixXd::Identity(k, k)).norm(), 0.0, 1e-12);
  std::vector<int> all;
  std::vector<Vec3> allN;
  for (int i = 0; i < model.numberOfPoints(); ++i)
  {
    all.push_back(i);
    allN.push_back(normals[static_cast<std::size_t>(i)]);
  }
  const double sdAll = std::sqrt(pointCovariance(model, coefficientPosteriorCovariance(model, all, allN, s2), p).trace() / 3);
  const double sdLowNoise = std::sqrt(pointCovariance(model, coefficientPosteriorCovariance(model, ids, ns, 0.1), p).trace() / 3);
  EXPECT_LT(sdAll, sdA);
  EXPECT_LT(sdLowNoise, sdA);
  // Full 3D observations of the landmark itself with tiny noise pin it down.
  const double sdPinned = std::sqrt(pointCovariance(model, coefficientPosteriorCovariance(model, { p }, {}, 1e-6), p).trace() / 3);
  EXPECT_LT(sdPinned, 2e-3);
}

TEST(LandmarkTransfer, UncertaintyShrinksWithLessNoiseAndMoreData)
{
  const ShapeModel model = syntheticPcaModel();
  const TriMesh patient = moved(model.instance(randomCoefficients(model.rank(), 9, 1.0)), knownTransform(false), false);
  LandmarkTransferOptions opt;
  opt.observationNoise = 1.0;
  const LandmarkTransferResult noisy = transferLandmarks(model, patient, opt);
  opt.observationNoise = 0.2;
  const LandmarkTransferResult precise = transferLandmarks(model, patient, opt);
  // Less noise: smaller s.d., same landmarks (more data: PosteriorMatchesMonteCarlo).
  for (std::size_t l = 0; l < noisy.landmarks.size(); ++l)
  {
    EXPECT_LT(precise.landmarks[l].standardDeviation, noisy.landmarks[l].standardDeviation);
    EXPECT_EQ(precise.landmarks[l].boneVertexId, noisy.landmarks[l].boneVertexId);
  }
  // Default: s = RMS fit distance (at least 0.05 mm).
  const LandmarkTransferResult automatic = transferLandmarks(model, patient, {});
  EXPECT_NEAR(automatic.noiseStandardDeviation, std::max(0.05, automatic.rmsDistance), 1e-12);
}

TEST(LandmarkTransfer, Errors)
{
  ShapeModel model = syntheticPcaModel();
  const TriMesh patient = model.instance(Eigen::VectorXd());
  ShapeModel bare = model;
  bare.landmarks.clear();
  EXPECT_TRUE(contains(messageOf([&] { transferLandmarks(bare, patient); }), "no landmarks"));
  ShapeModel detached = model;
  detached.landmarks[0].pointId = -1;
  EXPECT_TRUE(contains(messageOf([&] { transferLandmarks(detached, patient); }), "not attached"));
  TriMesh metres = patient;
  for (auto& p : metres.points)
    p *= 1e-3;
  EXPECT_TRUE(contains(messageOf([&] { transferLandmarks(model, metres); }), "metre"));
  EXPECT_TRUE(contains(messageOf([&] { transferLandmarks(model, TriMesh{}); }), "empty"));
  EXPECT_NE(messageOf([&] { transferLandmarks(ShapeModel{}, patient); }), "<no InputError>");
  EXPECT_TRUE(contains(messageOf([&] { coefficientPosteriorCovariance(model, { 0 }, {}, 0.0); }), "> 0"));
}
