#include "BoneAxis.h"

#include "MeshChecks.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace ligament
{

BoneFrame boneMainAxis(const TriMesh& bone)
{
  requireValidSurface(bone, "bone");
  double total = 0;
  Vec3 c = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : bone.triangles)
  {
    const Vec3& p0 = bone.points[t[0]];
    const Vec3& p1 = bone.points[t[1]];
    const Vec3& p2 = bone.points[t[2]];
    const double a = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Vec3 g = (p0 + p1 + p2) / 3.0;
    total += a;
    c += a * g;
    second += a * g * g.transpose();
  }
  BoneFrame f;
  c /= total;
  const Eigen::Matrix3d cov = second / total - c * c.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  f.centroid = c;
  f.axis = es.eigenvectors().col(2).normalized();
  f.secondary = es.eigenvectors().col(1).normalized();
  double lo = 0, hi = 0;
  bool first = true;
  for (const auto& p : bone.points)
  {
    const double s = (p - c).dot(f.axis);
    if (first)
    {
      lo = hi = s;
      first = false;
    }
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  f.length = hi - lo;
  return f;
}

} // namespace ligament
