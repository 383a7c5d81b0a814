#include "BoneSide.h"

namespace ligament
{

bool isKnownSide(const std::string& side)
{
  return side == "left" || side == "right";
}

std::string oppositeSide(const std::string& side)
{
  return side == "left" ? "right" : side == "right" ? "left" : side;
}

std::string effectiveSide(const std::string& side, bool mirrored)
{
  return mirrored ? oppositeSide(side) : side;
}

MirrorDecision decideMirror(MirrorMode requested, const std::string& modelSide,
  const std::string& boneSide, const std::string& what)
{
  MirrorDecision d;
  d.mirror = requested;
  d.reason = requested == MirrorMode::Auto ? "automatic (better rigid fit)" : "given";
  if (!isKnownSide(modelSide) || !isKnownSide(boneSide))
  {
    return d;
  }
  const bool mirror = modelSide != boneSide;
  const std::string sides = "the model is of " + modelSide + " bones and the bone is a " +
    boneSide + " one (field data Side)";
  if (requested == MirrorMode::Auto)
  {
    d.mirror = mirror ? MirrorMode::On : MirrorMode::Off;
    d.reason = "from the sides: " + sides;
  }
  else if ((requested == MirrorMode::On) != mirror)
  {
    d.warning = what + ": Mirror is " + (requested == MirrorMode::On ? "On" : "Off") + " but " +
      sides + "; set Mirror to " + (mirror ? "On" : "Off") +
      " or Automatic, or check the Side of the inputs";
  }
  return d;
}

} // namespace ligament
