// Step 3 of the method: fill a closed ligament solid (ExtrudeLigament's output) with
// linear tetrahedra (TetGen), carrying the per-vertex labels (BoneContact 0/1/2) to the nodes.
#pragma once

#include "Mesh.h"

#include <array>
#include <string>
#include <vector>

namespace ligament
{

struct TetrahedralizeOptions
{
  /// TetGen -q: upper bound of circumradius / shortest edge of every tetrahedron.
  /// 0 = no quality refinement; otherwise >= 1.0 (TetGen does not terminate below about 1).
  double maxRadiusEdgeRatio = 1.5;
  /// TetGen -q.../d: lower bound of the dihedral angles in degrees, 0 = TetGen's own (none).
  /// At most 20 (larger bounds may make TetGen's refinement run forever). Not guaranteed by
  /// TetGen. With maxRadiusEdgeRatio 0 the switch is "q/d" (TetGen's ratio bound 2.0).
  double minDihedralAngle = 0.0;
  /// TetGen -a: upper bound of every tetrahedron's volume (mm^3), 0 = none.
  double maxVolume = 0.0;
  /// TetGen -Y: keep the boundary triangles as they are (no Steiner points on the surface).
  /// The quality bound then only holds where TetGen could refine with interior points.
  bool preserveBoundary = false;
  /// > 0: first remesh the surface isotropically (CGAL) to this edge length (mm); vertices
  /// with a nonzero label stay where they are, sharp edges (> 60 deg) are kept. 0 = no remeshing.
  double targetEdgeLength = 0.0;
  int remeshIterations = 3;
  /// Run CGAL's self-intersection test before TetGen (only tests switch it off, to reach
  /// TetGen's own self-intersection error).
  bool checkSelfIntersection = true;
  /// Quality remeshing: when targetEdgeLength is 0, preserveBoundary is off (the user did
  /// not ask for the input triangles as they are), maxRadiusEdgeRatio > 0 and more than
  /// maxShareAboveBound of the tetrahedra exceed the bound (TetGen cannot refine next to the
  /// small angles of a curved sheet's triangles), the surface is remeshed isotropically
  /// (labelled vertices kept) and tetrahedralized again with -Y, at edge lengths of 1/2, 0.4
  /// and 1/3 of the thickness in turn until the share is met; the mesh with the smallest
  /// share above the bound (the first one included) is returned.
  bool autoRemesh = true;
  double maxShareAboveBound = 0.01;
  /// The solid's thickness (mm) for that edge length; 0: estimated as 2 x volume / area.
  double thickness = 0.0;
};

/// Shape statistics of a tetrahedral mesh. Radius-edge ratio = circumradius / shortest edge
/// (TetGen's -q measure; sqrt(6)/4 = 0.612 for the regular tetrahedron). Angles in degrees.
struct TetQuality
{
  double minRadiusEdgeRatio = 0;
  double maxRadiusEdgeRatio = 0;
  double minDihedralAngle = 0;
  double maxDihedralAngle = 0;
  double volume = 0;        ///< sum of the signed volumes
  std::size_t inverted = 0; ///< tetrahedra of non-positive signed volume
  double ratioBound = 0;    ///< the radius-edge bound counted against (0: none)
  std::size_t aboveBound = 0; ///< tetrahedra whose ratio exceeds ratioBound (by > 1e-9 relative)
  std::size_t count = 0;    ///< tetrahedra
  /// Share (0..1) of the tetrahedra above the bound.
  double shareAboveBound() const { return count ? double(aboveBound) / double(count) : 0.0; }
};

/// Where a node of the tetrahedral mesh comes from.
struct NodeOrigin
{
  /// The input surface vertex this node is, or -1 for a new (Steiner / remeshing) point.
  int vertex = -1;
  /// For a new point lying on the input surface: the vertices of the smallest input simplex
  /// (vertex, edge or triangle; unused entries -1) containing it. All -1 for interior points.
  std::array<int, 3> simplex{ { -1, -1, -1 } };
};

struct TetrahedralizeResult
{
  TetMesh mesh;                   ///< positively oriented (VTK_TETRA / C3D4 / tet4 order)
  std::vector<NodeOrigin> origin; ///< one per node
  std::vector<int> labels;        ///< carried labels (carryValues with fill 0)
  TetQuality quality;
  double surfaceVolume = 0;   ///< enclosed volume of the surface given to TetGen
  std::string switches;       ///< the TetGen switches used
  std::size_t steinerPoints = 0; ///< nodes that are not input vertices
  /// The quality remeshing (TetrahedralizeOptions::autoRemesh).
  struct Remeshing
  {
    bool tried = false;       ///< the first mesh had too many tetrahedra above the bound
    bool used = false;        ///< the remeshed result is the one returned
    double edgeLength = 0;    ///< the edge length of the returned (or first tried) remeshing (mm)
    double firstShare = 0;    ///< share above the bound of the first (plain TetGen) mesh
    std::string note;         ///< why the remeshed mesh was not used, if it was not
  } remeshing;
  /// Wall-clock seconds of the steps: checks (validation + self-intersection), remeshing,
  /// TetGen, labels (node origins), quality.
  struct Timings
  {
    double checks = 0, remeshing = 0, tetgen = 0, labels = 0, quality = 0;
  } seconds;
};

/// Tetrahedralizes a closed, manifold, consistently oriented triangle surface.
/// `labels` (one int per surface vertex, may be empty) are carried to the nodes: input vertices
/// keep theirs; a new point gets label L only if it lies on an input vertex, edge or triangle
/// all of whose corners have label L (so Steiner points on a bone-contact wall are contact
/// nodes too); every other new point gets 0.
/// Without remeshing and when every input point is used by a triangle, node i is input
/// vertex i for i < surface.points.size(). Throws InputError for a bad surface / options,
/// AlgorithmError when TetGen fails (the message says which TetGen error and what to try).
TetrahedralizeResult tetrahedralizeSurface(const TriMesh& surface, const std::vector<int>& labels,
  const TetrahedralizeOptions& options, const ProgressFn& progress = {});

/// The value of an input per-vertex array at every node: input vertices keep their value, new
/// points on an input simplex whose corners share one value get it, all others get `fill`.
std::vector<int> carryValues(const std::vector<NodeOrigin>& origin,
  const std::vector<int>& values, int fill);

/// Quality statistics (see TetQuality); tetrahedra above `ratioBound` counted when it is > 0.
TetQuality tetQuality(const TetMesh& mesh, double ratioBound = 0);

/// Circumradius / shortest edge of one tetrahedron (infinite for degenerate ones).
double radiusEdgeRatio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The message of the AlgorithmError thrown for a TetGen error code (thrown as an int by
/// TetGen's terminatetetgen: 1 out of memory, 2 internal error, 3 self-intersection,
/// 4 very small input feature, 5 very close input facets, 10 input error).
std::string tetgenErrorMessage(int code, const std::string& switches);

} // namespace ligament
