// Synthetic shapes for the shape-model tests and benchmark: icospheres scaled to bone-like
// ellipsoids, and smooth random deformations drawn from a low-rank Gaussian process.
#pragma once

#include "GaussianProcess.h"
#include "Mesh.h"
#include "ShapeAlignment.h"

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace gpmm_test
{
using ligament::TriMesh;
using ligament::Vec3;

/// Icosphere of radius 1 with `levels` subdivisions: 10 * 4^levels + 2 vertices
/// (levels 3: 642, 4: 2562).
inline TriMesh icosphere(int levels)
{
  TriMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double v[12][3] = { { -1, t, 0 }, { 1, t, 0 }, { -1, -t, 0 }, { 1, -t, 0 }, { 0, -1, t },
    { 0, 1, t }, { 0, -1, -t }, { 0, 1, -t }, { t, 0, -1 }, { t, 0, 1 }, { -t, 0, -1 }, { -t, 0, 1 } };
  for (const auto& p : v)
    m.points.push_back(Vec3(p[0], p[1], p[2]).normalized());
  m.triangles = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 }, { 1, 5, 9 },
    { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 }, { 3, 2, 6 },
    { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 }, { 9, 8, 1 } };
  for (int l = 0; l < levels; ++l)
  {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      m.points.push_back((m.points[static_cast<std::size_t>(a)] + m.points[static_cast<std::size_t>(b)]).normalized());
      const int id = static_cast<int>(m.points.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& tr : m.triangles)
    {
      const int a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      next.push_back({ tr[0], a, c });
      next.push_back({ tr[1], b, a });
      next.push_back({ tr[2], c, b });
      next.push_back({ a, b, c });
    }
    m.triangles = std::move(next);
  }
  return m;
}

/// An ellipsoid "bone" with semi-axes (a, b, c) mm, slightly asymmetric (a bulge at +z) so
/// that its principal axes and orientation are well defined.
inline TriMesh boneLike(int levels, double a = 12, double b = 9, double c = 40)
{
  TriMesh m = icosphere(levels);
  for (auto& p : m.points)
  {
    const double bulge = 1.0 + 0.25 * std::exp(-4.0 * (p.z() - 0.8) * (p.z() - 0.8)) * (p.x() > 0 ? 1.0 : 0.6);
    p = Vec3(a * p.x() * bulge, b * p.y() * bulge, c * p.z());
  }
  return m;
}

/// The mesh moved by model coefficients of a low-rank GP model (mean = mesh points).
inline TriMesh deformed(const ligament::ShapeModel& model, const Eigen::VectorXd& alpha)
{
  return model.instance(alpha);
}

/// Standard-normal coefficients, clipped to +-clip.
inline Eigen::VectorXd randomCoefficients(int k, unsigned seed, double clip = 2.5)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd a(k);
  for (int i = 0; i < k; ++i)
    a(i) = std::max(-clip, std::min(clip, g(rng)));
  return a;
}

/// `count` instances of a rank-`rank` multi-scale GP on `ref` (coefficients N(0,1) clipped to
/// +-clip, seeds seed, seed + 1, ...), each rigidly aligned to `ref` (as BuildShapeModel
/// aligns its training shapes), so that a PCA of them has modes of shape, not of pose.
inline std::vector<TriMesh> alignedGpSamples(
  const TriMesh& ref, int rank, int count, unsigned seed, double clip = 2.0)
{
  ligament::LowRankOptions o;
  o.rank = rank;
  const ligament::ShapeModel gp =
    ligament::lowRankApproximation(ref, *ligament::makeMultiScaleKernel({}), o);
  std::vector<TriMesh> shapes;
  for (int s = 0; s < count; ++s)
  {
    const TriMesh m = gp.instance(randomCoefficients(gp.rank(), seed + static_cast<unsigned>(s), clip));
    shapes.push_back(ligament::transformed(m, ligament::alignPoints(m.points, ref.points)));
  }
  return shapes;
}

/// A rotation about a unit axis by `angle` radians.
inline ligament::RigidMotion smallMotion(const Vec3& axis, double angle, const Vec3& t)
{
  ligament::RigidMotion m;
  m.rotation = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  m.translation = t;
  return m;
}

} // namespace gpmm_test
