// Rigid motions for the shape-model builder and registration: the motion type, applying it,
// the landmarks' least-squares fit (alignPoints) and the motion of an alignRigid transform
// (rigidMotion). Surfaces are aligned by alignRigid (mesh/RigidAlignment.h: principal-axis
// candidates and point-to-plane ICP). Units: mm.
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

/// The rotation and translation of a 4x4 transform (alignRigid's, without scaling or mirror).
RigidMotion rigidMotion(const Eigen::Matrix4d& transform);

} // namespace ligament
