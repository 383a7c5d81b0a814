// Ligament definition files (Data/iom_definition.json): which ligaments to build between two
// bones, the landmark labels of their end points, widths, thickness and sample counts.
// The same format and checks as Python/ligament_modeling/definition.py (format_version 1).
#pragma once

#include "Mesh.h" // InputError

#include <map>
#include <string>
#include <vector>

namespace ligament
{

struct LigamentSpec
{
  std::string name;     ///< e.g. CB
  std::string fullName; ///< e.g. central band
  /// 0 four landmarks (roles BoneA1, BoneA2, BoneB1, BoneB2), 1 mid-point and width (roles
  /// BoneAMid, BoneBMid): the LigamentSheet EndPointMode.
  int endPointMode = 0;
  std::map<std::string, std::string> labels; ///< role -> landmark label
  double widthA = 0, widthB = 0;             ///< mm (mid-point mode; NaN when not given)
  double thickness = 1.3;                    ///< mm
  int intraBoneSamples = 10;
  int interBoneSamples = 12;

  /// The label of `role`; throws InputError when the ligament has no such role.
  const std::string& label(const std::string& role) const;
};

struct LigamentDefinition
{
  std::string path;
  std::string name;
  std::string boneA, boneB; ///< bone names, e.g. radius, ulna
  std::vector<LigamentSpec> ligaments;

  std::vector<std::string> names() const;
  /// Throws InputError listing the known names when `name` is not defined.
  const LigamentSpec& ligament(const std::string& name) const;
};

/// Parses and validates a definition (text of the file `path`, used in messages). Every
/// problem throws InputError "FILE: FIELD: what is wrong".
LigamentDefinition parseLigamentDefinition(const std::string& text, const std::string& path);

/// Reads `path` and parses it; a missing or unreadable file throws InputError.
LigamentDefinition readLigamentDefinition(const std::string& path);

} // namespace ligament
