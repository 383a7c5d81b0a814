// Bone sides (left / right) and the mirroring they imply: whether a model of bones of one
// side is mirrored onto a bone (TransferLandmarks), and the effective side of a shape that
// was mirrored (RigidAlign's Mirrored field). Plain C++, no VTK.
#pragma once

#include "RigidAlignment.h"

#include <string>

namespace ligament
{

/// True for "left" and "right" (the values of PrepareBone's field data Side).
bool isKnownSide(const std::string& side);

/// "right" for "left" and the reverse; any other value unchanged.
std::string oppositeSide(const std::string& side);

/// The side of a shape whose field data say `side` and, when `mirrored`, that it was
/// mirrored (left <-> right) since.
std::string effectiveSide(const std::string& side, bool mirrored);

/// How the model is mirrored onto the bone and why.
struct MirrorDecision
{
  MirrorMode mirror = MirrorMode::Off; ///< for the rigid alignment
  std::string reason;  ///< "given", "automatic (better rigid fit)" or "from the sides: ..."
  std::string warning; ///< non-empty when the requested mode contradicts the known sides
};

/// The mirroring of a model of `modelSide` bones onto a `boneSide` bone (field data Side;
/// anything but "left"/"right" is unknown). When both sides are known they decide
/// MirrorMode::Auto (mirror exactly when they differ) and a requested On/Off that contradicts
/// them is kept but reported in `warning` (prefixed with `what`); otherwise the requested
/// mode stands (Auto: the rigid alignment tries both).
MirrorDecision decideMirror(MirrorMode requested, const std::string& modelSide,
  const std::string& boneSide, const std::string& what);

} // namespace ligament
