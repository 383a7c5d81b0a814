#include "GaussianProcess.h"
#include "TextFormat.h"

#include "Parallel.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>
#include <random>
#include <sstream>

namespace ligament
{

namespace
{
std::string num(double v)
{
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void requirePositive(double v, const std::string& what)
{
  if (!(v > 0) || !std::isfinite(v))
  {
    throw InputError("Gaussian process kernel: " + what + " must be a positive number of mm" +
      std::string(what.find("scale") != std::string::npos ? "^2" : "") + " (got " + num(v) +
      "); set it to a value > 0");
  }
}
} // namespace

// --- kernels -------------------------------------------------------------------------------

GaussianKernel::GaussianKernel(double scale, double sigma)
  : scale_(scale)
  , sigma_(sigma)
{
  requirePositive(scale, "the scale (variance)");
  requirePositive(sigma, "the length scale sigma");
}

double GaussianKernel::scalar(const Vec3& x, const Vec3& y) const
{
  return scale_ * std::exp(-(x - y).squaredNorm() / (sigma_ * sigma_));
}

Mat3 GaussianKernel::operator()(const Vec3& x, const Vec3& y) const
{
  return scalar(x, y) * Mat3::Identity();
}

std::string GaussianKernel::describe() const
{
  return num(scale_) + "*exp(-d^2/" + num(sigma_) + "^2)";
}

SumKernel::SumKernel(KernelPtr a, KernelPtr b)
  : a_(std::move(a))
  , b_(std::move(b))
{
  if (!a_ || !b_)
  {
    throw InputError("SumKernel: both kernels must be given");
  }
}

Mat3 SumKernel::operator()(const Vec3& x, const Vec3& y) const
{
  return (*a_)(x, y) + (*b_)(x, y);
}

bool SumKernel::isDiagonal() const
{
  return a_->isDiagonal() && b_->isDiagonal();
}

std::string SumKernel::describe() const
{
  return "(" + a_->describe() + " + " + b_->describe() + ")";
}

ScaledKernel::ScaledKernel(double factor, KernelPtr k)
  : factor_(factor)
  , k_(std::move(k))
{
  if (!k_)
  {
    throw InputError("ScaledKernel: the kernel must be given");
  }
  requirePositive(factor, "the scaling factor");
}

Mat3 ScaledKernel::operator()(const Vec3& x, const Vec3& y) const
{
  return factor_ * (*k_)(x, y);
}

bool ScaledKernel::isDiagonal() const
{
  return k_->isDiagonal();
}

std::string ScaledKernel::describe() const
{
  return num(factor_) + "*" + k_->describe();
}

struct SampleCovarianceKernel::Impl
{
  std::vector<Vec3> points;
  Eigen::MatrixXd centred; // 3N x n, divided by sqrt(n - 1)
  std::unique_ptr<PointIndex> index;
  int samples = 0;
};

SampleCovarianceKernel::SampleCovarianceKernel(
  std::vector<Vec3> points, const std::vector<std::vector<Vec3>>& deformations)
  : impl_(std::make_unique<Impl>())
{
  const std::size_t n = deformations.size();
  if (n < 2)
  {
    throw InputError("SampleCovarianceKernel: needs at least 2 training deformations (got " +
      std::to_string(n) + "); give more training shapes");
  }
  if (points.empty())
  {
    throw InputError("SampleCovarianceKernel: the point set is empty");
  }
  const std::size_t N = points.size();
  Eigen::MatrixXd D(3 * N, static_cast<Eigen::Index>(n));
  for (std::size_t s = 0; s < n; ++s)
  {
    if (deformations[s].size() != N)
    {
      throw InputError("SampleCovarianceKernel: deformation " + std::to_string(s) + " has " +
        std::to_string(deformations[s].size()) + " vectors, the points " + std::to_string(N) +
        "; every training deformation needs one vector per point (shapes in correspondence)");
    }
    for (std::size_t i = 0; i < N; ++i)
    {
      D.block<3, 1>(static_cast<Eigen::Index>(3 * i), static_cast<Eigen::Index>(s)) =
        deformations[s][i];
    }
  }
  const Eigen::VectorXd mean = D.rowwise().mean();
  D.colwise() -= mean;
  D /= std::sqrt(static_cast<double>(n - 1));
  impl_->centred = std::move(D);
  impl_->points = std::move(points);
  impl_->index = std::make_unique<PointIndex>(impl_->points);
  impl_->samples = static_cast<int>(n);
}

SampleCovarianceKernel::~SampleCovarianceKernel() = default;

Mat3 SampleCovarianceKernel::operator()(const Vec3& x, const Vec3& y) const
{
  const int i = impl_->index->nearest(x).first;
  const int j = impl_->index->nearest(y).first;
  return impl_->centred.middleRows<3>(3 * i) * impl_->centred.middleRows<3>(3 * j).transpose();
}

std::string SampleCovarianceKernel::describe() const
{
  return "sampleCovariance(" + std::to_string(impl_->samples) + " samples)";
}

KernelPtr makeGaussianKernel(double scale, double sigma)
{
  return std::make_shared<GaussianKernel>(scale, sigma);
}

KernelPtr operator+(const KernelPtr& a, const KernelPtr& b)
{
  return std::make_shared<SumKernel>(a, b);
}

KernelPtr operator*(double factor, const KernelPtr& k)
{
  return std::make_shared<ScaledKernel>(factor, k);
}

KernelPtr makeMultiScaleKernel(const MultiScaleKernelParameters& p)
{
  auto check = [](double v, const char* name, const char* unit) {
    if (!(v > 0) || !std::isfinite(v))
    {
      throw InputError(std::string("Multi-scale kernel: ") + name + " must be > 0 " + unit +
        " (got " + num(v) + "); set a positive value");
    }
  };
  check(p.landmarkScale, "LandmarkScale (variance of the fine, landmark-scale term)", "mm^2");
  check(p.landmarkSigma, "LandmarkSigma (length scale of the fine term)", "mm");
  check(p.boneScale, "BoneScale (variance of the coarse, bone-scale term)", "mm^2");
  check(p.boneSigma, "BoneSigma (length scale of the coarse term)", "mm");
  return makeGaussianKernel(p.landmarkScale, p.landmarkSigma) +
    makeGaussianKernel(p.boneScale, p.boneSigma);
}

Eigen::MatrixXd kernelMatrix(const std::vector<Vec3>& points, const MatrixValuedKernel& kernel)
{
  const auto N = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd K(3 * N, 3 * N);
  for (Eigen::Index i = 0; i < N; ++i)
  {
    for (Eigen::Index j = 0; j <= i; ++j)
    {
      const Mat3 k = kernel(points[static_cast<std::size_t>(i)], points[static_cast<std::size_t>(j)]);
      K.block<3, 3>(3 * i, 3 * j) = k;
      K.block<3, 3>(3 * j, 3 * i) = k.transpose();
    }
  }
  return K;
}

// --- low-rank approximation ----------------------------------------------------------------

namespace
{

/// Orthonormal eigen-basis of L L^T (L: 3N x r), variances non-increasing; modes below
/// 1e-12 * the largest are dropped. Keeps at most maxRank modes and, when tol > 0, the
/// fewest modes whose residual trace is <= tol * totalTrace.
void orthonormalise(const Eigen::MatrixXd& L, int maxRank, double tol, double totalTrace,
  Eigen::MatrixXd& basis, Eigen::VectorXd& variance)
{
  const Eigen::MatrixXd G = L.transpose() * L;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  const Eigen::VectorXd ev = es.eigenvalues().reverse();
  const Eigen::MatrixXd W = es.eigenvectors().rowwise().reverse();
  const double top = ev.size() > 0 ? ev(0) : 0.0;
  int r = 0;
  double kept = 0;
  while (r < ev.size() && r < maxRank && ev(r) > 1e-12 * top && ev(r) > 0)
  {
    kept += ev(r);
    ++r;
    if (tol > 0 && totalTrace - kept <= tol * totalTrace)
    {
      break;
    }
  }
  if (r == 0)
  {
    throw AlgorithmError("low-rank approximation: the kernel matrix is zero on this mesh");
  }
  variance = ev.head(r);
  basis = L * W.leftCols(r);
  for (int c = 0; c < r; ++c)
  {
    basis.col(c) /= std::sqrt(ev(c));
  }
}

/// Column p of the 3N x 3N kernel matrix.
void kernelColumn(const std::vector<Vec3>& pts, const MatrixValuedKernel& k, Eigen::Index p,
  Eigen::Ref<Eigen::VectorXd> out, int threads)
{
  const Eigen::Index j = p / 3, b = p % 3;
  const Vec3& y = pts[static_cast<std::size_t>(j)];
  const bool diag = k.isDiagonal();
  const auto* gauss = dynamic_cast<const GaussianKernel*>(&k);
  detail::parallelChunks(pts.size(), threads, 512, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i)
    {
      const auto ii = static_cast<Eigen::Index>(i);
      if (gauss)
      {
        out.segment<3>(3 * ii).setZero();
        out(3 * ii + b) = gauss->scalar(pts[i], y);
      }
      else if (diag)
      {
        out.segment<3>(3 * ii).setZero();
        out(3 * ii + b) = k(pts[i], y)(b, b);
      }
      else
      {
        out.segment<3>(3 * ii) = k(pts[i], y).col(b);
      }
    }
  });
}

std::vector<int> farthestPointSample(const std::vector<Vec3>& pts, int m)
{
  const std::size_t N = pts.size();
  std::vector<int> chosen;
  chosen.reserve(static_cast<std::size_t>(m));
  // Start at the vertex farthest from the centroid (deterministic).
  Vec3 c = Vec3::Zero();
  for (const auto& p : pts)
    c += p;
  c /= static_cast<double>(N);
  std::vector<double> d(N);
  int first = 0;
  double best = -1;
  for (std::size_t i = 0; i < N; ++i)
  {
    const double di = (pts[i] - c).squaredNorm();
    if (di > best)
    {
      best = di;
      first = static_cast<int>(i);
    }
  }
  chosen.push_back(first);
  for (std::size_t i = 0; i < N; ++i)
    d[i] = (pts[i] - pts[static_cast<std::size_t>(first)]).squaredNorm();
  while (static_cast<int>(chosen.size()) < m)
  {
    const auto it = std::max_element(d.begin(), d.end());
    const int next = static_cast<int>(it - d.begin());
    chosen.push_back(next);
    for (std::size_t i = 0; i < N; ++i)
      d[i] = std::min(d[i], (pts[i] - pts[static_cast<std::size_t>(next)]).squaredNorm());
  }
  return chosen;
}

Eigen::MatrixXd pivotedCholesky(const std::vector<Vec3>& pts, const MatrixValuedKernel& k,
  const LowRankOptions& o, double& trace)
{
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(pts.size());
  Eigen::VectorXd d(n);
  for (std::size_t i = 0; i < pts.size(); ++i)
  {
    const Mat3 kii = k(pts[i], pts[i]);
    d.segment<3>(3 * static_cast<Eigen::Index>(i)) = kii.diagonal();
  }
  trace = d.sum();
  if (!(trace > 0))
  {
    throw AlgorithmError("low-rank approximation: the kernel has zero variance on the mesh");
  }
  // Oversample: the eigen-truncation of a rank-2r Cholesky factor to r modes is close to the
  // best rank-r approximation; a rank-r factor alone is not.
  const int maxRank = static_cast<int>(std::min<Eigen::Index>(n, std::max(2 * o.rank, o.rank + 30)));
  Eigen::MatrixXd L(n, maxRank);
  Eigen::VectorXd col(n);
  int r = 0;
  for (; r < maxRank; ++r)
  {
    Eigen::Index p;
    const double dp = d.maxCoeff(&p);
    const double residual = d.sum();
    if (dp <= 1e-12 * trace || (o.relativeTolerance > 0 && residual <= o.relativeTolerance * trace))
    {
      break;
    }
    kernelColumn(pts, k, p, col, o.threads);
    if (r > 0)
    {
      col.noalias() -= L.leftCols(r) * L.row(p).head(r).transpose();
    }
    col /= std::sqrt(dp);
    L.col(r) = col;
    d -= col.cwiseAbs2();
    d = d.cwiseMax(0.0);
    if (o.progress)
    {
      o.progress(0.9 * static_cast<double>(r + 1) / maxRank);
    }
  }
  L.conservativeResize(n, r);
  return L;
}

Eigen::MatrixXd nystrom(const std::vector<Vec3>& pts, const MatrixValuedKernel& k,
  const LowRankOptions& o, double& trace)
{
  const int N = static_cast<int>(pts.size());
  int m = o.nystromPoints > 0 ? o.nystromPoints : std::min(N, o.rank + 50);
  if (m > N)
  {
    throw InputError("low-rank approximation (Nystrom): " + std::to_string(m) +
      " sample points requested but the reference has only " + std::to_string(N) +
      " vertices; use at most " + std::to_string(N));
  }
  if (3 * m < o.rank)
  {
    throw InputError("low-rank approximation (Nystrom): rank " + std::to_string(o.rank) +
      " needs at least " + std::to_string((o.rank + 2) / 3) + " sample points (3 per point), got " +
      std::to_string(m) + "; raise the number of Nystrom points or lower the rank");
  }
  std::vector<int> idx;
  if (o.sampling == LowRankOptions::Sampling::FarthestPoint)
  {
    idx = farthestPointSample(pts, m);
  }
  else
  {
    idx.resize(static_cast<std::size_t>(N));
    std::iota(idx.begin(), idx.end(), 0);
    std::mt19937 rng(o.seed);
    std::shuffle(idx.begin(), idx.end(), rng);
    idx.resize(static_cast<std::size_t>(m));
  }
  std::vector<Vec3> sub(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i)
    sub[static_cast<std::size_t>(i)] = pts[static_cast<std::size_t>(idx[static_cast<std::size_t>(i)])];
  trace = 0;
  for (const auto& p : pts)
    trace += k(p, p).trace();
  const Eigen::MatrixXd Kmm = kernelMatrix(sub, k);
  if (o.progress)
    o.progress(0.2);
  Eigen::VectorXd lambda;
  Eigen::MatrixXd U;
  const int nev = std::min<int>(o.rank, 3 * m);
  if (3 * m <= 1500 || nev >= 3 * m - 1)
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Kmm);
    lambda = es.eigenvalues().reverse().head(nev);
    U = es.eigenvectors().rowwise().reverse().leftCols(nev);
  }
  else
  {
    Spectra::DenseSymMatProd<double> op(Kmm);
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> eigs(
      op, nev, std::min(3 * m, 2 * nev + 1));
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-10);
    if (eigs.info() != Spectra::CompInfo::Successful)
    {
      throw AlgorithmError("low-rank approximation (Nystrom): the eigen-solver (Spectra) did "
                           "not converge; use the pivoted Cholesky method");
    }
    lambda = eigs.eigenvalues();
    U = eigs.eigenvectors();
  }
  if (o.progress)
    o.progress(0.5);
  int r = 0;
  while (r < lambda.size() && lambda(r) > 1e-10 * lambda(0))
    ++r;
  // B = K_Nm U Lambda^-1/2, so that K ~ K_Nm K_mm^-1 K_mN = B B^T.
  Eigen::MatrixXd Knm(3 * static_cast<Eigen::Index>(N), 3 * m);
  detail::parallelChunks(pts.size(), o.threads, 256, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i)
      for (int j = 0; j < m; ++j)
        Knm.block<3, 3>(3 * static_cast<Eigen::Index>(i), 3 * j) = k(pts[i], sub[static_cast<std::size_t>(j)]);
  });
  Eigen::MatrixXd B = Knm * U.leftCols(r);
  for (int c = 0; c < r; ++c)
    B.col(c) /= std::sqrt(lambda(c));
  if (o.progress)
    o.progress(0.9);
  return B;
}

} // namespace

ShapeModel lowRankApproximation(
  const TriMesh& reference, const MatrixValuedKernel& kernel, const LowRankOptions& options)
{
  requireValidSurface(reference, "Gaussian process reference mesh");
  const int N = static_cast<int>(reference.points.size());
  if (options.rank < 1 || options.rank > 3 * N)
  {
    throw InputError("low-rank approximation: rank " + std::to_string(options.rank) +
      " is impossible for a reference of " + std::to_string(N) + " vertices; choose a rank in 1.." +
      std::to_string(3 * N) + " (3 per vertex)");
  }
  if (!(options.relativeTolerance >= 0 && options.relativeTolerance < 1))
  {
    throw InputError("low-rank approximation: the relative tolerance must be in [0, 1) (got " +
      num(options.relativeTolerance) + ")");
  }
  double trace = 0;
  const Eigen::MatrixXd L = options.method == LowRankOptions::Method::Nystrom
    ? nystrom(reference.points, kernel, options, trace)
    : pivotedCholesky(reference.points, kernel, options, trace);
  ShapeModel model;
  orthonormalise(L, options.rank, options.relativeTolerance, trace, model.basis, model.variance);
  model.reference = reference;
  model.mean.resize(3 * N);
  for (int i = 0; i < N; ++i)
    model.mean.segment<3>(3 * i) = reference.points[static_cast<std::size_t>(i)];
  model.noiseVariance = 0;
  model.buildTime = isoTimeNow();
  model.builderName = "LigamentModeling GaussianProcess lowRankApproximation";
  model.builderParameters = {
    { "kernel", kernel.describe() },
    { "method",
      options.method == LowRankOptions::Method::Nystrom ? "Nystrom" : "PivotedCholesky" },
    { "rank", std::to_string(model.rank()) },
    { "requestedRank", std::to_string(options.rank) },
    { "relativeTolerance", num(options.relativeTolerance) },
    { "kernelTrace", num(trace) },
    { "approximatedTrace", num(model.variance.sum()) },
  };
  if (options.progress)
    options.progress(1.0);
  return model;
}

// --- posterior ------------------------------------------------------------------------------

void requireValidModel(const ShapeModel& model, const std::string& what)
{
  const auto n = model.mean.size();
  if (n == 0 || n % 3 != 0)
  {
    throw InputError(what + ": the model is empty or its mean is not 3 values per point");
  }
  if (static_cast<std::size_t>(n / 3) != model.reference.points.size())
  {
    throw InputError(what + ": the model's mean has " + std::to_string(n / 3) +
      " points but its reference mesh " + std::to_string(model.reference.points.size()));
  }
  if (model.basis.rows() != n || model.basis.cols() != model.variance.size() || model.rank() < 1)
  {
    throw InputError(what + ": the model's basis (" + std::to_string(model.basis.rows()) + " x " +
      std::to_string(model.basis.cols()) + ") does not match its mean (" + std::to_string(n) +
      ") and variances (" + std::to_string(model.variance.size()) + ")");
  }
  if (!model.mean.allFinite() || !model.basis.allFinite() || !model.variance.allFinite() ||
    (model.variance.array() < 0).any())
  {
    throw InputError(what + ": the model has non-finite values or negative variances");
  }
}

PosteriorResult posteriorModel(
  const ShapeModel& model, const std::vector<PointObservation>& observations, double noiseVariance)
{
  requireValidModel(model, "posterior model");
  if (observations.empty())
  {
    throw InputError("posterior model: no observations given; give at least one landmark");
  }
  if (!(noiseVariance > 0) || !std::isfinite(noiseVariance))
  {
    throw InputError("posterior model: the observation noise variance must be > 0 mm^2 (got " +
      num(noiseVariance) + "); use a small value such as 0.01 for exact landmarks");
  }
  const int N = model.numberOfPoints();
  const int k = model.rank();
  const auto L = static_cast<Eigen::Index>(observations.size());
  Eigen::MatrixXd Qo(3 * L, k);
  Eigen::VectorXd r(3 * L);
  const Eigen::VectorXd sd = model.variance.cwiseSqrt();
  for (Eigen::Index l = 0; l < L; ++l)
  {
    const auto& ob = observations[static_cast<std::size_t>(l)];
    if (ob.pointId < 0 || ob.pointId >= N)
    {
      throw InputError("posterior model: observation " + std::to_string(l) + " refers to point " +
        std::to_string(ob.pointId) + ", outside the model's 0.." + std::to_string(N - 1));
    }
    if (!ob.position.allFinite())
    {
      throw InputError("posterior model: observation " + std::to_string(l) +
        " has a non-finite position");
    }
    Qo.middleRows<3>(3 * l) = model.basis.middleRows<3>(3 * ob.pointId) * sd.asDiagonal();
    r.segment<3>(3 * l) = ob.position - model.mean.segment<3>(3 * ob.pointId);
  }
  Eigen::MatrixXd M = Qo.transpose() * Qo;
  M.diagonal().array() += noiseVariance;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  PosteriorResult out;
  out.coefficientMean = ldlt.solve(Qo.transpose() * r);
  out.coefficientCovariance = noiseVariance * ldlt.solve(Eigen::MatrixXd::Identity(k, k));
  out.coefficientCovariance = 0.5 * (out.coefficientCovariance + out.coefficientCovariance.transpose()).eval();

  // Covariance Q C Q^T with Q = U diag(sd): write diag(sd) C diag(sd) = P S P^T, basis U P.
  const Eigen::MatrixXd A = sd.asDiagonal() * out.coefficientCovariance * sd.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXd s = es.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::MatrixXd P = es.eigenvectors().rowwise().reverse();
  ShapeModel& pm = out.model;
  pm = model;
  pm.mean = model.instanceVector(out.coefficientMean);
  int keep = 0;
  while (keep < s.size() && s(keep) > 1e-14 * std::max(s(0), 1e-300))
    ++keep;
  pm.basis = model.basis * P.leftCols(keep);
  pm.variance = s.head(keep);
  pm.noiseVariance = model.noiseVariance;
  pm.buildTime = isoTimeNow();
  pm.builderParameters.emplace_back("posteriorObservations", std::to_string(L));
  pm.builderParameters.emplace_back("posteriorNoiseVariance", num(noiseVariance));
  return out;
}

} // namespace ligament
