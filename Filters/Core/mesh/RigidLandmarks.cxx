// Corresponding-point fits of RigidAlignment.h: landmarkTransform (Eigen::umeyama, with a
// forced reflection for mirrored fits) and transformPoints.
#include "RigidAlignment.h"

#include "MeshChecks.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <string>

namespace ligament
{

Eigen::Matrix4d landmarkTransform(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
  bool scaling, bool mirrored, const std::string& what)
{
  if (from.size() != to.size())
  {
    throw InputError(what + ": " + std::to_string(from.size()) + " Moving landmarks but " +
      std::to_string(to.size()) + " Fixed landmarks; give the same landmarks, in the same "
      "order, on both");
  }
  if (from.size() < 3)
  {
    throw InputError(what + ": " + std::to_string(from.size()) +
      " landmark pairs; at least 3 (not on one line) are needed");
  }
  requireFinitePoints(from, what + " (Moving)");
  requireFinitePoints(to, what + " (Fixed)");
  const auto n = static_cast<Eigen::Index>(from.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    src.col(i) = from[static_cast<std::size_t>(i)];
    dst.col(i) = to[static_cast<std::size_t>(i)];
  }
  // Collinear (or coincident) landmarks leave the rotation about their line free: the second
  // singular value of the cross-covariance vanishes.
  const Eigen::Matrix3Xd srcDemean = src.colwise() - src.rowwise().mean();
  const Eigen::Matrix3Xd dstDemean = dst.colwise() - dst.rowwise().mean();
  const Eigen::Matrix3d sigma = dstDemean * srcDemean.transpose() / static_cast<double>(n);
  const Eigen::Vector3d d = Eigen::JacobiSVD<Eigen::Matrix3d>(sigma).singularValues();
  if (!(d[1] > 1e-9 * std::max(d[0], 1e-300)))
  {
    throw InputError(what + ": the landmarks lie on one line (or coincide), so they do not "
                            "fix a rotation; use at least 3 landmarks that span a triangle");
  }
  // Umeyama (1991). A mirrored fit is the best rotation of the points reflected by
  // M = diag(-1, 1, 1), followed by M: the orthogonal matrices of determinant -1 are exactly
  // the rotations times M, and M changes neither the variance nor the optimal scale.
  if (mirrored)
  {
    src.row(0) *= -1.0;
  }
  Eigen::Matrix4d T = Eigen::umeyama(src, dst, scaling);
  if (mirrored)
  {
    T.col(0).head<3>() *= -1.0; // T * diag(-1, 1, 1, 1)
  }
  return T;
}

std::vector<Vec3> transformPoints(const Eigen::Matrix4d& T, const std::vector<Vec3>& p)
{
  std::vector<Vec3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    out[i] = T.topLeftCorner<3, 3>() * p[i] + T.topRightCorner<3, 1>();
  }
  return out;
}

} // namespace ligament
