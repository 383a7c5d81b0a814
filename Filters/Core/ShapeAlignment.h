// Rigid motions for the shape-model builder and registration, behind one small function,
// alignRigidly(moving, fixed): the RigidAlign filter's algorithm (Filters/Core/RigidAlignment.h:
// principal-axis candidates and point-to-plane ICP; proper rotations only, no scaling).
// Units: mm.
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
