// Gaussian process morphable models: kernels, low-rank approximation against the exact kernel
// matrix, the posterior model, registration of a GP-deformed bone, PCA of known modes, the
// model-building pipeline, leave-one-out, and the error cases. Synthetic meshes only.
#include "GaussianProcess.h"
#include "ShapeAlignment.h"
#include "ShapeModelBuilder.h"
#include "RigidAlignment.h" // transformPoints
#include "ShapeModelFitting.h"
#include "SpatialSearch.h"

#include "gpmm_synthetic.h"

#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <random>
#include <string>

using namespace ligament;
using namespace ligament::testing;
using namespace gpmm_test;


TEST(GaussianProcess, GaussianKernelConvention)
{
  const GaussianKernel k(4.0, 10.0);
  const Vec3 x(0, 0, 0), y(10, 0, 0);
  // s * exp(-|x-y|^2 / sigma^2): at distance sigma, s / e.
  EXPECT_NEAR(k(x, y)(0, 0), 4.0 / std::exp(1.0), 1e-14);
  EXPECT_NEAR(k(x, y)(1, 1), 4.0 / std::exp(1.0), 1e-14);
  EXPECT_EQ(k(x, y)(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(k(x, x)(2, 2), 4.0);
  const KernelPtr sum = makeGaussianKernel(1.0, 5.0) + makeGaussianKernel(2.0, 50.0);
  EXPECT_NEAR((*sum)(x, y)(0, 0), std::exp(-4.0) + 2.0 * std::exp(-0.04), 1e-14);
  const KernelPtr scaled = 3.0 * sum;
  EXPECT_NEAR((*scaled)(x, y)(2, 2), 3.0 * (std::exp(-4.0) + 2.0 * std::exp(-0.04)), 1e-14);
  EXPECT_TRUE(scaled->isDiagonal());
}

TEST(GaussianProcess, SampleCovarianceKernelIsTheSampleCovariance)
{
  const std::vector<Vec3> pts = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } };
  std::vector<std::vector<Vec3>> defs = {
    { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } },
    { { -1, 0, 0 }, { 0, -1, 0 }, { 0, 0, -1 } },
    { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } },
  };
  const SampleCovarianceKernel k(pts, defs);
  // mean 0; cov(u(p0), u(p1)) = (1/2) [ (1,0,0)(0,1,0)^T + (-1,0,0)(0,-1,0)^T ] = e_x e_y^T.
  const Mat3 c = k(pts[0], pts[1]);
  EXPECT_NEAR(c(0, 1), 1.0, 1e-14);
  EXPECT_NEAR(c.norm(), 1.0, 1e-14);
  EXPECT_NEAR(k(pts[2], pts[2])(2, 2), 1.0, 1e-14);
  // Nearest-neighbour lookup off the points.
  EXPECT_NEAR(k(Vec3(0.1, 0, 0), Vec3(0.9, 0.05, 0))(0, 1), 1.0, 1e-14);
  EXPECT_TRUE(contains(messageOf([&] { SampleCovarianceKernel(pts, { defs[0] }); }), "at least 2"));
}

TEST(GaussianProcess, LowRankMatchesExactKernelMatrix)
{
  const TriMesh ref = boneLike(2); // 162 vertices, 486 x 486 kernel matrix
  const KernelPtr k = makeGaussianKernel(9.0, 30.0) + makeGaussianKernel(1.0, 10.0);
  const Eigen::MatrixXd K = kernelMatrix(ref.points, *k);
  const double tol = 1e-6;
  for (auto method : { LowRankOptions::Method::PivotedCholesky, LowRankOptions::Method::Nystrom })
  {
    LowRankOptions o;
    o.method = method;
    o.rank = 486;
    o.relativeTolerance = tol;
    o.nystromPoints = 162;
    double lastProgress = -1;
    bool monotone = true;
    o.progress = [&](double f) {
      monotone = monotone && f >= lastProgress;
      lastProgress = f;
    };
    const ShapeModel m = lowRankApproximation(ref, *k, o);
    SCOPED_TRACE(method == LowRankOptions::Method::Nystrom ? "Nystrom" : "PivotedCholesky");
    ASSERT_GE(m.rank(), 1);
    EXPECT_LT(m.rank(), 486); // a smooth kernel has fast-decaying spectrum
    const Eigen::MatrixXd approx = m.basis * m.variance.asDiagonal() * m.basis.transpose();
    // Residual trace within the relative tolerance; entries within it too.
    EXPECT_LE((K - approx).trace(), 1.01 * tol * K.trace());
    // |R_ij| <= max_i R_ii <= trace R for the PSD residual R.
    EXPECT_LE((K - approx).cwiseAbs().maxCoeff(), 1.01 * tol * K.trace());
    // Orthonormal basis, non-increasing positive variances, mean = reference.
    EXPECT_LT((m.basis.transpose() * m.basis - Eigen::MatrixXd::Identity(m.rank(), m.rank()))
                .cwiseAbs().maxCoeff(), 1e-9);
    for (int i = 1; i < m.rank(); ++i)
      EXPECT_LE(m.variance(i), m.variance(i - 1) * (1 + 1e-12));
    EXPECT_GT(m.variance.minCoeff(), 0.0);
    EXPECT_NEAR((m.instance(Eigen::VectorXd()).points[7] - ref.points[7]).norm(), 0.0, 1e-12);
    EXPECT_TRUE(monotone);
    EXPECT_DOUBLE_EQ(lastProgress, 1.0);
  }
  // A rank stop (21: whole triples, the kernel is isotropic): the best rank-r approximation
  // has the r largest eigenvalues of K.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K);
  const Eigen::VectorXd ev = es.eigenvalues().reverse();
  LowRankOptions o;
  o.rank = 21;
  const ShapeModel m = lowRankApproximation(ref, *k, o);
  EXPECT_EQ(m.rank(), 21);
  // Pivoted Cholesky gives a lower bound (K - approx is PSD): each variance is at most the
  // exact eigenvalue, and with the oversampling close to it.
  for (int i = 0; i < 21; ++i)
  {
    EXPECT_LE(m.variance(i), ev(i) * (1 + 1e-9)) << i;
    EXPECT_GE(m.variance(i), 0.9 * ev(i)) << i;
  }
  EXPECT_GE(m.variance.sum(), 0.98 * ev.head(21).sum());
  // Nystrom with the Spectra solver path (3m > 1500): farthest-point and random subsets.
  const TriMesh big = boneLike(3); // 642 vertices
  for (auto sampling : { LowRankOptions::Sampling::FarthestPoint, LowRankOptions::Sampling::Random })
  {
    LowRankOptions on;
    on.method = LowRankOptions::Method::Nystrom;
    on.sampling = sampling;
    on.rank = 60;
    on.nystromPoints = 520;
    const ShapeModel mn = lowRankApproximation(big, *k, on);
    LowRankOptions oc;
    oc.rank = 60;
    const ShapeModel mc = lowRankApproximation(big, *k, oc);
    ASSERT_EQ(mn.rank(), 60);
    EXPECT_NEAR(mn.variance(0), mc.variance(0), 1e-3 * mc.variance(0));
    EXPECT_NEAR(mn.variance.sum(), mc.variance.sum(), 5e-3 * mc.variance.sum());
  }
}

TEST(GaussianProcess, PosteriorHonoursObservedLandmarks)
{
  const TriMesh ref = boneLike(3);
  const KernelPtr k = makeMultiScaleKernel({ 4.0, 15.0, 25.0, 80.0 });
  LowRankOptions o;
  o.rank = 80;
  const ShapeModel prior = lowRankApproximation(ref, *k, o);
  std::vector<PointObservation> obs;
  const int ids[] = { 0, 50, 200, 400, 600 };
  const Vec3 moves[] = { { 1, 0, 0 }, { 0, -1.5, 0 }, { 0, 0, 2 }, { -1, 1, 0 }, { 0.5, 0.5, -1 } };
  for (int i = 0; i < 5; ++i)
    obs.push_back({ ids[i], ref.points[static_cast<std::size_t>(ids[i])] + moves[i] });
  const PosteriorResult post = posteriorModel(prior, obs, 1e-4);
  ASSERT_EQ(post.model.rank(), prior.rank());
  const TriMesh meanMesh = post.model.instance(Eigen::VectorXd());
  for (const auto& ob : obs)
    EXPECT_LT((meanMesh.points[static_cast<std::size_t>(ob.pointId)] - ob.position).norm(), 0.05)
      << "point " << ob.pointId;
  // The posterior's variance at an observed point is (close to) the noise; far away it keeps
  // (most of) the prior's.
  auto pointVariance = [](const ShapeModel& m, int id) {
    const Eigen::MatrixXd rows = m.basis.middleRows(3 * id, 3);
    return (rows * m.variance.asDiagonal() * rows.transpose()).trace();
  };
  EXPECT_LT(pointVariance(post.model, 200), 0.01 * pointVariance(prior, 200));
  EXPECT_LT(pointVariance(post.model, 200), 3 * 3e-4);
  EXPECT_LT((post.model.basis.transpose() * post.model.basis -
              Eigen::MatrixXd::Identity(post.model.rank(), post.model.rank())).cwiseAbs().maxCoeff(), 1e-9);
  // The coefficient covariance is s2 (Q^T Q + s2 I)^-1: symmetric positive definite.
  EXPECT_LT((post.coefficientCovariance - post.coefficientCovariance.transpose()).norm(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(post.coefficientCovariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  // Errors.
  EXPECT_TRUE(contains(messageOf([&] { posteriorModel(prior, {}, 1e-4); }), "no observations"));
  EXPECT_TRUE(contains(messageOf([&] { posteriorModel(prior, obs, 0.0); }), "noise variance"));
  EXPECT_TRUE(contains(messageOf([&] { posteriorModel(prior, { { 99999, Vec3::Zero() } }, 1e-4); }),
    "outside"));
}

TEST(ShapeModelFitting, RegistersAGpDeformedBoneBack)
{
  const TriMesh ref = boneLike(4); // 2562 vertices
  LowRankOptions o;
  o.rank = 100;
  const ShapeModel model = lowRankApproximation(ref, *makeMultiScaleKernel({}), o);
  const Eigen::VectorXd truth = randomCoefficients(model.rank(), 7, 2.0);
  const TriMesh target = model.instance(truth);
  FittingOptions fo;
  const int lmIds[] = { 0, 300, 700, 1200, 1800, 2500 };
  for (int id : lmIds)
    fo.landmarks.push_back({ id, target.points[static_cast<std::size_t>(id)] });
  double last = 0;
  fo.progress = [&](double f) { last = f; };
  const FittingResult fit = fitShapeModel(model, target, fo);
  ASSERT_EQ(fit.fitted.points.size(), ref.points.size());
  EXPECT_EQ(fit.fitted.triangles, ref.triangles);
  double corr = 0;
  for (std::size_t i = 0; i < ref.points.size(); ++i)
    corr += (fit.fitted.points[i] - target.points[i]).norm();
  corr /= static_cast<double>(ref.points.size());
  std::cout << "registration: mean surface distance " << fit.meanDistance << " mm, RMS "
            << fit.rmsDistance << ", max " << fit.maxDistance << "; mean vertex correspondence error "
            << corr << " mm; iterations " << fit.iterations << ", evaluations " << fit.evaluations << "\n";
  EXPECT_LT(fit.meanDistance, 0.1);
  EXPECT_EQ(fit.landmarkDistance.size(), 6u);
  for (double d : fit.landmarkDistance)
    EXPECT_LT(d, 0.5);
  // Tangential sliding along the surface is only held by the prior and the landmarks.
  EXPECT_LT(corr, 1.0);
  EXPECT_DOUBLE_EQ(last, 1.0);
  ASSERT_EQ(fit.residual.size(), ref.points.size());

  // Without landmarks the surface is still matched.
  FittingOptions plain;
  const FittingResult fit2 = fitShapeModel(model, target, plain);
  EXPECT_LT(fit2.meanDistance, 0.1);
}

// A PCA model (7 modes) of GP-deformed copies of an asymmetric bone (a bump on one side),
// aligned to it so that the modes carry shape, not pose.
static ShapeModel asymmetricBonePcaModel()
{
  TriMesh ref = boneLike(3);
  for (auto& p : ref.points)
    p.x() *= 1.0 + 0.3 * std::exp(-(p - Vec3(9, 6, 20)).squaredNorm() / 100.0);
  return buildPcaModel(alignedGpSamples(ref, 20, 8, 50), PcaOptions{});
}

TEST(ShapeModelFitting, JointPoseAndShapeRecoverAKnownRigidMotion)
{
  // A PCA model (7 modes) of GP-deformed copies of an asymmetric bone, aligned to it so that
  // the modes carry shape, not pose (a GP model itself contains near-rigid deformations, so
  // there pose and shape are not separable). The target is an instance moved by a known
  // rigid transform (and, second, mirrored); the fit starts from a pose 8 degrees and 4 mm off.
  const ShapeModel model = asymmetricBonePcaModel();
  const Eigen::VectorXd truth = randomCoefficients(model.rank(), 3, 1.0);
  const TriMesh instance = model.instance(truth);
  for (bool mirror : { false, true })
  {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
    if (mirror)
      T.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>() * Eigen::Vector3d(-1, 1, 1).asDiagonal();
    T.topRightCorner<3, 1>() = Vec3(25, -10, 40);
    TriMesh target = instance;
    target.points = transformPoints(T, instance.points);
    Eigen::Matrix4d off = Eigen::Matrix4d::Identity();
    off.topLeftCorner<3, 3>() = Eigen::AngleAxisd(8.0 * M_PI / 180.0, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
    off.topRightCorner<3, 1>() = Vec3(2, -3, 1.5);
    FittingOptions fo;
    fo.initialPose = off * T;
    fo.estimatePose = true;
    const FittingResult fit = fitShapeModel(model, target, fo);
    const Eigen::Matrix3d dR = fit.pose.topLeftCorner<3, 3>() * T.topLeftCorner<3, 3>().transpose();
    const double angle = std::acos(std::min(1.0, (dR.trace() - 1.0) / 2.0)) * 180.0 / M_PI;
    double corr = 0;
    for (std::size_t i = 0; i < instance.points.size(); ++i)
      corr += (fit.pose.topLeftCorner<3, 3>() * fit.fitted.points[i] + fit.pose.topRightCorner<3, 1>() -
        target.points[i]).norm();
    corr /= static_cast<double>(instance.points.size());
    std::cout << (mirror ? "mirrored" : "rigid") << " joint fit: RMS " << fit.rmsDistance
              << " mm, rotation error " << angle << " deg, translation error "
              << (fit.pose.topRightCorner<3, 1>() - T.topRightCorner<3, 1>()).norm()
              << " mm, mean correspondence error " << corr << " mm, " << fit.evaluations << " evaluations\n";
    const double det = fit.pose.topLeftCorner<3, 3>().determinant();
    EXPECT_NEAR(det, mirror ? -1.0 : 1.0, 1e-9);
    EXPECT_LT(fit.rmsDistance, 1e-3);
    EXPECT_LT(angle, 0.01);
    EXPECT_LT(corr, 0.01);
    // The same start with the pose held fixed cannot undo the 8 degrees.
    fo.estimatePose = false;
    const FittingResult fixed = fitShapeModel(model, target, fo);
    EXPECT_GT(fixed.rmsDistance, 5 * fit.rmsDistance);
    EXPECT_TRUE(fixed.pose.isApprox(fo.initialPose));
  }
  // A pose held fixed at the exact transform gives the fit of the unmoved instance.
  FittingOptions at;
  at.initialPose = Eigen::Matrix4d::Identity();
  at.initialPose.topRightCorner<3, 1>() = Vec3(5, 6, 7);
  TriMesh shifted = instance;
  for (auto& p : shifted.points)
    p += Vec3(5, 6, 7);
  const FittingResult a = fitShapeModel(model, shifted, at);
  const FittingResult b = fitShapeModel(model, instance, FittingOptions{});
  EXPECT_NEAR(a.rmsDistance, b.rmsDistance, 1e-6);
  EXPECT_LT((a.coefficients - b.coefficients).norm(), 1e-3 * (1.0 + b.coefficients.norm()));
  EXPECT_LT((b.coefficients - truth).norm(), 0.05 * (1.0 + truth.norm()));
}

TEST(ShapeModelFitting, JointSimilarityRecoversAKnownScale)
{
  // As above, the target an instance moved by a similarity: scale 1.08 or 0.92 (and a
  // rotation, translation, second a mirror). The PCA model has no scale mode, so only the
  // seventh pose parameter (log scale, exact gradient) can match it; the fit starts at scale
  // 1, 8 degrees and 4 mm off.
  const ShapeModel model = asymmetricBonePcaModel();
  const Eigen::VectorXd truth = randomCoefficients(model.rank(), 3, 1.0);
  const TriMesh instance = model.instance(truth);
  for (const auto& [scale, mirror] : { std::pair<double, bool>{ 1.08, false }, { 0.92, true } })
  {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
    if (mirror)
      R = R * Eigen::Vector3d(-1, 1, 1).asDiagonal();
    T.topLeftCorner<3, 3>() = scale * R;
    T.topRightCorner<3, 1>() = Vec3(25, -10, 40);
    TriMesh target = instance;
    target.points = transformPoints(T, instance.points);
    Eigen::Matrix4d off = Eigen::Matrix4d::Identity();
    off.topLeftCorner<3, 3>() = Eigen::AngleAxisd(8.0 * M_PI / 180.0, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
    off.topRightCorner<3, 1>() = Vec3(2, -3, 1.5);
    Eigen::Matrix4d start = off * T;
    start.topLeftCorner<3, 3>() /= scale; // rigid start
    FittingOptions fo;
    fo.initialPose = start;
    fo.estimatePose = true;
    fo.estimateScale = true;
    const FittingResult fit = fitShapeModel(model, target, fo);
    double corr = 0;
    for (std::size_t i = 0; i < instance.points.size(); ++i)
      corr += (fit.pose.topLeftCorner<3, 3>() * fit.fitted.points[i] + fit.pose.topRightCorner<3, 1>() -
        target.points[i]).norm();
    corr /= static_cast<double>(instance.points.size());
    const Eigen::Matrix3d dR = fit.pose.topLeftCorner<3, 3>() / fit.scale * R.transpose();
    const double angle = std::acos(std::min(1.0, (dR.trace() - 1.0) / 2.0)) * 180.0 / M_PI;
    std::cout << "similarity joint fit (scale " << scale << (mirror ? ", mirrored" : "") << "): scale "
              << fit.scale << ", RMS " << fit.rmsDistance << " mm, rotation error " << angle
              << " deg, mean correspondence error " << corr << " mm, " << fit.evaluations << " evaluations\n";
    EXPECT_NEAR(fit.scale, scale, 1e-4);
    EXPECT_EQ((fit.pose.topLeftCorner<3, 3>().determinant() < 0), mirror);
    EXPECT_LT(fit.rmsDistance, 1e-3);
    EXPECT_LT(angle, 0.01);
    EXPECT_LT(corr, 0.01);
    // The rigid joint fit from the same start cannot absorb the scale.
    fo.estimateScale = false;
    const FittingResult rigidFit = fitShapeModel(model, target, fo);
    EXPECT_NEAR(rigidFit.scale, 1.0, 1e-9);
    EXPECT_GT(rigidFit.rmsDistance, 20 * fit.rmsDistance);
    // The scale stays within maximumScaleChange of the start.
    fo.estimateScale = true;
    fo.maximumScaleChange = 1.02;
    const FittingResult bounded = fitShapeModel(model, target, fo);
    EXPECT_LE(std::abs(std::log(bounded.scale)), std::log(1.02) + 1e-9);
  }
  FittingOptions bad;
  bad.estimateScale = true;
  bad.maximumScaleChange = 1.0;
  EXPECT_TRUE(contains(messageOf([&] { fitShapeModel(model, instance, bad); }), "maximum scale change"));
  // A similarity start is accepted (the scale is part of the pose).
  FittingOptions scaled;
  scaled.initialPose.topLeftCorner<3, 3>() *= 1.1;
  TriMesh bigger = instance;
  for (auto& p : bigger.points)
    p *= 1.1;
  const FittingResult b = fitShapeModel(model, bigger, scaled);
  EXPECT_NEAR(b.scale, 1.1, 1e-12);
  EXPECT_LT(b.rmsDistance, 1e-2);
}

TEST(ShapeModelFitting, Errors)
{
  const TriMesh ref = boneLike(2);
  LowRankOptions o;
  o.rank = 10;
  const ShapeModel model = lowRankApproximation(ref, *makeGaussianKernel(4, 20), o);
  FittingOptions fo;
  fo.iterations = { 10, 10 };
  EXPECT_TRUE(contains(messageOf([&] { fitShapeModel(model, ref, fo); }), "same length"));
  fo = {};
  fo.coefficientBound = 0;
  EXPECT_TRUE(contains(messageOf([&] { fitShapeModel(model, ref, fo); }), "bound"));
  fo = {};
  fo.landmarks = { { 5000, Vec3::Zero() } };
  EXPECT_TRUE(contains(messageOf([&] { fitShapeModel(model, ref, fo); }), "outside"));
  EXPECT_TRUE(contains(messageOf([&] { fitShapeModel(model, TriMesh{}, FittingOptions{}); }), "empty"));
  fo = {};
  fo.initialPose(0, 0) = 2.0; // a scale, not a rigid transform
  EXPECT_TRUE(contains(messageOf([&] { fitShapeModel(model, ref, fo); }), "rigid transform"));
}

TEST(ShapeModelBuilder, PcaRecoversKnownModesAndVariances)
{
  const TriMesh base = boneLike(3);
  const int N = static_cast<int>(base.points.size());
  const int n = 7;
  // Three orthonormal 3N modes (smooth fields, orthonormalised) and known variances.
  Eigen::MatrixXd U(3 * N, 3);
  for (int i = 0; i < N; ++i)
  {
    const Vec3& p = base.points[static_cast<std::size_t>(i)];
    U.block<3, 1>(3 * i, 0) = Vec3(p.z() / 40, 0, 0);
    U.block<3, 1>(3 * i, 1) = Vec3(0, std::sin(p.z() / 20), 0);
    U.block<3, 1>(3 * i, 2) = Vec3(0, 0, p.x() * p.y() / 100);
  }
  U = Eigen::HouseholderQR<Eigen::MatrixXd>(U).householderQ() * Eigen::MatrixXd::Identity(3 * N, 3);
  const Eigen::Vector3d var(16.0, 4.0, 1.0);
  // Coefficients: zero-mean, orthogonal columns with |c_j|^2 = var_j (n - 1).
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::MatrixXd C(n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j)
      C(i, j) = g(rng);
  C.rowwise() -= C.colwise().mean();
  C = Eigen::HouseholderQR<Eigen::MatrixXd>(C).householderQ() * Eigen::MatrixXd::Identity(n, 3);
  for (int j = 0; j < 3; ++j)
    C.col(j) *= std::sqrt(var(j) * (n - 1)) / C.col(j).norm();
  std::vector<TriMesh> meshes;
  for (int s = 0; s < n; ++s)
  {
    TriMesh m = base;
    const Eigen::VectorXd d = U * C.row(s).transpose();
    for (int i = 0; i < N; ++i)
      m.points[static_cast<std::size_t>(i)] += d.segment<3>(3 * i);
    meshes.push_back(m);
  }
  PcaOptions po;
  po.referenceLandmarks = { { "tip", base.points[5] + Vec3(0.01, 0, 0) } };
  const ShapeModel model = buildPcaModel(meshes, po);
  ASSERT_EQ(model.rank(), 3);
  for (int j = 0; j < 3; ++j)
  {
    EXPECT_NEAR(model.variance(j), var(j), 1e-9 * var(0));
    EXPECT_NEAR(std::abs(model.basis.col(j).dot(U.col(j))), 1.0, 1e-9) << "mode " << j;
  }
  for (int i = 0; i < N; ++i)
    EXPECT_LT((model.mean.segment<3>(3 * i) - base.points[static_cast<std::size_t>(i)]).norm(), 1e-9);
  ASSERT_EQ(model.landmarks.size(), 1u);
  EXPECT_EQ(model.landmarks[0].pointId, 5);
  EXPECT_EQ(model.landmarks[0].label, "tip");
  // Noise variance: subtracted from the sample variances, stored.
  po.noiseVariance = 0.5;
  const ShapeModel noisy = buildPcaModel(meshes, po);
  EXPECT_NEAR(noisy.variance(2), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(noisy.noiseVariance, 0.5);
  po.noiseVariance = 0;
  po.maxModes = 2;
  EXPECT_EQ(buildPcaModel(meshes, po).rank(), 2);
}

TEST(GaussianProcess, SampleCovarianceKernelLowRankEqualsPca)
{
  // The low-rank approximation of the sample-covariance kernel of training deformations is the
  // PCA of the training shapes: same variances, same modes up to sign.
  const TriMesh base = boneLike(2);
  const int N = static_cast<int>(base.points.size());
  std::vector<TriMesh> shapes;
  std::vector<std::vector<Vec3>> defs;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int s = 0; s < 6; ++s)
  {
    const double a = 2 * g(rng), b = g(rng), c = 0.5 * g(rng);
    TriMesh m = base;
    std::vector<Vec3> d(static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i)
    {
      const Vec3& p = base.points[static_cast<std::size_t>(i)];
      d[static_cast<std::size_t>(i)] = Vec3(a * p.z() / 40, b * std::sin(p.z() / 20), c * p.x() / 12);
      m.points[static_cast<std::size_t>(i)] += d[static_cast<std::size_t>(i)];
    }
    shapes.push_back(m);
    defs.push_back(d);
  }
  const ShapeModel pca = buildPcaModel(shapes);
  ASSERT_EQ(pca.rank(), 3);
  LowRankOptions o;
  o.rank = 3;
  const ShapeModel gp = lowRankApproximation(base, SampleCovarianceKernel(base.points, defs), o);
  ASSERT_EQ(gp.rank(), 3);
  for (int j = 0; j < 3; ++j)
  {
    EXPECT_NEAR(gp.variance(j), pca.variance(j), 1e-9 * pca.variance(0)) << j;
    EXPECT_NEAR(std::abs(gp.basis.col(j).dot(pca.basis.col(j))), 1.0, 1e-8) << j;
  }
}

TEST(ShapeModelBuilder, Errors)
{
  const TriMesh a = boneLike(2), b = boneLike(3);
  EXPECT_TRUE(contains(messageOf([&] { buildPcaModel({ a }); }), "at least 2"));
  const std::string diff = messageOf([&] { buildPcaModel({ a, b }); });
  EXPECT_TRUE(contains(diff, "mesh 1 has 642 vertices but mesh 0 has 162")) << diff;
  EXPECT_TRUE(contains(diff, "correspondence")) << diff;
  EXPECT_TRUE(contains(messageOf([&] { buildPcaModel({ a, a }); }), "do not vary"));
  EXPECT_TRUE(contains(messageOf([&] { buildShapeModel({ a }, {}); }), "at least 2"));
  ModelBuildingOptions bad;
  bad.kernel.landmarkSigma = 0;
  EXPECT_TRUE(contains(messageOf([&] { buildShapeModel({ a, a }, {}, bad); }), "LandmarkSigma"));
  bad = {};
  bad.kernel.boneScale = -1;
  EXPECT_TRUE(contains(messageOf([&] { buildShapeModel({ a, a }, {}, bad); }), "BoneScale"));
  bad = {};
  bad.lowRank.rank = 3 * 162 + 1;
  const std::string rank = messageOf([&] { buildShapeModel({ a, a }, {}, bad); });
  EXPECT_TRUE(contains(rank, "rank 487 is impossible")) << rank;
  bad = {};
  bad.referenceIndex = 5;
  EXPECT_TRUE(contains(messageOf([&] { buildShapeModel({ a, a }, {}, bad); }), "reference index"));
  const LandmarkSet la = { { "P", a.points[0] }, { "D", a.points[1] } };
  const LandmarkSet lb = { { "P", a.points[0] } };
  const std::string miss = messageOf([&] { buildShapeModel({ a, a }, { la, lb }); });
  EXPECT_TRUE(contains(miss, "landmark 'D' is missing from shape 1")) << miss;
  EXPECT_TRUE(contains(messageOf([&] { buildShapeModel({ a, a }, { la }); }), "one landmark set per shape"));
  EXPECT_TRUE(contains(messageOf([&] { crossValidateShapeModel({ a, a }, {}); }), "at least 3"));
  EXPECT_TRUE(contains(messageOf([&] { GaussianKernel(1.0, -2.0); }), "sigma"));
}

TEST(ShapeModelBuilder, MixedUnitsAreRefusedNamingTheShapes)
{
  // one rule, kMaxUnitsRatio (8x, as RigidAlign's): 7.9x apart is one unit, 8.1x is not
  const TriMesh a = boneLike(2);
  auto scaled = [&](double k) {
    TriMesh m = a;
    for (auto& p : m.points)
      p *= k;
    return m;
  };
  EXPECT_EQ(kMaxUnitsRatio, 8.0);
  EXPECT_NO_THROW(requireComparableExtents({ a, scaled(7.9), scaled(2.0) }, "shape model"));
  const std::string msg =
    messageOf([&] { requireComparableExtents({ scaled(2.0), a, scaled(8.1 * 2.0) }, "shape model"); });
  EXPECT_TRUE(contains(msg, "shape model: mixed units: shape 1 is ")) << msg;
  EXPECT_TRUE(contains(msg, "mm in its largest extent and shape 2 ")) << msg;
  EXPECT_TRUE(contains(msg, "more than 8x apart")) << msg;
  EXPECT_TRUE(contains(msg, "scale them all to millimetres")) << msg;
  // buildShapeModel applies it before any work (cm beside mm)
  const std::string built = messageOf([&] { buildShapeModel({ a, a, scaled(0.1) }, {}); });
  EXPECT_TRUE(contains(built, "mixed units: shape 2 is")) << built;
}

TEST(ShapeAlignment, RecoversARigidMotion)
{
  const TriMesh fixed = boneLike(3);
  const RigidMotion m = smallMotion(Vec3(1, 2, 0.5), 0.5, Vec3(5, -3, 8));
  const TriMesh moving = transformed(fixed, m);
  const RigidAlignmentResult r = alignRigid(moving, fixed);
  EXPECT_LT(r.rmsDistanceAll, 1e-3);
  const RigidMotion back = rigidMotion(r.transform).after(m);
  EXPECT_LT((back.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-3);
  EXPECT_LT(back.translation.norm(), 1e-2);
}

TEST(ShapeModelBuilder, PipelineAndLeaveOneOut)
{
  // Training set: a reference bone and GP deformations of it, each moved rigidly; landmarks at
  // known vertices (moved along).
  const TriMesh ref = boneLike(3);
  LowRankOptions o;
  o.rank = 60;
  const ShapeModel gen = lowRankApproximation(ref, *makeMultiScaleKernel({}), o);
  const int lmIds[] = { 0, 100, 250, 400, 600 };
  const char* names[] = { "A", "B", "C", "D", "E" };
  std::vector<TriMesh> shapes;
  std::vector<LandmarkSet> lms;
  std::vector<TriMesh> truth;
  for (int s = 0; s < 5; ++s)
  {
    const TriMesh d = s == 0 ? ref : gen.instance(randomCoefficients(gen.rank(), 100 + s, 2.0));
    truth.push_back(d);
    const RigidMotion m = s == 0 ? RigidMotion{} : smallMotion(Vec3(0.3, 1, 0.2), 0.1 * s, Vec3(s, -s, 2 * s));
    shapes.push_back(transformed(d, m));
    LandmarkSet l;
    for (int j = 0; j < 5; ++j)
      l.emplace_back(names[j], m.apply(d.points[static_cast<std::size_t>(lmIds[j])]));
    lms.push_back(l);
  }
  ModelBuildingOptions bo;
  bo.lowRank.rank = 60;
  std::vector<double> progress;
  bo.progress = [&](double f) { progress.push_back(f); };
  const ModelBuildingResult r = buildShapeModel(shapes, lms, bo);
  EXPECT_EQ(r.model.rank(), 4);
  EXPECT_EQ(r.model.numberOfPoints(), static_cast<int>(ref.points.size()));
  ASSERT_EQ(r.model.landmarks.size(), 5u);
  for (int j = 0; j < 5; ++j)
    EXPECT_EQ(r.model.landmarks[static_cast<std::size_t>(j)].pointId, lmIds[j]);
  for (int s = 1; s < 5; ++s)
  {
    EXPECT_LT(r.registrationMeanDistance[static_cast<std::size_t>(s)], 0.1) << "shape " << s;
    // Correspondence at the landmarks after alignment.
    for (int j = 0; j < 5; ++j)
      EXPECT_LT((r.registered[static_cast<std::size_t>(s)].points[static_cast<std::size_t>(lmIds[j])] -
                  r.alignedLandmarks[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)].second).norm(), 0.5);
  }
  ASSERT_FALSE(progress.empty());
  for (std::size_t i = 1; i < progress.size(); ++i)
    EXPECT_GE(progress[i], progress[i - 1] - 1e-12);
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);

  ModelBuildingOptions co = bo;
  co.progress = nullptr;
  const CrossValidationResult cv = crossValidateShapeModel(shapes, lms, co);
  ASSERT_EQ(cv.rows.size(), 5u);
  ASSERT_EQ(cv.landmarkLabels.size(), 5u);
  for (const auto& row : cv.rows)
  {
    EXPECT_EQ(row.landmarkError.size(), 5u);
    EXPECT_TRUE(std::isfinite(row.meanDistance));
    EXPECT_GE(row.meanDistance, 0.0);
    std::cout << "LOO shape " << row.shape << ": mean " << row.meanDistance << " mm, RMS "
              << row.rmsDistance << ", landmark A " << row.landmarkError[0] << " mm\n";
  }
}

TEST(ShapeModelBuilder, LandmarksHoldTheShaftPositionOfALongerBone)
{
  // A longer copy of the bone (stretched by 25% along its length axis z) moved rigidly by m,
  // with landmarks at corresponding (stretched, moved) positions. The landmarks are placed
  // symmetrically (diagonal covariance), so their Kabsch fit undoes m's rotation exactly
  // despite the stretch; surface ICP alone between bones of different lengths is free to
  // slide and tilt the shape along the shaft. Landmark-weighted ICP (the default) must stay
  // near the landmark fit; the landmark fit alone (surfaceAlignment off) is exactly Kabsch.
  const TriMesh ref = boneLike(3);
  TriMesh longer = ref;
  for (auto& p : longer.points)
    p.z() *= 1.25;
  const RigidMotion m = smallMotion(Vec3(0.3, 1, 0.2), 0.2, Vec3(4, -3, 10));
  const Vec3 at[] = { { 10, 0, 20 }, { -10, 0, 20 }, { 10, 0, -20 }, { -10, 0, -20 }, { 0, 8, 0 },
    { 0, -8, 0 } };
  std::vector<LandmarkSet> lms(2);
  std::vector<Vec3> mv, fx;
  for (int j = 0; j < 6; ++j)
  {
    const std::string label(1, static_cast<char>('A' + j));
    const Vec3 q = at[j];
    lms[0].emplace_back(label, q);
    lms[1].emplace_back(label, m.apply(Vec3(q.x(), q.y(), 1.25 * q.z())));
    mv.push_back(lms[1].back().second);
    fx.push_back(q);
  }
  ModelBuildingOptions bo;
  bo.lowRank.rank = 30;
  bo.fitting.iterations = { 5, 5, 5, 5 };
  bo.surfaceAlignment = false;
  const ModelBuildingResult r = buildShapeModel({ ref, transformed(longer, m) }, lms, bo);
  const RigidMotion kabsch = alignPoints(mv, fx);
  EXPECT_LT((r.motions[1].rotation - kabsch.rotation).norm(), 1e-9);
  EXPECT_LT((r.motions[1].translation - kabsch.translation).norm(), 1e-9);
  // the true orientation and, along the axis, the landmarks' centroid
  EXPECT_LT((r.motions[1].rotation * m.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  EXPECT_LT(r.motions[1].after(m).translation.norm(), 1e-9);

  // Landmark-weighted ICP: near the truth; surface ICP alone from the same start slides off.
  bo.surfaceAlignment = true;
  const ModelBuildingResult w = buildShapeModel({ ref, transformed(longer, m) }, lms, bo);
  RigidAlignmentOptions fromKabsch; // ICP alone, from the landmarks' fit
  fromKabsch.usePrincipalAxes = false;
  const RigidMotion surfaceOnly =
    rigidMotion(alignRigid(transformed(transformed(longer, m), kabsch), ref, fromKabsch).transform)
      .after(kabsch);
  auto angleOf = [](const Eigen::Matrix3d& R) {
    return std::acos(std::min(1.0, (R.trace() - 1.0) / 2.0)) * 180.0 / M_PI;
  };
  const RigidMotion backW = w.motions[1].after(m), backS = surfaceOnly.after(m);
  std::cout << "longer bone: landmark-weighted ICP " << angleOf(backW.rotation) << " deg, "
            << backW.translation.norm() << " mm off; surface ICP alone " << angleOf(backS.rotation)
            << " deg, " << backS.translation.norm() << " mm off\n";
  EXPECT_LT(angleOf(backW.rotation), 1.0);
  EXPECT_LT(backW.translation.norm(), 1.0);
  EXPECT_GT(backS.translation.norm(), 3.0 * backW.translation.norm());
  bo.alignmentLandmarkWeight = 0;
  EXPECT_TRUE(contains(messageOf([&] { buildShapeModel({ ref, transformed(longer, m) }, lms, bo); }),
    "alignment landmark weight"));
}

TEST(ShapeModelBuilder, SurfaceAlignmentBeatsNoisyNearlyCollinearLandmarks)
{
  // Issue 13: crest landmarks lie nearly on one line along the shaft, so their Kabsch fit
  // leaves the rotation about the shaft to their noise. Training set: an elongated,
  // asymmetric bone (elliptic section 12 x 8 mm, 120 mm long) and GP deformations of it,
  // each moved by a random rigid motion; 5 landmarks at known vertices along the +x crest
  // (within 1.6 mm of one line), with 1 mm of Gaussian noise per coordinate. Leave-one-out
  // landmark error (fitted model vs the true, noise-free landmark vertex, in the aligned
  // frame): landmark-weighted ICP (surface term) against the landmark fit alone.
  const TriMesh ref = boneLike(3, 12, 8, 60);
  LowRankOptions o;
  o.rank = 40;
  const ShapeModel gen = lowRankApproximation(ref, *makeMultiScaleKernel({}), o);
  std::vector<int> ids;
  for (double z0 : { -30.0, -15.0, 0.0, 15.0, 30.0 })
  {
    int best = 0;
    double score = -1e300;
    for (std::size_t i = 0; i < ref.points.size(); ++i)
    {
      const Vec3& p = ref.points[i];
      const double sc = p.x() - 3 * std::abs(p.z() - z0) - 3 * std::abs(p.y());
      if (sc > score)
      {
        score = sc;
        best = static_cast<int>(i);
      }
    }
    ids.push_back(best);
  }
  const int n = 8;
  std::mt19937 rng(2024);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<TriMesh> shapes;
  std::vector<LandmarkSet> noisy;
  std::vector<std::vector<Vec3>> truth; // per shape, in its own frame
  std::vector<RigidMotion> moves;
  for (int s = 0; s < n; ++s)
  {
    const TriMesh d = s == 0 ? ref : gen.instance(randomCoefficients(gen.rank(), 500 + s, 2.0));
    const RigidMotion mv = s == 0 ? RigidMotion{}
                                  : smallMotion(Vec3(noise(rng), noise(rng), noise(rng)), 0.3,
                                      Vec3(10 * noise(rng), 10 * noise(rng), 10 * noise(rng)));
    moves.push_back(mv);
    shapes.push_back(transformed(d, mv));
    LandmarkSet l;
    std::vector<Vec3> t;
    for (std::size_t j = 0; j < ids.size(); ++j)
    {
      const Vec3 p = mv.apply(d.points[static_cast<std::size_t>(ids[j])]);
      t.push_back(p);
      l.emplace_back(std::string(1, static_cast<char>('A' + j)), p + Vec3(noise(rng), noise(rng), noise(rng)));
    }
    truth.push_back(t);
    noisy.push_back(l);
  }
  auto angleOf = [](const Eigen::Matrix3d& R) {
    return std::acos(std::max(-1.0, std::min(1.0, (R.trace() - 1.0) / 2.0))) * 180.0 / M_PI;
  };
  // The true alignment of shape s: the least-squares rigid motion onto the reference over
  // all its vertices (known correspondence).
  std::vector<RigidMotion> ideal;
  for (const auto& sh : shapes)
    ideal.push_back(alignPoints(sh.points, ref.points));
  double loo[2] = { 0, 0 }, worst[2] = { 0, 0 }, rotation[2] = { 0, 0 }, corr[2] = { 0, 0 };
  for (int surface : { 0, 1 })
  {
    ModelBuildingOptions bo;
    bo.lowRank.rank = 40;
    bo.surfaceAlignment = surface == 1;
    const ModelBuildingResult r = buildShapeModel(shapes, noisy, bo);
    std::vector<double> errors;
    for (int i = 0; i < n; ++i)
    {
      const auto ui = static_cast<std::size_t>(i);
      // rotation of the alignment against the true one
      const RigidMotion& mi = r.motions[ui];
      rotation[surface] += angleOf(mi.rotation * ideal[ui].rotation.transpose()) / n;
      std::vector<TriMesh> rest;
      for (int s = 0; s < n; ++s)
        if (s != i)
          rest.push_back(r.registered[static_cast<std::size_t>(s)]);
      const ShapeModel m = buildPcaModel(rest, PcaOptions{});
      const FittingResult fit = fitShapeModel(m, r.aligned[ui], bo.fitting);
      for (std::size_t j = 0; j < ids.size(); ++j)
        errors.push_back((fit.fitted.points[static_cast<std::size_t>(ids[j])] - mi.apply(truth[ui][j])).norm());
      // correspondence of the whole fitted bone: every vertex against its true position
      double c = 0;
      for (std::size_t v = 0; v < ref.points.size(); ++v)
        c += (fit.fitted.points[v] - mi.apply(shapes[ui].points[v])).norm();
      corr[surface] += c / static_cast<double>(ref.points.size()) / n;
    }
    for (double e : errors)
    {
      loo[surface] += e / static_cast<double>(errors.size());
      worst[surface] = std::max(worst[surface], e);
    }
    std::cout << (surface ? "landmark-weighted ICP" : "landmark fit alone") << ": leave-one-out landmark error mean "
              << loo[surface] << " mm, max " << worst[surface] << " mm; mean vertex correspondence error "
              << corr[surface] << " mm; rotation of the alignment off the true one by " << rotation[surface]
              << " deg on average\n";
  }
  EXPECT_LT(loo[1], 0.8 * loo[0]);
  EXPECT_LT(corr[1], 0.5 * corr[0]);
  EXPECT_LT(rotation[1], 0.25 * rotation[0]);
}

namespace
{
/// A ProcessGroup of threads (one per "rank") for testing the shared model building without
/// MPI: broadcast = every member waits until the root has published, copies, and waits again.
class ThreadGroup
{
public:
  explicit ThreadGroup(int size) : size_(size) {}

  class Member : public ProcessGroup
  {
  public:
    Member(ThreadGroup& g, int r) : g_(g), r_(r) {}
    int rank() const override { return r_; }
    int size() const override { return g_.size_; }
    void broadcast(std::vector<double>& data, int root) override
    {
      if (r_ == root)
        g_.publish([&] { g_.doubles_ = data; });
      else
        g_.publish(nullptr);
      if (r_ != root)
        data = g_.doubles_;
      g_.arrive();
    }
    void broadcast(std::string& text, int root) override
    {
      if (r_ == root)
        g_.publish([&] { g_.text_ = text; });
      else
        g_.publish(nullptr);
      if (r_ != root)
        text = g_.text_;
      g_.arrive();
    }

  private:
    ThreadGroup& g_;
    int r_;
  };

private:
  // Two barriers per broadcast: after the root wrote (publish), after everyone read (arrive).
  void publish(const std::function<void()>& write)
  {
    if (write)
    {
      std::lock_guard<std::mutex> lock(m_);
      write();
    }
    arrive();
  }
  void arrive()
  {
    std::unique_lock<std::mutex> lock(m_);
    const long generation = generation_;
    if (++waiting_ == size_)
    {
      waiting_ = 0;
      ++generation_;
      cv_.notify_all();
    }
    else
      cv_.wait(lock, [&] { return generation_ != generation; });
  }
  int size_;
  std::mutex m_;
  std::condition_variable cv_;
  int waiting_ = 0;
  long generation_ = 0;
  std::vector<double> doubles_;
  std::string text_;
};
} // namespace

TEST(ShapeModelBuilder, RanksShareTheRegistrationsAndBuildTheSameModel)
{
  const TriMesh ref = boneLike(3);
  LowRankOptions o;
  o.rank = 40;
  const ShapeModel gen = lowRankApproximation(ref, *makeMultiScaleKernel({}), o);
  std::vector<TriMesh> shapes;
  for (int s = 0; s < 5; ++s)
    shapes.push_back(s == 0 ? ref : gen.instance(randomCoefficients(gen.rank(), 300 + s, 1.5)));
  ModelBuildingOptions bo;
  bo.lowRank.rank = 40;
  bo.alignRigidly = false;
  bo.threads = 1;
  const ModelBuildingResult serial = buildShapeModel(shapes, {}, bo);
  for (int size : { 2, 3 })
  {
    ThreadGroup group(size);
    std::vector<ModelBuildingResult> results(static_cast<std::size_t>(size));
    std::vector<std::string> errors(static_cast<std::size_t>(size));
    std::vector<std::thread> ranks;
    for (int r = 0; r < size; ++r)
      ranks.emplace_back([&, r] {
        ThreadGroup::Member me(group, r);
        ModelBuildingOptions ro = bo;
        ro.processes = &me;
        try
        {
          results[static_cast<std::size_t>(r)] = buildShapeModel(shapes, {}, ro);
        }
        catch (const std::exception& e)
        {
          errors[static_cast<std::size_t>(r)] = e.what();
        }
      });
    for (auto& t : ranks)
      t.join();
    for (int r = 0; r < size; ++r)
    {
      const auto& m = results[static_cast<std::size_t>(r)];
      ASSERT_TRUE(errors[static_cast<std::size_t>(r)].empty()) << errors[static_cast<std::size_t>(r)];
      // Every rank ends with the serial model (same registrations, same PCA).
      ASSERT_EQ(m.model.rank(), serial.model.rank());
      EXPECT_LT((m.model.mean - serial.model.mean).cwiseAbs().maxCoeff(), 1e-9) << "rank " << r;
      EXPECT_LT((m.model.variance - serial.model.variance).cwiseAbs().maxCoeff(),
        1e-9 * serial.model.variance(0)) << "rank " << r;
      for (int s = 0; s < 5; ++s)
      {
        EXPECT_EQ(m.registeredBy[static_cast<std::size_t>(s)], s % size);
        EXPECT_NEAR(m.registrationRmsDistance[static_cast<std::size_t>(s)],
          serial.registrationRmsDistance[static_cast<std::size_t>(s)], 1e-12);
      }
    }
  }
  // A registration that fails on one rank is reported by every rank (no rank waits forever).
  ThreadGroup group(2);
  std::vector<std::string> errors(2);
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r)
    ranks.emplace_back([&, r] {
      ThreadGroup::Member me(group, r);
      ModelBuildingOptions ro = bo;
      ro.processes = &me;
      ro.fitting.iterations = { 10 };
      ro.fitting.regularisation = { r == 1 ? -1.0 : 0.1 }; // rank 1's fits refuse it
      try
      {
        buildShapeModel(shapes, {}, ro);
      }
      catch (const std::exception& e)
      {
        errors[static_cast<std::size_t>(r)] = e.what();
      }
    });
  for (auto& t : ranks)
    t.join();
  for (int r = 0; r < 2; ++r)
  {
    EXPECT_TRUE(contains(errors[static_cast<std::size_t>(r)], "registration of training shape 1 (on process 1) failed"))
      << "rank " << r << ": " << errors[static_cast<std::size_t>(r)];
    EXPECT_TRUE(contains(errors[static_cast<std::size_t>(r)], "regularisation")) << errors[static_cast<std::size_t>(r)];
  }
}
