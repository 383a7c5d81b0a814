// Local refinement of a bone surface so that given surface points (a ligament's contact
// points) become vertices of it: the conforming bone an FE model shares nodes with.
//
// Each point is located on its closest triangle. A point within `tolerance` of a vertex is
// that vertex; within `tolerance` of an edge it is put on the edge (shared by both triangles
// of the edge); otherwise it lies inside the triangle. Every triangle that receives points is
// re-triangulated in its own plane by a constrained Delaunay triangulation (CGAL) of its
// corners, the points on its edges (the edges kept as constraints, so neighbours stay
// conforming) and the points inside it. The surface does not change shape (every new vertex
// lies on the original triangle), the original vertices keep their ids and positions, the
// new ones are appended: ids of an earlier refinement stay valid (refinements chain).
#pragma once

#include "Mesh.h"

#include <array>
#include <vector>

namespace ligament
{

class SurfaceIndex;

struct RefinedSurface
{
  TriMesh mesh;                 ///< the original vertices first (same ids), then the new ones
  std::vector<int> vertexIds;   ///< per input point: its vertex in `mesh`
  /// Per new vertex (id >= original vertex count): the original triangle's corners and the
  /// barycentric weights of the vertex in it (for interpolating point data).
  std::vector<std::array<int, 3>> newVertexCorners;
  std::vector<std::array<double, 3>> newVertexWeights;
  std::vector<int> parentTriangle; ///< per output triangle: the input triangle it is part of
  int inserted = 0;                ///< new vertices
  int reused = 0;                  ///< points that were (within tolerance) existing vertices
};

/// Inserts `points` (on or near the surface; each is first moved to its closest point on
/// `mesh`, found with `index`, the SurfaceIndex of `mesh`) as vertices. Points closer than
/// `tolerance` (mm) to each other become one vertex. Throws AlgorithmError if a triangle
/// cannot be re-triangulated.
RefinedSurface insertSurfacePoints(const TriMesh& mesh, const SurfaceIndex& index,
  const std::vector<Vec3>& points, double tolerance = 0.02);

} // namespace ligament
