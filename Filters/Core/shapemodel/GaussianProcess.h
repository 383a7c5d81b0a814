// Gaussian Process Morphable Models (Luethi et al. 2018; Scalismo, Statismo): matrix-valued
// kernels on 3D points, their low-rank approximation over a reference mesh (a ShapeModel)
// and GP regression (the posterior model given landmark observations). Units: millimetres.
//
// Kernel convention (as Scalismo's GaussianKernel, NOT exp(-d^2 / (2 sigma^2))):
//   k(x, y) = s * exp(-|x - y|^2 / sigma^2) * I3
// s is the variance (mm^2) of each displacement component, sigma (mm) the length scale.
#pragma once

#include "Mesh.h"
#include "ShapeModel.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace ligament
{

using Mat3 = Eigen::Matrix3d;

/// A matrix-valued positive semi-definite kernel k(x, y) (3 x 3) on points in mm.
class MatrixValuedKernel
{
public:
  virtual ~MatrixValuedKernel() = default;
  virtual Mat3 operator()(const Vec3& x, const Vec3& y) const = 0;
  /// True when k(x, y) is a multiple of I3 for all x, y (lets the approximation skip zeros).
  virtual bool isDiagonal() const { return false; }
  /// Human-readable description, stored in the model's builder parameters.
  virtual std::string describe() const = 0;
};

using KernelPtr = std::shared_ptr<const MatrixValuedKernel>;

/// s * exp(-|x-y|^2 / sigma^2) * I3. Throws InputError unless s > 0 and sigma > 0.
class GaussianKernel : public MatrixValuedKernel
{
public:
  GaussianKernel(double scale, double sigma);
  Mat3 operator()(const Vec3& x, const Vec3& y) const override;
  bool isDiagonal() const override { return true; }
  std::string describe() const override;
  double scale() const { return scale_; }
  double sigma() const { return sigma_; }
  /// The scalar part s * exp(-|x-y|^2 / sigma^2).
  double scalar(const Vec3& x, const Vec3& y) const;

private:
  double scale_;
  double sigma_;
};

/// a(x, y) + b(x, y).
class SumKernel : public MatrixValuedKernel
{
public:
  SumKernel(KernelPtr a, KernelPtr b);
  Mat3 operator()(const Vec3& x, const Vec3& y) const override;
  bool isDiagonal() const override;
  std::string describe() const override;

private:
  KernelPtr a_, b_;
};

/// factor * k(x, y), factor > 0.
class ScaledKernel : public MatrixValuedKernel
{
public:
  ScaledKernel(double factor, KernelPtr k);
  Mat3 operator()(const Vec3& x, const Vec3& y) const override;
  bool isDiagonal() const override;
  std::string describe() const override;

private:
  double factor_;
  KernelPtr k_;
};

/// The sample covariance of training deformation fields u_1..u_n given on the same points
/// p_1..p_N: k(p_i, p_j) = 1/(n-1) sum_s (u_s(p_i) - mean(p_i)) (u_s(p_j) - mean(p_j))^T.
/// At other points the nearest p is used (nearest-neighbour interpolation).
class SampleCovarianceKernel : public MatrixValuedKernel
{
public:
  /// deformations[s][i] = displacement of point i in sample s. Throws InputError with fewer
  /// than 2 samples or when a sample does not have one vector per point.
  SampleCovarianceKernel(std::vector<Vec3> points, const std::vector<std::vector<Vec3>>& deformations);
  ~SampleCovarianceKernel() override;
  Mat3 operator()(const Vec3& x, const Vec3& y) const override;
  std::string describe() const override;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

KernelPtr makeGaussianKernel(double scale, double sigma);
KernelPtr operator+(const KernelPtr& a, const KernelPtr& b);
KernelPtr operator*(double factor, const KernelPtr& k);

/// The method's multi-scale kernel: a smooth, small landmark-scale term plus a large,
/// bone-scale term: sL * exp(-d^2/sigmaL^2) + sB * exp(-d^2/sigmaB^2). Parameters in mm^2
/// (scales) and mm (sigmas); all must be > 0 (InputError naming the parameter otherwise).
struct MultiScaleKernelParameters
{
  double landmarkScale = 4.0;  ///< variance of the fine term, mm^2 (2 mm standard deviation)
  double landmarkSigma = 15.0; ///< length scale of the fine term, mm
  double boneScale = 25.0;     ///< variance of the coarse term, mm^2 (5 mm standard deviation)
  double boneSigma = 80.0;     ///< length scale of the coarse term, mm
};
KernelPtr makeMultiScaleKernel(const MultiScaleKernelParameters& p);

/// Low-rank approximation of the GP over a reference mesh's vertices.
struct LowRankOptions
{
  enum class Method
  {
    /// Greedy pivoted Cholesky of the 3N x 3N kernel matrix, oversampled to max(2 rank,
    /// rank + 30) columns (or until the residual trace is <= relativeTolerance * the kernel's
    /// trace), then eigen-truncated to `rank` modes.
    PivotedCholesky = 0,
    /// Nystrom: the kernel on m sampled vertices, its leading eigenpairs (Eigen, or Spectra
    /// when 3m is large), extended to all vertices.
    Nystrom = 1
  };
  enum class Sampling
  {
    FarthestPoint = 0,
    Random = 1
  };
  Method method = Method::PivotedCholesky;
  int rank = 100;                 ///< maximal rank (number of basis vectors), 1..3N
  double relativeTolerance = 0.0; ///< 0: stop only at `rank`
  int nystromPoints = 0;          ///< m sampled vertices; 0 = min(N, rank + 50)
  Sampling sampling = Sampling::FarthestPoint;
  unsigned seed = 42;
  int threads = 0;                ///< 0 = all hardware threads
  ProgressFn progress;            ///< called from the calling thread only
};

/// A ShapeModel with mean = the reference's points, an orthonormal 3N x r basis and
/// non-increasing variances such that basis * diag(variance) * basis^T approximates the
/// 3N x 3N kernel matrix K[3i+a, 3j+b] = k(p_i, p_j)[a, b]. Modes with variance below
/// 1e-12 * the largest are dropped. Throws InputError for an invalid reference or a rank
/// outside 1..3N.
ShapeModel lowRankApproximation(
  const TriMesh& reference, const MatrixValuedKernel& kernel, const LowRankOptions& options = {});

/// The exact 3N x 3N kernel matrix on the points (for tests and small problems).
Eigen::MatrixXd kernelMatrix(const std::vector<Vec3>& points, const MatrixValuedKernel& kernel);

/// An observed position of a model point (for example a labelled landmark on a target).
struct PointObservation
{
  int pointId = -1; ///< model (reference) vertex id
  Vec3 position = Vec3::Zero(); ///< observed absolute position (mm)
};

/// GP regression in the low-rank basis (Statismo's posterior model). With Q = basis *
/// diag(sqrt(variance)) restricted to the observed rows (Q_o), observations y_o, mean mu_o and
/// noise variance s2 (per coordinate):
///   M = Q_o^T Q_o + s2 I,  coefficient mean = M^-1 Q_o^T (y_o - mu_o),
///   coefficient covariance = s2 M^-1.
/// The posterior model has mean = instance(coefficient mean) and covariance
/// Q (s2 M^-1) Q^T, re-expressed with an orthonormal basis (same rank).
struct PosteriorResult
{
  Eigen::VectorXd coefficientMean;
  Eigen::MatrixXd coefficientCovariance;
  ShapeModel model;
};
/// Throws InputError for an empty observation list, an out-of-range point id, non-finite
/// positions or noiseVariance <= 0.
PosteriorResult posteriorModel(
  const ShapeModel& model, const std::vector<PointObservation>& observations, double noiseVariance);

/// Throws InputError unless the model is consistent (sizes, finite values, rank >= 1).
void requireValidModel(const ShapeModel& model, const std::string& what);

} // namespace ligament
