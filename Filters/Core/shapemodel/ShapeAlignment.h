// Rigid motions for the shape-model builder and registration, behind one small function,
// alignRigidly(moving, fixed): the RigidAlign filter's algorithm (Filters/Core/mesh/RigidAlignment.h:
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
  double landmarkRms = 0; ///< with landmarks: RMS distance of the moved landmarks to the fixed ones (mm)
};

/// Corresponding landmarks for alignRigidly: moving[i] (on the moving surface) <-> fixed[i].
struct AlignmentLandmarks
{
  std::vector<Vec3> moving;
  std::vector<Vec3> fixed;
  /// Weight of the landmarks' mean squared distance against the surfaces' mean squared
  /// point-to-plane distance in every ICP step (landmark-weighted ICP); > 0.
  double weight = 1.0;
};

/// The rigid motion taking `moving` onto `fixed` (surfaces, no correspondence needed).
/// `initial`, when given (for example a landmark alignment), is the only start: it is
/// refined by ICP and decides the orientation. `landmarks` (>= 3 pairs, not collinear), when
/// given, replace `initial`: ICP starts from their least-squares (Kabsch) fit and keeps them
/// as weighted point-to-point correspondences (RigidAlignmentOptions::landmarkWeight), so
/// that the surfaces set what the landmarks leave free and the other way round. Throws
/// InputError for collinear landmarks.
RigidAlignmentReport alignRigidly(const TriMesh& moving, const TriMesh& fixed,
  const RigidMotion* initial = nullptr, int threads = 0,
  const AlignmentLandmarks* landmarks = nullptr);

} // namespace ligament
