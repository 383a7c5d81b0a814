// The main (length) axis of a bone: the principal axis of its surface.
#pragma once

#include "Mesh.h"

#include <string>

namespace ligament
{

struct BoneFrame
{
  Vec3 centroid = Vec3::Zero(); ///< area-weighted surface centroid
  Vec3 axis = Vec3::UnitZ();    ///< unit main axis (largest principal direction)
  double length = 0;            ///< extent of the surface along the axis
  Vec3 secondary = Vec3::UnitX(); ///< second principal direction
};

/// Area-weighted principal axes of a surface: centroid, axes as columns with their variances
/// in ascending order (so column 2 is the main axis).
struct PrincipalAxes
{
  Vec3 centroid = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d variance = Eigen::Vector3d::Zero();
};

/// Principal axes of the surface, weighting each triangle centroid by its area so that the
/// result does not depend on how densely different parts are meshed. No validation beyond
/// refusing (InputError naming `what`) a surface of zero total area.
PrincipalAxes principalAxes(const TriMesh& surface, const std::string& what);

/// The bone's main axis (validated surface; see principalAxes). The sign of `axis` is
/// arbitrary (principal axes have none); callers that need one orient it themselves.
BoneFrame boneMainAxis(const TriMesh& bone);

/// The bone's principal (length) axis with a reproducible sign: its largest coordinate
/// component is positive (a bone lying along z gets +z). This is what "+axis" and "-axis"
/// of LandmarkPlacement's DistalEndMode and BonePreparation's DistalEndChoice refer to.
Vec3 orientedBoneAxis(const TriMesh& bone);

/// Largest cross-section diameter (mm, perpendicular to `axis`) among the slabs within
/// `bandFraction` of the bone length from its -axis end (plus == false) or +axis end.
double endSectionSize(const TriMesh& bone, const Vec3& axis, bool plus, double bandFraction = 0.15);

} // namespace ligament
