// The descriptive entries of a ligament definition file that parseLigamentDefinition
// (LigamentDefinition.h) validates or skips but does not keep: every landmark's role, bone
// and percentage of bone length, the sources of the values and their notes, the bones'
// suffixes and the file's units. For the definition reader (vtkLigamentDefinitionReader),
// which gives a client (Python's definition.py) everything the file says.
#pragma once

#include "LigamentDefinition.h"

#include <string>
#include <vector>

namespace ligament
{

struct LandmarkSpecDetails
{
  std::string role;  ///< BoneA1, BoneA2, BoneB1, BoneB2, BoneAMid or BoneBMid
  std::string label; ///< e.g. CBP_R
  std::string bone;  ///< BoneA or BoneB
  double percentOfLength = 0; ///< of the bone length from the distal end
  std::string source; ///< a key of the definition's sources, or ""
  std::string note;
};

struct LigamentSpecDetails
{
  std::string mode; ///< four_landmarks or mid_point_width
  std::vector<LandmarkSpecDetails> landmarks; ///< in the file's order
  std::string widthSource, thicknessSource, samplesSource;
  std::string widthNote, thicknessNote, samplesNote;
};

struct DefinitionSource
{
  std::string key, citation, doi; ///< doi "" when null
};

struct LigamentDefinitionDetails
{
  LigamentDefinition definition; ///< parseLigamentDefinition's result
  int formatVersion = 1;
  std::string units, percentOfLength;
  std::string boneASuffix, boneBSuffix;
  std::vector<DefinitionSource> sources;
  int defaultIntraBoneSamples = 10, defaultInterBoneSamples = 12;
  double defaultThickness = 0; ///< NaN when the file has no defaults.thickness_mm
  std::vector<LigamentSpecDetails> ligaments; ///< one per definition.ligaments, same order
};

/// parseLigamentDefinition plus the descriptive entries; a source key that is not in
/// `sources` throws InputError "FILE: WHERE.KEY: unknown source ..." (as definition.py).
LigamentDefinitionDetails parseLigamentDefinitionDetails(const std::string& text, const std::string& path);

/// Reads `path` and parses it (a missing or unreadable file throws InputError).
LigamentDefinitionDetails readLigamentDefinitionDetails(const std::string& path);

} // namespace ligament
