#include "BoneAxis.h"

#include "MeshChecks.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <vector>

namespace ligament
{

PrincipalAxes principalAxes(const TriMesh& m, const std::string& what)
{
  double total = 0;
  Vec3 c = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : m.triangles)
  {
    const Vec3& p0 = m.points[t[0]];
    const Vec3& p1 = m.points[t[1]];
    const Vec3& p2 = m.points[t[2]];
    const double a = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Vec3 g = (p0 + p1 + p2) / 3.0;
    total += a;
    c += a * g;
    second += a * g * g.transpose();
  }
  if (!(total > 0))
  {
    throw InputError(what + ": all " + std::to_string(m.triangles.size()) +
      " triangles are degenerate (zero area): the surface has no usable geometry");
  }
  PrincipalAxes f;
  f.centroid = c / total;
  const Eigen::Matrix3d cov = second / total - f.centroid * f.centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  f.axes = es.eigenvectors();
  f.variance = es.eigenvalues().cwiseMax(0.0);
  return f;
}

BoneFrame boneMainAxis(const TriMesh& bone)
{
  requireValidSurface(bone, "bone");
  const PrincipalAxes pa = principalAxes(bone, "bone");
  BoneFrame f;
  const Vec3 c = pa.centroid;
  f.centroid = c;
  f.axis = pa.axes.col(2).normalized();
  f.secondary = pa.axes.col(1).normalized();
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

Vec3 orientedBoneAxis(const TriMesh& bone)
{
  Vec3 a = boneMainAxis(bone).axis;
  Eigen::Index k = 0;
  a.cwiseAbs().maxCoeff(&k);
  return a[k] < 0 ? Vec3(-a) : a;
}

double endSectionSize(const TriMesh& bone, const Vec3& axis, bool plus, double bandFraction)
{
  std::vector<double> s(bone.points.size());
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (std::size_t i = 0; i < bone.points.size(); ++i)
  {
    s[i] = bone.points[i].dot(axis);
    lo = std::min(lo, s[i]);
    hi = std::max(hi, s[i]);
  }
  const double length = hi - lo;
  const double thickness = std::max(2.0, 0.02 * length);
  double best = 0;
  for (double t = 0; t + thickness <= bandFraction * length + 1e-9; t += 0.5 * thickness)
  {
    const double a = plus ? hi - t - thickness : lo + t;
    std::vector<Vec3> q;
    for (std::size_t i = 0; i < s.size(); ++i)
    {
      if (s[i] >= a && s[i] <= a + thickness)
      {
        q.push_back(bone.points[i] - s[i] * axis);
      }
    }
    const std::size_t stride = 1 + q.size() / 1500; // bound the quadratic diameter search
    for (std::size_t i = 0; i < q.size(); i += stride)
    {
      for (std::size_t j = i + stride; j < q.size(); j += stride)
      {
        best = std::max(best, (q[i] - q[j]).norm());
      }
    }
  }
  return best;
}

} // namespace ligament
