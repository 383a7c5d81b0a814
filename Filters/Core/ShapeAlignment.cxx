#include "ShapeAlignment.h"

#include "GpmmParallel.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ligament
{

TriMesh transformed(const TriMesh& mesh, const RigidMotion& m)
{
  TriMesh out = mesh;
  for (auto& p : out.points)
    p = m.apply(p);
  return out;
}

std::vector<Vec3> transformed(const std::vector<Vec3>& points, const RigidMotion& m)
{
  std::vector<Vec3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = m.apply(points[i]);
  return out;
}

RigidMotion alignPoints(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed)
{
  if (moving.size() != fixed.size() || moving.size() < 3)
  {
    throw InputError("rigid landmark alignment needs the same number (>= 3) of moving and fixed "
                     "points (got " + std::to_string(moving.size()) + " and " +
      std::to_string(fixed.size()) + ")");
  }
  Vec3 cm = Vec3::Zero(), cf = Vec3::Zero();
  for (std::size_t i = 0; i < moving.size(); ++i)
  {
    cm += moving[i];
    cf += fixed[i];
  }
  cm /= static_cast<double>(moving.size());
  cf /= static_cast<double>(fixed.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < moving.size(); ++i)
    H += (moving[i] - cm) * (fixed[i] - cf).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (sv(1) <= 1e-9 * std::max(sv(0), 1e-300))
  {
    throw InputError("rigid landmark alignment: the landmarks are (nearly) collinear, so the "
                     "rotation is undetermined; use at least 3 landmarks not on one line");
  }
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  RigidMotion m;
  m.rotation = svd.matrixV() * D * svd.matrixU().transpose();
  m.translation = cf - m.rotation * cm;
  return m;
}

namespace
{

struct Frame
{
  Vec3 centroid;
  Eigen::Matrix3d axes; // columns: principal directions, largest first, right-handed
};

Frame principalFrame(const TriMesh& mesh)
{
  // Area-weighted triangle centroids, so that dense regions do not dominate.
  double area = 0;
  Vec3 c = Vec3::Zero();
  std::vector<std::pair<Vec3, double>> tc;
  tc.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
  {
    const Vec3& a = mesh.points[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.points[static_cast<std::size_t>(t[1])];
    const Vec3& d = mesh.points[static_cast<std::size_t>(t[2])];
    const double w = 0.5 * (b - a).cross(d - a).norm();
    const Vec3 g = (a + b + d) / 3.0;
    tc.emplace_back(g, w);
    c += w * g;
    area += w;
  }
  c /= area;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& [g, w] : tc)
    C += w * (g - c) * (g - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Frame f;
  f.centroid = c;
  f.axes = es.eigenvectors().rowwise().reverse();
  if (f.axes.determinant() < 0)
    f.axes.col(2) *= -1;
  return f;
}

std::vector<Vec3> subsample(const std::vector<Vec3>& pts, std::size_t n)
{
  if (pts.size() <= n)
    return pts;
  std::vector<Vec3> out;
  out.reserve(n);
  const double step = static_cast<double>(pts.size()) / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(pts[static_cast<std::size_t>(i * step)]);
  return out;
}

/// Point-to-surface ICP from `start`; returns the refined motion and its RMS.
RigidAlignmentReport icp(const std::vector<Vec3>& moving, const SurfaceIndex& fixed,
  RigidMotion m, int iterations, int threads)
{
  std::vector<Vec3> moved(moving.size()), target(moving.size());
  double rms = std::numeric_limits<double>::infinity();
  for (int it = 0; it <= iterations; ++it)
  {
    for (std::size_t i = 0; i < moving.size(); ++i)
      moved[i] = m.apply(moving[i]);
    double sum2 = 0;
    std::vector<double> d2(moving.size());
    detail::parallelChunks(moving.size(), threads, 256, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i)
      {
        target[i] = fixed.closest(moved[i]).point;
        d2[i] = (target[i] - moved[i]).squaredNorm();
      }
    });
    for (double v : d2)
      sum2 += v;
    const double newRms = std::sqrt(sum2 / static_cast<double>(moving.size()));
    const bool converged = std::abs(rms - newRms) <= 1e-7 * std::max(1.0, newRms);
    rms = newRms;
    if (it == iterations || converged)
      break;
    m = alignPoints(moved, target).after(m);
  }
  return { m, rms };
}

} // namespace

RigidAlignmentReport alignRigidly(
  const TriMesh& moving, const TriMesh& fixed, const RigidMotion* initial, int threads)
{
  requireValidSurface(moving, "rigid alignment moving surface");
  requireValidSurface(fixed, "rigid alignment fixed surface");
  const SurfaceIndex index(fixed);
  const Frame fm = principalFrame(moving), ff = principalFrame(fixed);
  std::vector<RigidMotion> starts;
  const std::vector<Vec3> fine = subsample(moving.points, 3000);
  if (initial)
  {
    // A given start (landmarks) decides the orientation: symmetric bones would otherwise
    // flip to a principal-axes candidate with a slightly lower RMS.
    return icp(fine, index, *initial, 60, threads);
  }
  {
    RigidMotion id;
    id.translation = ff.centroid - fm.centroid;
    starts.push_back(id);
  }
  const double signs[4][3] = { { 1, 1, 1 }, { -1, -1, 1 }, { -1, 1, -1 }, { 1, -1, -1 } };
  for (const auto& s : signs)
  {
    RigidMotion m;
    m.rotation = ff.axes * Eigen::Vector3d(s[0], s[1], s[2]).asDiagonal() * fm.axes.transpose();
    m.translation = ff.centroid - m.rotation * fm.centroid;
    starts.push_back(m);
  }
  const std::vector<Vec3> coarse = subsample(moving.points, 400);
  RigidAlignmentReport best;
  best.rmsDistance = std::numeric_limits<double>::infinity();
  for (const auto& s : starts)
  {
    const RigidAlignmentReport r = icp(coarse, index, s, 25, threads);
    if (r.rmsDistance < best.rmsDistance - 1e-9)
      best = r;
  }
  best = icp(fine, index, best.motion, 60, threads);
  return best;
}

} // namespace ligament
