#include "ShapeModelFitting.h"

#include "Parallel.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <Eigen/Geometry>
#include <LBFGSB.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ligament
{

namespace
{

Eigen::Matrix3d skew(const Vec3& w)
{
  Eigen::Matrix3d K;
  K << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return K;
}

/// Rotation by the axis-angle vector w (Rodrigues) and the right Jacobian Jr(w) of SO(3):
/// d(R(w) u)/dw = -R(w) [u]x Jr(w).
void rotationAndJacobian(const Vec3& w, Eigen::Matrix3d& R, Eigen::Matrix3d& Jr)
{
  const double t = w.norm();
  const Eigen::Matrix3d K = skew(w);
  const Eigen::Matrix3d K2 = K * K;
  double a, b, c; // R = I + a K + b K^2, Jr = I - b K + c K^2
  if (t < 1e-6)
  {
    a = 1.0 - t * t / 6.0;
    b = 0.5 - t * t / 24.0;
    c = 1.0 / 6.0 - t * t / 120.0;
  }
  else
  {
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / (t * t);
    c = (t - std::sin(t)) / (t * t * t);
  }
  R = Eigen::Matrix3d::Identity() + a * K + b * K2;
  Jr = Eigen::Matrix3d::Identity() - b * K + c * K2;
}

struct Objective
{
  const Eigen::MatrixXd& Q; // 3N x k = basis * diag(sqrt(variance))
  const Eigen::VectorXd& mean;
  const SurfaceIndex& target;
  std::vector<SurfaceIndex::Hit> hints; // last closest point of every vertex
  const std::vector<PointObservation>& landmarks;
  double landmarkWeight;
  double eta;
  int threads;
  int k;                   // shape coefficients; with pose the variables are [alpha, w, tau(, sigma)]
  bool pose = false;
  bool scale = false;      // the pose has a uniform scale exp(sigma), the last variable
  Eigen::Matrix3d A0 = Eigen::Matrix3d::Identity(); // pose at the start of the stage
  Vec3 t0 = Vec3::Zero();
  Vec3 g = Vec3::Zero();   // centre of the rotation (target frame)
  int evaluations = 0;
  double bestF = std::numeric_limits<double>::infinity();
  Eigen::VectorXd bestX;
  Eigen::VectorXd x3;       // current instance (model frame)
  Eigen::VectorXd residual; // 3N: A^T (y - closest point), i.e. the residual in the model frame
  std::vector<Vec3> moment; // per vertex: u x (s R^T r), for the rotation gradient
  std::vector<double> radial; // per vertex: s u . (R^T r), for the scale gradient

  /// The pose of the variables v: y = A x + t = s R(w) (A0 x + t0 - g) + g + tau, with
  /// s = exp(sigma) (1 without scale).
  void poseOf(const Eigen::VectorXd& v, Eigen::Matrix3d& A, Vec3& t, Eigen::Matrix3d& R,
    Eigen::Matrix3d& Jr, double& s) const
  {
    s = 1.0;
    if (!pose)
    {
      R = Jr = Eigen::Matrix3d::Identity();
      A = A0;
      t = t0;
      return;
    }
    rotationAndJacobian(v.segment<3>(k), R, Jr);
    if (scale)
      s = std::exp(v(k + 6));
    A = s * R * A0;
    t = s * R * (t0 - g) + g + v.segment<3>(k + 3);
  }

  double operator()(const Eigen::VectorXd& v, Eigen::VectorXd& grad)
  {
    ++evaluations;
    const auto a = v.head(k);
    x3.noalias() = Q * a;
    x3 += mean;
    Eigen::Matrix3d A, R, Jr;
    Vec3 t;
    double sc = 1.0;
    poseOf(v, A, t, R, Jr, sc);
    const Eigen::Matrix3d At = A.transpose();
    const Eigen::Matrix3d Rt = R.transpose();
    const auto N = static_cast<std::size_t>(mean.size() / 3);
    residual.resize(mean.size());
    if (pose)
    {
      moment.resize(N);
      radial.resize(N);
    }
    const bool haveHints = hints.size() == N;
    hints.resize(N);
    detail::parallelChunks(N, threads, 256, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i)
      {
        const auto ii = static_cast<Eigen::Index>(3 * i);
        const Vec3 x = x3.segment<3>(ii);
        const Vec3 y = A * x + t;
        hints[i] = haveHints ? target.closest(y, hints[i]) : target.closest(y);
        const Vec3 r = y - hints[i].point;
        residual.segment<3>(ii) = At * r; // pulled back to the model frame (alpha gradient)
        if (pose)
        {
          const Vec3 u = A0 * x + t0 - g, Rr = sc * (Rt * r);
          moment[i] = u.cross(Rr);
          radial[i] = u.dot(Rr);
        }
      }
    });
    const double invN = 1.0 / static_cast<double>(N);
    double f = residual.squaredNorm() * invN + eta * a.squaredNorm();
    grad.resize(v.size());
    grad.head(k).noalias() = (2.0 * invN) * (Q.transpose() * residual);
    grad.head(k) += (2.0 * eta) * a;
    Vec3 gw = Vec3::Zero(), gt = Vec3::Zero();
    double gs = 0.0;
    if (pose)
    {
      Vec3 m = Vec3::Zero(), rs = Vec3::Zero();
      double ds = 0.0;
      for (std::size_t i = 0; i < N; ++i)
      {
        m += moment[i];
        ds += radial[i];
        rs += residual.segment<3>(static_cast<Eigen::Index>(3 * i));
      }
      gw = (2.0 * invN) * m;
      gs = (2.0 * invN) * ds;
      gt = (2.0 * invN) * (At.inverse() * rs); // sum of r_i = A^-T sum of A^T r_i
    }
    if (!landmarks.empty() && landmarkWeight > 0)
    {
      const double wl = landmarkWeight / static_cast<double>(landmarks.size());
      for (const auto& l : landmarks)
      {
        const Vec3 x = x3.segment<3>(3 * l.pointId);
        const Vec3 r = A * x + t - l.position;
        const Vec3 s = At * r;
        f += wl * r.squaredNorm();
        grad.head(k).noalias() += (2.0 * wl) * (Q.middleRows<3>(3 * l.pointId).transpose() * s);
        if (pose)
        {
          const Vec3 u = A0 * x + t0 - g, Rr = sc * (Rt * r);
          gw += (2.0 * wl) * u.cross(Rr);
          gt += (2.0 * wl) * r;
          gs += (2.0 * wl) * u.dot(Rr);
        }
      }
    }
    if (pose)
    {
      grad.segment<3>(k) = Jr.transpose() * gw;
      grad.segment<3>(k + 3) = gt;
      if (scale)
        grad(k + 6) = gs;
    }
    if (f < bestF)
    {
      bestF = f;
      bestX = v;
    }
    return f;
  }
};

std::string num(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

} // namespace

FittingResult fitShapeModel(
  const ShapeModel& model, const TriMesh& target, const FittingOptions& options)
{
  requireValidModel(model, "shape model fitting");
  requireValidSurface(target, "shape model fitting target surface");
  const SurfaceIndex index(target);
  return fitShapeModel(model, index, options);
}

FittingResult fitShapeModel(
  const ShapeModel& model, const SurfaceIndex& target, const FittingOptions& o)
{
  requireValidModel(model, "shape model fitting");
  const int k = model.rank();
  const int N = model.numberOfPoints();
  if (o.regularisation.empty() || o.regularisation.size() != o.iterations.size())
  {
    throw InputError("shape model fitting: the regularisation schedule (" +
      std::to_string(o.regularisation.size()) + " stages) and the iteration schedule (" +
      std::to_string(o.iterations.size()) +
      " stages) must be non-empty and of the same length, e.g. 0.1 0.01 1e-4 1e-6 and 20 30 40 50");
  }
  for (std::size_t s = 0; s < o.regularisation.size(); ++s)
  {
    if (!(o.regularisation[s] >= 0) || !std::isfinite(o.regularisation[s]))
    {
      throw InputError("shape model fitting: regularisation weight " + std::to_string(s) +
        " must be >= 0 (got " + num(o.regularisation[s]) + ")");
    }
    if (o.iterations[s] < 1)
    {
      throw InputError("shape model fitting: iteration count " + std::to_string(s) +
        " must be >= 1 (got " + std::to_string(o.iterations[s]) + ")");
    }
  }
  if (!(o.coefficientBound > 0))
  {
    throw InputError("shape model fitting: the coefficient bound must be > 0 standard "
                     "deviations (got " + num(o.coefficientBound) + "); 5 is usual");
  }
  if (!(o.landmarkWeight >= 0) || !std::isfinite(o.landmarkWeight))
  {
    throw InputError("shape model fitting: the landmark weight must be >= 0 (got " +
      num(o.landmarkWeight) + ")");
  }
  for (std::size_t l = 0; l < o.landmarks.size(); ++l)
  {
    if (o.landmarks[l].pointId < 0 || o.landmarks[l].pointId >= N)
    {
      throw InputError("shape model fitting: landmark " + std::to_string(l) + " refers to model point " +
        std::to_string(o.landmarks[l].pointId) + ", outside 0.." + std::to_string(N - 1));
    }
    if (!o.landmarks[l].position.allFinite())
    {
      throw InputError("shape model fitting: landmark " + std::to_string(l) +
        " has a non-finite target position");
    }
  }

  double initialScale = 1.0;
  {
    const Eigen::Matrix3d L = o.initialPose.topLeftCorner<3, 3>();
    initialScale = std::cbrt(std::abs(L.determinant()));
    const double err = initialScale > 0 && std::isfinite(initialScale)
      ? (L.transpose() * L / (initialScale * initialScale) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff()
      : std::numeric_limits<double>::infinity();
    if (!o.initialPose.allFinite() || !(err < 1e-6) ||
      (o.initialPose.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12)
    {
      throw InputError("shape model fitting: the initial pose must be a rigid transform, "
                       "possibly with a uniform scale (linear part a positive multiple of an "
                       "orthogonal matrix, possibly a mirror; last row 0 0 0 1); it is off by " + num(err));
    }
  }
  if (o.estimateScale && !(o.maximumScaleChange > 1 && std::isfinite(o.maximumScaleChange)))
  {
    throw InputError("shape model fitting: the maximum scale change must be > 1 (got " +
      num(o.maximumScaleChange) + ")");
  }
  const Eigen::MatrixXd Q = model.basis * model.variance.cwiseSqrt().asDiagonal();
  const bool withPose = o.estimatePose || o.estimateScale;
  const int npose = withPose ? (o.estimateScale ? 7 : 6) : 0;
  const int nv = k + npose;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(k);
  if (o.initialCoefficients.size() > 0)
  {
    a.head(std::min<Eigen::Index>(k, o.initialCoefficients.size())) =
      o.initialCoefficients.head(std::min<Eigen::Index>(k, o.initialCoefficients.size()));
  }
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(nv, -o.coefficientBound);
  Eigen::VectorXd ub = Eigen::VectorXd::Constant(nv, o.coefficientBound);
  a = a.cwiseMax(lb.head(k)).cwiseMin(ub.head(k));

  Objective f{ Q, model.mean, target, {}, o.landmarks, o.landmarkWeight, 0.0, o.threads, k };
  f.pose = withPose;
  f.scale = o.estimateScale;
  f.A0 = o.initialPose.topLeftCorner<3, 3>();
  f.t0 = o.initialPose.topRightCorner<3, 1>();
  // Pose variables: the rotation about the centre of the posed mean, and the translation.
  Eigen::VectorXd poseCurvature = Eigen::VectorXd::Zero(npose);
  if (withPose)
  {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int i = 0; i < N; ++i)
    {
      const Vec3 y = f.A0 * model.mean.segment<3>(3 * i) + f.t0;
      f.g += y;
      lo = lo.cwiseMin(y);
      hi = hi.cwiseMax(y);
    }
    f.g /= static_cast<double>(N);
    Vec3 second = Vec3::Zero(); // mean of u_j^2
    for (int i = 0; i < N; ++i)
      second += (f.A0 * model.mean.segment<3>(3 * i) + f.t0 - f.g).cwiseAbs2();
    second /= static_cast<double>(N);
    const double extent = (hi - lo).norm();
    const double pi = std::acos(-1.0);
    lb.segment<3>(k).setConstant(-pi);
    ub.segment<3>(k).setConstant(pi);
    lb.segment<3>(k + 3).setConstant(-(1000.0 + 10.0 * extent));
    ub.segment<3>(k + 3).setConstant(1000.0 + 10.0 * extent);
    // Curvature of f along each pose variable, as for alpha below (a third of a displacement
    // is normal to the surface): rotation about axis j moves u by |e_j x u|.
    for (int j = 0; j < 3; ++j)
      poseCurvature(j) = (2.0 / 3.0) * std::max(second.sum() - second(j), 1e-12);
    poseCurvature.segment<3>(3).setConstant(2.0 / 3.0);
    // Scale: d y / d sigma = s R u, so the curvature is about a third of mean |u|^2.
    if (o.estimateScale)
      poseCurvature(6) = (2.0 / 3.0) * std::max(second.sum(), 1e-12);
  }
  Eigen::VectorXd v = Eigen::VectorXd::Zero(nv);
  v.head(k) = a;

  FittingResult out;
  int totalIterations = 0;
  for (int it : o.iterations)
    totalIterations += it;
  int done = 0;
  for (std::size_t s = 0; s < o.regularisation.size(); ++s)
  {
    f.eta = o.regularisation[s];
    f.bestF = std::numeric_limits<double>::infinity();
    f.bestX.resize(0);
    LBFGSpp::LBFGSBParam<double> param;
    param.m = 10;
    param.max_iterations = o.iterations[s];
    param.epsilon = 1e-8;
    param.epsilon_rel = 1e-8;
    param.delta = 1e-10;
    param.past = 1;
    param.max_linesearch = 20;
    LBFGSpp::LBFGSBSolver<double> solver(param);
    // Diagonal preconditioning by a change of variables b = d .* alpha, with d_j^2 the
    // approximate curvature of f along alpha_j: 2 variance_j / (3 N) (a third of an isotropic
    // displacement is normal to the surface) + 2 eta. Box bounds stay box bounds.
    Eigen::VectorXd d(nv);
    d.head(k) =
      (2.0 * model.variance / (3.0 * N)).array().max(1e-12).matrix() + Eigen::VectorXd::Constant(k, 2.0 * f.eta);
    if (withPose)
      d.tail(npose) = poseCurvature;
    if (o.estimateScale)
    {
      // The scale stays within maximumScaleChange of the initial pose's (sigma is relative
      // to the scale at the start of this stage).
      const double current = std::cbrt(std::abs(f.A0.determinant()));
      lb(k + 6) = std::log(initialScale / o.maximumScaleChange / current);
      ub(k + 6) = std::log(initialScale * o.maximumScaleChange / current);
    }
    const Eigen::VectorXd scale = d.cwiseSqrt();
    auto scaled = [&](const Eigen::VectorXd& b, Eigen::VectorXd& gb) {
      const Eigen::VectorXd var = b.cwiseQuotient(scale);
      Eigen::VectorXd gv(nv);
      const double value = f(var, gv);
      gb = gv.cwiseQuotient(scale);
      return value;
    };
    double fx = 0;
    Eigen::VectorXd x = v.cwiseProduct(scale);
    const Eigen::VectorXd lbs = lb.cwiseProduct(scale), ubs = ub.cwiseProduct(scale);
    try
    {
      out.iterations += solver.minimize(scaled, x, fx, lbs, ubs);
    }
    catch (const std::exception&)
    {
      // The line search gave up (typical near a minimum, where closest points switch
      // triangles): keep the best point evaluated in this stage.
      out.iterations += param.max_iterations;
    }
    // Every point the solver accepted was evaluated, so the best evaluated one is at least
    // as good as its final x.
    v = f.bestX.size() == nv ? f.bestX : Eigen::VectorXd(x.cwiseQuotient(scale));
    if (withPose)
    {
      // Fold the pose into A0, t0: the next stage starts from w = tau = sigma = 0.
      Eigen::Matrix3d A, R, Jr;
      Vec3 t;
      double sc = 1.0;
      f.poseOf(v, A, t, R, Jr, sc);
      f.A0 = A;
      f.t0 = t;
      v.tail(npose).setZero();
    }
    out.objective = f.bestF;
    done += o.iterations[s];
    if (o.progress)
      o.progress(static_cast<double>(done) / totalIterations);
  }
  a = v.head(k);
  out.evaluations = f.evaluations;
  out.coefficients = a;
  out.fitted = model.instance(a);
  out.pose.topLeftCorner<3, 3>() = f.A0;
  out.pose.topRightCorner<3, 1>() = f.t0;
  out.scale = std::cbrt(std::abs(f.A0.determinant()));
  out.residual.resize(static_cast<std::size_t>(N));
  detail::parallelChunks(static_cast<std::size_t>(N), o.threads, 256,
    [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i)
      {
        const Vec3 y = f.A0 * out.fitted.points[i] + f.t0;
        out.residual[i] = (target.closest(y).point - y).norm();
      }
    });
  double sum = 0, sum2 = 0, mx = 0;
  for (double dist : out.residual)
  {
    sum += dist;
    sum2 += dist * dist;
    mx = std::max(mx, dist);
  }
  out.meanDistance = sum / N;
  out.rmsDistance = std::sqrt(sum2 / N);
  out.maxDistance = mx;
  for (const auto& l : o.landmarks)
    out.landmarkDistance.push_back(
      (f.A0 * out.fitted.points[static_cast<std::size_t>(l.pointId)] + f.t0 - l.position).norm());
  return out;
}

} // namespace ligament
