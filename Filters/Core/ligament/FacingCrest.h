// The border of a bone that faces its partner bone (for the forearm: the interosseous crests
// of the radius and the ulna), found on cross-sections normal to the bone's length axis.
// Units: millimetres. Method and limits: docs/PlaceLandmarks.md.
//
//   1. cross-sections every `step` mm (plane normal = the length axis): the contour of the
//      bone (the closed loop of largest area, or the longest open chain on a cut bone),
//      oriented counter-clockwise about the axis and resampled at 0.25 mm;
//   2. the facing direction: from the section's centroid to the partner bone's section
//      centroid in the same plane (its nearby vertices when it has no section there),
//      perpendicular to the axis;
//   3. at every contour point, its sharpness: the turning angle of the contour over
//      +/- `window` mm of arc length (convex positive), and its facing angle: between the
//      contour's outward normal over that window and the facing direction; candidates face
//      the partner within `facingHalfAngle`; score = min(sharpness, 120) + facingWeight x
//      cos(facing);
//   4. one continuous curve: the candidate per section that maximises the sum of the scores
//      minus continuityWeight x (change of the polar angle about the section centroid, in
//      degrees)^2 / step (dynamic programming over the sections, Viterbi).
//
// Where the border is sharp (the middle of the radial and the ulnar shaft) the sharpest
// facing convex point wins; where it is round the facing term decides (the point that faces
// the partner most directly).
#pragma once

#include "Mesh.h"

#include <string>
#include <vector>

namespace ligament
{

struct CrestOptions
{
  double step = 1.0;               ///< mm between cross-sections
  double window = 2.0;             ///< mm of arc length on each side for the turning angle
  double facingHalfAngle = 45.0;   ///< degrees: contour normals within this of the facing direction
  double facingWeight = 30.0;      ///< degrees of turning that facing the partner squarely is worth
  double continuityWeight = 0.5;   ///< per degree^2 of polar-angle change per mm
  /// Heights searched, as fractions of `length` from the distal end (clipped to the bone).
  double from = 0.03, to = 0.9;
};

/// One point of the crest: on the bone surface, in the cross-section at `height`.
struct CrestPoint
{
  double height = 0;         ///< mm from the distal end along the axis
  Vec3 point = Vec3::Zero(); ///< on the bone surface
  double turning = 0;        ///< degrees, turning angle of the contour over the window
  double facingAngle = 0;    ///< degrees between the contour normal and the facing direction
  Vec3 facing = Vec3::UnitX(); ///< unit, towards the partner, perpendicular to the axis
  Vec3 sectionCentroid = Vec3::Zero();
  Vec3 partnerCentroid = Vec3::Zero();
  bool partnerSection = true; ///< false: the partner has no section here (nearby vertices used)
};

/// The frame the heights refer to: height(p) = (p - distalEnd) . axis.
struct CrestFrame
{
  Vec3 axis = Vec3::UnitZ();     ///< unit, distal to proximal
  Vec3 distalEnd = Vec3::Zero(); ///< height 0
  double length = 0;             ///< mm, the bone length the fractions refer to
};

struct Crest
{
  std::vector<CrestPoint> points; ///< by increasing height, one per section
  CrestFrame frame;
  std::vector<std::string> warnings;
};

/// A cross-section contour of a surface (points on its triangles, in order).
struct SectionContour
{
  std::vector<Vec3> points;
  bool closed = false;
};

/// The contours of `mesh` in the plane (p - origin) . normal = 0 (normal unit).
std::vector<SectionContour> planeSection(const TriMesh& mesh, const Vec3& origin, const Vec3& normal);

/// Finds the crest of `bone` facing `partner` (same frame, mm). Throws InputError naming
/// `what` when the bone has no cross-sections in the range or the partner lies on the bone's
/// axis (no side faces it).
Crest findFacingCrest(const TriMesh& bone, const TriMesh& partner, const CrestFrame& frame,
  const CrestOptions& options = CrestOptions(), const std::string& what = "Bone");

/// The crest point at `height`: the section there, its candidate nearest to the crest curve
/// (interpolated between its neighbouring points). Throws InputError (naming `what`) when
/// the bone has no section at that height or the height is outside the crest's range by more
/// than one step.
CrestPoint crestPointAt(const TriMesh& bone, const TriMesh& partner, const Crest& crest,
  double height, const CrestOptions& options = CrestOptions(), const std::string& what = "Bone");

} // namespace ligament
