// Step 2b of the method: a ligament sheet spanned between two bones.
//
//   1. quadrilateral from four end vertices A1, A2 (on bone A) and B1, B2 (on bone B);
//      A1 and B1 are the same end of the ligament, the quad is A1-A2-B2-B1;
//   2. regular sampling of its edges: IntraBoneSamples points along each bone side,
//      InterBoneSamples points across from bone A to bone B;
//   3. bone-side samples projected onto the nearest bone triangle; where a fibre (the straight
//      line between matching contact points) would enter a bone, its contact point on that
//      bone moves round the bone's cross-section at the same height (so the attachment keeps
//      its extent along the bone) to the nearest point from which the fibre stays outside
//      both bones (at most maxContactShift of arc); and the contact points are made bone
//      vertices (the paper's property,
//      for FE boundary conditions): by default inserted into a locally refined copy of the
//      bone (BoneRefinement.h), output with the sheet (ContactMode::Insert); or, as in the
//      paper, snapped to the nearest existing bone vertex, with fewer samples where the bone
//      is coarser than the sampling (ContactMode::Snap);
//   4. interior vertices interpolated between the two projected contact lines;
//   5. triangulated with CGAL (Surface_mesh, quads split along the shorter diagonal), with a
//      consistent orientation: normals along (A2 - A1) x (B1 - A1).
#pragma once

#include "BoneRefinement.h"
#include "Mesh.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace ligament
{

class PointIndex;
class SurfaceIndex;

/// A bone surface prepared for the sheet: validated, with its search structures and axis.
class Bone
{
public:
  /// Validates the mesh (throws InputError naming `name`); open or non-manifold bones are
  /// accepted with a warning (see warnings()).
  Bone(TriMesh mesh, std::string name);
  ~Bone();
  Bone(const Bone&) = delete;
  Bone& operator=(const Bone&) = delete;

  const TriMesh& mesh() const { return mesh_; }
  const std::string& name() const { return name_; }
  const SurfaceIndex& surface() const { return *surface_; }
  const PointIndex& vertices() const { return *vertices_; }
  /// Unit main (length) axis, from the principal axes of the surface (or as set).
  const Vec3& mainAxis() const { return axis_; }
  /// Sets the length axis (for example PrepareBone's LengthAxis); ignored if zero or not finite.
  void setMainAxis(const Vec3& axis);
  bool closed() const { return closed_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// True when `p` is inside the bone by more than `tolerance` (closed bones: ray parity;
  /// open bones: the side of the closest triangle).
  bool contains(const Vec3& p, double tolerance) const;

private:
  TriMesh mesh_;
  std::string name_;
  std::unique_ptr<SurfaceIndex> surface_;
  std::unique_ptr<PointIndex> vertices_;
  Vec3 axis_;
  bool closed_ = false;
  std::vector<std::string> warnings_;
};

struct SheetCorners
{
  Vec3 a1, a2; ///< end vertices on bone A
  Vec3 b1, b2; ///< end vertices on bone B (b1 at the same end as a1)
};

/// How the contact points become bone vertices.
enum class ContactMode
{
  Insert = 0,  ///< inserted as new vertices of a locally refined copy of each bone (default)
  Snap = 1,    ///< snapped to the nearest existing bone vertex (the paper's method)
  Project = 2  ///< left where they meet the surface (not bone vertices)
};

struct SheetOptions
{
  std::string name = "Ligament";
  int intraBoneSamples = 10;  ///< points along each contact line (>= 2)
  int interBoneSamples = 12;  ///< points from bone A to bone B, both contact points included (>= 2)
  ContactMode contactMode = ContactMode::Insert;
  /// mm: a contact point moves at most this far (arc length round the bone's cross-section)
  /// to where its fibre stays outside both bones; farther, the fibre passes through the bone
  /// and the sheet is refused.
  double maxContactShift = 2.0;
  /// mm: inserted contact points this close to a bone vertex, an edge or each other are
  /// that vertex, on that edge, one vertex.
  double insertTolerance = 0.02;
  /// Landmarks farther than this from their bone (mm) are refused as misplaced.
  double maxLandmarkDistance = 5.0;
  /// Names of the four end vertices (A1, A2, B1, B2) used in messages, e.g. landmark labels.
  std::array<std::string, 4> cornerLabels{ { "A1", "A2", "B1", "B2" } };
};

struct LigamentSheetResult
{
  TriMesh sheet;
  std::vector<int> boneContact;  ///< per sheet vertex: 0 none, 1 bone A, 2 bone B
  std::vector<int> boneVertexId; ///< per sheet vertex: its bone vertex (of the refined bone in
                                 ///< Insert mode), or -1
  double widthA = 0;             ///< realised width on bone A: |A1' - A2'| (mm)
  double widthB = 0;             ///< realised width on bone B (mm)
  double length = 0;             ///< mean distance between matching contact points (mm)
  int intraBoneSamples = 0;      ///< samples used along the bones (see buildLigamentSheet)
  double maxContactShift = 0;    ///< mm: the largest move of a contact point (round the section)
  /// Insert mode: the bones with the contact points as vertices (else empty).
  RefinedSurface refinedA, refinedB;
  std::vector<std::string> warnings;
};

/// End vertices from one mid-point per bone, a width per bone and the bones' main axes:
/// A1/A2 = midA +/- widthA/2 * axisA (likewise for B, with axisB turned to agree with axisA).
/// Throws InputError for non-positive widths or a zero axis.
SheetCorners cornersFromMidPoints(const Vec3& midA, double widthA, const Vec3& axisA,
  const Vec3& midB, double widthB, const Vec3& axisB);

/// The same on the bones: the segment along each axis is made long enough (or short enough)
/// that the two ends projected onto the bone are `width` apart (the attachment keeps its width
/// where the bone's surface is inclined to the axis, as on the distal flare of the radius).
SheetCorners cornersFromMidPoints(const Vec3& midA, double widthA, const Vec3& axisA,
  const Vec3& midB, double widthB, const Vec3& axisB, const Bone& boneA, const Bone& boneB);

/// Builds the sheet. In Snap mode, where a bone is coarser than the sampling, fewer samples
/// are used along the bones, with a warning, until every contact sample has a bone vertex of
/// its own. Throws InputError when the end vertices are far from their bones, the sample
/// counts are out of range, both ends snap to one vertex, the bones touch where the ligament
/// runs, or the sheet would pass through a bone (landmarks not on the borders facing each
/// other: a fibre would enter a bone more than 0.05 mm, or its contact would have to move
/// more than maxContactShift).
LigamentSheetResult buildLigamentSheet(
  const Bone& boneA, const Bone& boneB, const SheetCorners& corners, const SheetOptions& options);

} // namespace ligament
