// The main (length) axis of a bone: the principal axis of its surface.
#pragma once

#include "Mesh.h"

namespace ligament
{

struct BoneFrame
{
  Vec3 centroid = Vec3::Zero(); ///< area-weighted surface centroid
  Vec3 axis = Vec3::UnitZ();    ///< unit main axis (largest principal direction)
  double length = 0;            ///< extent of the surface along the axis
  Vec3 secondary = Vec3::UnitX(); ///< second principal direction
};

/// Principal axes of the surface, weighting each triangle centroid by its area so that the
/// result does not depend on how densely different parts are meshed. The sign of `axis` is
/// arbitrary (principal axes have none); callers that need one orient it themselves.
BoneFrame boneMainAxis(const TriMesh& bone);

} // namespace ligament
