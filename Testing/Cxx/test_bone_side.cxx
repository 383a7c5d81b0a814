// Bone sides and the mirror decision of TransferLandmarks (BoneSide).
#include "BoneSide.h"

#include <gtest/gtest.h>

using namespace ligament;

TEST(BoneSide, KnownAndOppositeSides)
{
  EXPECT_TRUE(isKnownSide("left"));
  EXPECT_TRUE(isKnownSide("right"));
  EXPECT_FALSE(isKnownSide(""));
  EXPECT_FALSE(isKnownSide("Left"));
  EXPECT_FALSE(isKnownSide("unknown"));
  EXPECT_EQ(oppositeSide("left"), "right");
  EXPECT_EQ(oppositeSide("right"), "left");
  EXPECT_EQ(oppositeSide("unknown"), "unknown");
  EXPECT_EQ(effectiveSide("left", false), "left");
  EXPECT_EQ(effectiveSide("left", true), "right");
  EXPECT_EQ(effectiveSide("right", true), "left");
  EXPECT_EQ(effectiveSide("", true), "");
}

TEST(BoneSide, AutomaticFollowsKnownSides)
{
  const MirrorDecision other = decideMirror(MirrorMode::Auto, "left", "right", "T");
  EXPECT_EQ(other.mirror, MirrorMode::On);
  EXPECT_EQ(other.reason,
    "from the sides: the model is of left bones and the bone is a right one (field data Side)");
  EXPECT_TRUE(other.warning.empty());

  const MirrorDecision same = decideMirror(MirrorMode::Auto, "right", "right", "T");
  EXPECT_EQ(same.mirror, MirrorMode::Off);
  EXPECT_NE(same.reason.find("from the sides"), std::string::npos);
  EXPECT_TRUE(same.warning.empty());
}

TEST(BoneSide, AutomaticWithAnUnknownSideTriesBoth)
{
  for (const auto& [model, bone] : { std::pair<std::string, std::string>{ "left", "" },
         { "", "right" }, { "", "" }, { "left", "sinister" } })
  {
    const MirrorDecision d = decideMirror(MirrorMode::Auto, model, bone, "T");
    EXPECT_EQ(d.mirror, MirrorMode::Auto) << model << "/" << bone;
    EXPECT_EQ(d.reason, "automatic (better rigid fit)");
    EXPECT_TRUE(d.warning.empty());
  }
}

TEST(BoneSide, GivenModeIsKeptAndAContradictionReported)
{
  // Agreeing with the sides: no warning.
  const MirrorDecision on = decideMirror(MirrorMode::On, "left", "right", "T");
  EXPECT_EQ(on.mirror, MirrorMode::On);
  EXPECT_EQ(on.reason, "given");
  EXPECT_TRUE(on.warning.empty());
  const MirrorDecision off = decideMirror(MirrorMode::Off, "left", "left", "T");
  EXPECT_EQ(off.mirror, MirrorMode::Off);
  EXPECT_TRUE(off.warning.empty());

  // Contradicting them: kept, reported with the fix.
  const MirrorDecision wrongOff = decideMirror(MirrorMode::Off, "left", "right", "TransferLandmarks");
  EXPECT_EQ(wrongOff.mirror, MirrorMode::Off);
  EXPECT_EQ(wrongOff.reason, "given");
  EXPECT_EQ(wrongOff.warning.rfind("TransferLandmarks: Mirror is Off but the model is of left "
                                   "bones and the bone is a right one", 0), 0u);
  EXPECT_NE(wrongOff.warning.find("set Mirror to On or Automatic"), std::string::npos);
  const MirrorDecision wrongOn = decideMirror(MirrorMode::On, "right", "right", "T");
  EXPECT_EQ(wrongOn.mirror, MirrorMode::On);
  EXPECT_NE(wrongOn.warning.find("Mirror is On"), std::string::npos);
  EXPECT_NE(wrongOn.warning.find("set Mirror to Off"), std::string::npos);

  // Unknown sides: nothing to contradict.
  EXPECT_TRUE(decideMirror(MirrorMode::On, "", "right", "T").warning.empty());
}
