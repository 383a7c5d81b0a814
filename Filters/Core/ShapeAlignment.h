// Rigid alignment used by the shape-model builder, kept behind one small function,
// alignRigidly(moving, fixed), so that it can be swapped for the RigidAlign filter's core
// (Filters/Core/RigidAlignment.h, written separately) once that is available.
// Method here: a given start (landmarks), else principal-axes initialisations (the four
// proper sign choices, plus the centroid-matched identity), each refined by point-to-surface ICP on a vertex
// subsample; the best one is refined further on more vertices. Units: mm.
#pragma once

#include "Mesh.h"

#include <Eigen/Core>

#include <vector>

namespace ligament
{

/// x -> rotation * x + translation.
struct RigidMotion
{
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();

  Vec3 apply(const Vec3& x) const { return rotation * x + translation; }
  /// this after `first`: x -> this(first(x)).
  RigidMotion after(const RigidMotion& first) const
  {
    return { rotation * first.rotation, rotation * first.translation + translation };
  }
};

/// A copy of the mesh moved by m.
TriMesh transformed(const TriMesh& mesh, const RigidMotion& m);
std::vector<Vec3> transformed(const std::vector<Vec3>& points, const RigidMotion& m);

/// Least-squares rotation + translation taking `moving[i]` to `fixed[i]` (Kabsch). Throws
/// InputError with fewer than 3 pairs, different counts or collinear points.
RigidMotion alignPoints(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed);

struct RigidAlignmentReport
{
  RigidMotion motion;
  double rmsDistance = 0; ///< RMS distance of the moved vertices to `fixed` (mm)
};

/// The rigid motion taking `moving` onto `fixed` (surfaces, no correspondence needed).
/// `initial`, when given (for example a landmark alignment), is the only start: it is
/// refined by ICP and decides the orientation.
RigidAlignmentReport alignRigidly(
  const TriMesh& moving, const TriMesh& fixed, const RigidMotion* initial = nullptr, int threads = 0);

} // namespace ligament
