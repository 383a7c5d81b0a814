// Step 2b of the method: a ligament sheet spanned between two bones.
//
//   1. quadrilateral from four end vertices A1, A2 (on bone A) and B1, B2 (on bone B);
//      A1 and B1 are the same end of the ligament, the quad is A1-A2-B2-B1;
//   2. regular sampling of its edges: IntraBoneSamples points along each bone side,
//      InterBoneSamples points across from bone A to bone B;
//   3. bone-side samples projected onto the nearest bone triangle, then snapped to the
//      nearest existing bone vertex (so the contact line runs over real bone vertices, for
//      FE boundary conditions); on a bone coarser than the sampling, fewer samples are
//      used so that each has a vertex of its own;
//   4. interior vertices interpolated between the two projected contact lines;
//   5. triangulated with CGAL (Surface_mesh, quads split along the shorter diagonal), with a
//      consistent orientation: normals along (A2 - A1) x (B1 - A1).
#pragma once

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
  /// Unit main (length) axis, from the principal axes of the surface.
  const Vec3& mainAxis() const { return axis_; }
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

struct SheetOptions
{
  std::string name = "Ligament";
  int intraBoneSamples = 10;  ///< points along each contact line (>= 2)
  int interBoneSamples = 12;  ///< points from bone A to bone B, both contact points included (>= 2)
  bool snapToBoneVertices = true;
  /// Landmarks farther than this from their bone (mm) are refused as misplaced.
  double maxLandmarkDistance = 5.0;
  /// Names of the four end vertices (A1, A2, B1, B2) used in messages, e.g. landmark labels.
  std::array<std::string, 4> cornerLabels{ { "A1", "A2", "B1", "B2" } };
};

struct LigamentSheetResult
{
  TriMesh sheet;
  std::vector<int> boneContact;  ///< per sheet vertex: 0 none, 1 bone A, 2 bone B
  std::vector<int> boneVertexId; ///< per sheet vertex: the snapped bone vertex id, or -1
  double widthA = 0;             ///< realised width on bone A: |A1' - A2'| (mm)
  double widthB = 0;             ///< realised width on bone B (mm)
  double length = 0;             ///< mean distance between matching contact points (mm)
  int intraBoneSamples = 0;      ///< samples used along the bones (see buildLigamentSheet)
  std::vector<std::string> warnings;
};

/// End vertices from one mid-point per bone, a width per bone and the bones' main axes:
/// A1/A2 = midA +/- widthA/2 * axisA (likewise for B, with axisB turned to agree with axisA).
/// Throws InputError for non-positive widths or a zero axis.
SheetCorners cornersFromMidPoints(const Vec3& midA, double widthA, const Vec3& axisA,
  const Vec3& midB, double widthB, const Vec3& axisB);

/// Builds the sheet. Where a bone is coarser than the sampling (with snapping, some samples
/// would share a bone vertex), fewer samples are used along the bones, with a warning, until
/// every contact sample has a bone vertex of its own. Throws InputError when the end vertices
/// are far from their bones, the sample counts are out of range, both ends snap to one
/// vertex, or the sheet would pass through a bone (landmarks not on the borders facing each
/// other).
LigamentSheetResult buildLigamentSheet(
  const Bone& boneA, const Bone& boneB, const SheetCorners& corners, const SheetOptions& options);

} // namespace ligament
