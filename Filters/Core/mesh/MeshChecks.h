// Input validation and topology statistics for triangle surfaces. Every filter runs its
// inputs through these first so that bad input gives a clear message instead of a crash.
#pragma once

#include "Mesh.h"

#include <string>
#include <vector>

namespace ligament
{

/// Edge and size statistics of a triangle surface.
struct SurfaceReport
{
  std::size_t points = 0;
  std::size_t triangles = 0;
  std::size_t boundaryEdges = 0;      ///< edges with one triangle
  std::size_t nonManifoldEdges = 0;   ///< edges with three or more triangles
  std::size_t inconsistentEdges = 0;  ///< interior edges whose two triangles disagree in orientation
  std::size_t degenerateTriangles = 0;///< zero area or repeated vertex
  double area = 0;
  double signedVolume = 0; ///< meaningful for closed surfaces; positive when oriented outward
  Vec3 boundsMin = Vec3::Zero();
  Vec3 boundsMax = Vec3::Zero();

  double maxExtent() const { return (boundsMax - boundsMin).maxCoeff(); }
  bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
  bool manifold() const { return nonManifoldEdges == 0; }
  bool consistentlyOriented() const { return inconsistentEdges == 0; }
};

/// Topology and geometry statistics (no checks, no throws beyond index errors).
SurfaceReport analyseSurface(const TriMesh& mesh);

/// Throws InputError naming `what` when the mesh is empty, has NaN/Inf coordinates,
/// out-of-range triangle indices or only degenerate triangles.
void requireValidSurface(const TriMesh& mesh, const std::string& what);

/// Throws InputError when every coordinate of the points is not finite.
void requireFinitePoints(const std::vector<Vec3>& points, const std::string& what);

/// The smallest largest-extent a bone may have, in mm. Anything smaller is taken to be in
/// metres or centimetres (the data sets users bring mix them).
constexpr double kMinBoneExtentMM = 10.0;

/// The largest largest-extent a bone may have, in mm: no bone is 3 m long, so a larger one is
/// taken to be in micrometres or scaled wrongly.
constexpr double kMaxBoneExtentMM = 3000.0;

/// The largest coordinate magnitude accepted for a bone, in mm (1 km): beyond it the mesh is
/// not in millimetres of a patient frame, and double precision (let alone the float32 of
/// VTK files) no longer resolves sub-millimetre geometry.
constexpr double kMaxCoordinateMM = 1e6;

/// Throws InputError naming `what` when a point lies farther than kMaxCoordinateMM from the
/// origin along any axis.
void requireMillimetreCoordinates(const std::vector<Vec3>& points, const std::string& what);

/// Throws InputError naming `what` when a triangle references a vertex outside the mesh.
void requireTriangleIndices(const TriMesh& mesh, const std::string& what);

/// Throws InputError naming `what`, with the units advice, when a bone's largest extent
/// (mm) is below kMinBoneExtentMM or above kMaxBoneExtentMM.
void requireMillimetreExtent(double extent, const std::string& what);

/// Validates a bone surface: requireValidSurface plus the millimetre coordinate and scale
/// checks. Open or
/// non-manifold bones are accepted (real segmentations are), with a warning appended.
SurfaceReport requireBoneSurface(const TriMesh& bone, const std::string& what,
  std::vector<std::string>* warnings);

/// True when two triangles of a manifold, oriented surface intersect (other than along their
/// shared edges and vertices): CGAL Polygon Mesh Processing, does_self_intersect.
bool selfIntersects(const TriMesh& surface);

/// Total surface area.
double surfaceArea(const TriMesh& mesh);
/// Signed enclosed volume (divergence theorem); positive for an outward-oriented closed mesh.
double signedVolume(const TriMesh& mesh);

/// Area-weighted vertex normals of a consistently oriented triangle surface (unit length).
std::vector<Vec3> vertexNormals(const TriMesh& mesh);

} // namespace ligament
