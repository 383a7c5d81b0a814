#include "ShapeModelFitting.h"

#include "Parallel.h"
#include "MeshChecks.h"
#include "FittingTarget.h"

#include <LBFGSB.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ligament
{

namespace
{

struct Objective
{
  const Eigen::MatrixXd& Q; // 3N x k = basis * diag(sqrt(variance))
  const Eigen::VectorXd& mean;
  const FittingTarget& target;
  std::vector<Vec3> hints; // last closest point of every vertex
  const std::vector<PointObservation>& landmarks;
  double landmarkWeight;
  double eta;
  int threads;
  int evaluations = 0;
  double bestF = std::numeric_limits<double>::infinity();
  Eigen::VectorXd bestX;
  Eigen::VectorXd x3;       // current instance
  Eigen::VectorXd residual; // 3N: x - closest point

  double operator()(const Eigen::VectorXd& a, Eigen::VectorXd& grad)
  {
    ++evaluations;
    x3.noalias() = Q * a;
    x3 += mean;
    const auto N = static_cast<std::size_t>(mean.size() / 3);
    residual.resize(mean.size());
    const bool haveHints = hints.size() == N;
    hints.resize(N);
    detail::parallelChunks(N, threads, 256, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i)
      {
        const auto ii = static_cast<Eigen::Index>(3 * i);
        const Vec3 p = x3.segment<3>(ii);
        hints[i] = haveHints ? target.closest(p, hints[i]) : target.closest(p);
        residual.segment<3>(ii) = p - hints[i];
      }
    });
    const double invN = 1.0 / static_cast<double>(N);
    double f = residual.squaredNorm() * invN + eta * a.squaredNorm();
    grad.noalias() = (2.0 * invN) * (Q.transpose() * residual);
    grad += (2.0 * eta) * a;
    if (!landmarks.empty() && landmarkWeight > 0)
    {
      const double wl = landmarkWeight / static_cast<double>(landmarks.size());
      for (const auto& l : landmarks)
      {
        const Vec3 r = x3.segment<3>(3 * l.pointId) - l.position;
        f += wl * r.squaredNorm();
        grad.noalias() += (2.0 * wl) * (Q.middleRows<3>(3 * l.pointId).transpose() * r);
      }
    }
    if (f < bestF)
    {
      bestF = f;
      bestX = a;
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
  const FittingTarget index(target);
  return fitShapeModel(model, index, options);
}

FittingResult fitShapeModel(
  const ShapeModel& model, const FittingTarget& target, const FittingOptions& o)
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

  const Eigen::MatrixXd Q = model.basis * model.variance.cwiseSqrt().asDiagonal();
  Eigen::VectorXd a = Eigen::VectorXd::Zero(k);
  if (o.initialCoefficients.size() > 0)
  {
    a.head(std::min<Eigen::Index>(k, o.initialCoefficients.size())) =
      o.initialCoefficients.head(std::min<Eigen::Index>(k, o.initialCoefficients.size()));
  }
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(k, -o.coefficientBound);
  const Eigen::VectorXd ub = Eigen::VectorXd::Constant(k, o.coefficientBound);
  a = a.cwiseMax(lb).cwiseMin(ub);

  Objective f{ Q, model.mean, target, {}, o.landmarks, o.landmarkWeight, 0.0, o.threads };
  FittingResult out;
  int totalIterations = 0;
  for (int it : o.iterations)
    totalIterations += it;
  int done = 0;
  for (std::size_t s = 0; s < o.regularisation.size(); ++s)
  {
    f.eta = o.regularisation[s];
    f.bestF = std::numeric_limits<double>::infinity();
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
    const Eigen::VectorXd d =
      (2.0 * model.variance / (3.0 * N)).array().max(1e-12).matrix() + Eigen::VectorXd::Constant(k, 2.0 * f.eta);
    const Eigen::VectorXd scale = d.cwiseSqrt();
    auto scaled = [&](const Eigen::VectorXd& b, Eigen::VectorXd& gb) {
      const Eigen::VectorXd alpha = b.cwiseQuotient(scale);
      Eigen::VectorXd ga(k);
      const double v = f(alpha, ga);
      gb = ga.cwiseQuotient(scale);
      return v;
    };
    double fx = 0;
    Eigen::VectorXd x = a.cwiseProduct(scale);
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
    a = f.bestX.size() == k ? f.bestX : Eigen::VectorXd(x.cwiseQuotient(scale));
    out.objective = f.bestF;
    done += o.iterations[s];
    if (o.progress)
      o.progress(static_cast<double>(done) / totalIterations);
  }
  out.evaluations = f.evaluations;
  out.coefficients = a;
  out.fitted = model.instance(a);
  out.residual.resize(static_cast<std::size_t>(N));
  detail::parallelChunks(static_cast<std::size_t>(N), o.threads, 256,
    [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i)
        out.residual[i] = (target.closest(out.fitted.points[i]) - out.fitted.points[i]).norm();
    });
  double sum = 0, sum2 = 0, mx = 0;
  for (double d : out.residual)
  {
    sum += d;
    sum2 += d * d;
    mx = std::max(mx, d);
  }
  out.meanDistance = sum / N;
  out.rmsDistance = std::sqrt(sum2 / N);
  out.maxDistance = mx;
  for (const auto& l : o.landmarks)
    out.landmarkDistance.push_back(
      (out.fitted.points[static_cast<std::size_t>(l.pointId)] - l.position).norm());
  return out;
}

} // namespace ligament
