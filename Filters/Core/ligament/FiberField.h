// The fibre direction of a ligament's tetrahedral mesh, from its geometry: the ligament runs
// from the bone-A contact line (radius) to the bone-B contact line (ulna), and its fibres are
// the straight rulings that join corresponding points of the two lines (LigamentSheet builds
// the sheet exactly so: sample i of one contact line is joined to sample i of the other).
//
//   1. the nodes labelled 1 (bone A) and 2 (bone B) are the two contact walls; each wall gets
//      a parameter t in [0, 1] along its main (PCA) axis and a smooth centre line C(t) (least
//      squares quadratic in t through the wall's nodes: the mid-thickness contact line);
//   2. B's parameter is reversed when that pairs the lines better (smaller summed squared
//      ruling length: an untwisted sheet joins end to end);
//   3. every tetrahedron gets the ruling t* whose segment A(t*)-B(t*) passes closest to its
//      centroid, and the unit direction (B(t*) - A(t*)) / |B(t*) - A(t*)|, from A towards B;
//   4. every bone-B contact node gets its ruling vector B(t) - A(t) (t its own parameter): a
//      displacement of strain x that vector stretches each fibre by the same strain.
//
// Why not the gradient of a Laplace field (0 on A, 1 on B): on a Dirichlet wall the gradient
// is normal to the wall, i.e. perpendicular to the contact line, while the IOM fibres meet
// their contact lines obliquely (the CB at about 21 deg to the ulna's axis); near both
// insertions the Laplace direction would be wrong by up to about 70 deg. The rulings are the
// fibres the sheet was built from, on any sheet LigamentSheet makes.
#pragma once

#include "Mesh.h"

#include <array>
#include <string>
#include <vector>

namespace ligament
{

/// A contact line: C(t) = c[0] + c[1] t + c[2] t^2, t in [0, 1].
struct ContactCurve
{
  std::array<Vec3, 3> c{ { Vec3::Zero(), Vec3::Zero(), Vec3::Zero() } };
  Vec3 origin = Vec3::Zero(); ///< centroid of the wall's nodes
  Vec3 axis = Vec3::Zero();   ///< unit main axis (zero for a single node)
  double sMin = 0, sMax = 0;  ///< range of (p - origin) . axis over the nodes
  bool reversed = false;      ///< t = 1 - (s - sMin) / (sMax - sMin)

  Vec3 at(double t) const { return c[0] + t * (c[1] + t * c[2]); }
  /// The parameter of a point (its projection onto the main axis, clamped to [0, 1]).
  double parameter(const Vec3& p) const;
};

struct FiberField
{
  std::vector<Vec3> direction;     ///< per tetrahedron: unit fibre direction, from A towards B
  std::vector<double> ruling;      ///< per tetrahedron: the parameter t* of its ruling
  std::vector<double> distance;    ///< per tetrahedron: centroid to its ruling segment (mm)
  std::vector<Vec3> nodeRuling;    ///< per node: B(t) - A(t) for bone-B contact nodes, else 0
  ContactCurve lineA, lineB;
  double meanLength = 0; ///< mean ruling length |B(t) - A(t)| over t (mm): the fibre length
  double minLength = 0, maxLength = 0;
  std::size_t nodesA = 0, nodesB = 0;
};

/// The fibre field of a tetrahedral ligament mesh whose nodes carry contact labels (1 bone A,
/// 2 bone B, others free; one per node). Throws InputError naming `what` when a label set is
/// empty, the labels do not match the nodes, or the two contact lines (nearly) coincide so
/// that no direction can be defined.
FiberField fiberField(const TetMesh& mesh, const std::vector<int>& labels,
  const std::string& what, const ProgressFn& progress = {});

} // namespace ligament
