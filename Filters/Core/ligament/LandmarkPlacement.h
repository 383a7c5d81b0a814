// Landmarks at given percentages of bone length from the distal end, on the interosseous
// border (the crest facing the other bone of the pair, FacingCrest.h). The labelling step the
// paper did by hand. Units: millimetres. Details and limits: docs/PlaceLandmarks.md.
#pragma once

#include "BoneAxis.h" // orientedBoneAxis, endSectionSize
#include "FacingCrest.h"
#include "Mesh.h"

#include <string>
#include <vector>

namespace ligament
{

enum class DistalEndMode
{
  Automatic = 0, ///< by shape cues (see detectDistalEnd)
  MinusAxis = 1, ///< the end towards -LengthAxis (axis oriented as in orientedBoneAxis)
  PlusAxis = 2,  ///< the end towards +LengthAxis
  NearerHint = 3 ///< the end nearer to PlacementOptions::distalHint
};

struct PlacementOptions
{
  std::vector<std::string> labels;
  std::vector<double> percentages; ///< of bone length from the distal end, each in [0, 100]
  DistalEndMode distalEnd = DistalEndMode::Automatic;
  Vec3 distalHint = Vec3::Zero();
  double maxBoneGap = 30.0; ///< mm: a farther OtherBone is taken to be in another frame
  /// Length axis to use instead of the principal axis (zero: the principal axis), e.g.
  /// PrepareBone's LengthAxis. Signed as orientedBoneAxis for -axis / +axis.
  Vec3 lengthAxis = Vec3::Zero();
  /// Where distalHint comes from, for DistalDecision::reason ("DistalHint" when empty).
  std::string distalHintSource;
  /// The whole bone's length (mm) the percentages refer to; 0: the measured extent along the
  /// axis. Needed for a partial bone (a distal CT segment): its extent is not the bone's length.
  double boneLength = 0;
  /// The bone is a partial segment (PrepareBone's PartialBone): percentages need boneLength.
  bool partialBone = false;
  /// The crest search (sections, sharpness window, facing, continuity).
  CrestOptions crest;
  /// Onto the crest at given heights: when not empty (one point per label, e.g. landmarks
  /// transferred by a shape model), each landmark is placed at the height of its point (its
  /// percentage of length, measured in this bone's frame) and `percentages` is ignored. The
  /// point keeps what it knows (how far along the bone) and the crest gives where the
  /// interosseous border is at that height.
  std::vector<Vec3> atPoints;
};

struct PlacedLandmark
{
  std::string label;
  double requestedPercent = 0;
  double percent = 0;  ///< realised: height of the point above the distal end / length
  Vec3 point = Vec3::Zero(); ///< on the crest, on the bone surface (not necessarily a vertex)
  int vertexId = -1;   ///< the bone vertex nearest to the point
  double vertexDistance = 0; ///< mm from the point to that vertex
  double turning = 0;  ///< degrees: sharpness of the crest there (CrestPoint::turning)
  double facingAngle = 0; ///< degrees between the crest's normal and the direction to OtherBone
  Vec3 sectionCentroid = Vec3::Zero();      ///< of the bone's section
  Vec3 otherSectionCentroid = Vec3::Zero(); ///< of the other bone's section in the same plane
};

/// How the distal end was decided, with the measured cues.
struct DistalDecision
{
  bool plus = false;     ///< true when the distal end is towards +axis
  std::string method;    ///< "automatic", "-axis", "+axis", "hint"
  std::string reason;    ///< the cues in words
  double endSizeMinus = 0, endSizePlus = 0; ///< largest section diameter near each end (mm)
  double lengthRatio = 0; ///< bone length / other bone length
  std::vector<std::string> warnings;
};

struct PlacementResult
{
  std::vector<PlacedLandmark> landmarks;
  double boneLength = 0;     ///< the length the percentages refer to (mm)
  double measuredLength = 0; ///< the bone's extent along the axis (mm)
  Crest crest;               ///< the crest facing OtherBone (covers every landmark's height)
  Vec3 distalEnd = Vec3::Zero();  ///< the most distal bone vertex (height 0)
  Vec3 lengthAxis = Vec3::UnitZ(); ///< unit, from distal to proximal
  DistalDecision distal;
  std::vector<std::string> warnings;
};

/// Automatic distal end of a radius or ulna paired with the other one. Rule: the longer bone
/// of the pair is the ulna (length ratio >= 1.03), the shorter the radius; the radius is
/// distal at its larger end (distal flare vs the small round head), the ulna at its smaller
/// end (small ulnar head vs olecranon and trochlear notch). The ends must differ in largest
/// section diameter by at least 15 %. Throws InputError when it cannot tell.
DistalDecision detectDistalEnd(const TriMesh& bone, const TriMesh& other, const Vec3& axis);

/// Places the landmarks on the crest of Bone facing OtherBone. Validates both bones
/// (non-empty, finite, millimetre scale), the labels and percentages, the crest options, that
/// OtherBone lies beside Bone, and that every percentage falls inside the bone (a partial
/// bone: give options.boneLength).
PlacementResult placeLandmarksByPercentage(
  const TriMesh& bone, const TriMesh& other, const PlacementOptions& options);

} // namespace ligament
