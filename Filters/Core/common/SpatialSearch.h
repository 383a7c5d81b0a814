// Nearest-vertex and closest-point-on-surface queries, behind small interfaces:
// PointIndex wraps a nanoflann k-d tree, SurfaceIndex a CGAL AABB tree of triangles.
#pragma once

#include "Mesh.h"

#include <memory>
#include <utility>
#include <vector>

namespace ligament
{

/// Nearest vertex of a fixed point set (nanoflann k-d tree). Queries are thread-safe.
class PointIndex
{
public:
  /// Keeps a reference to `points`: they must outlive the index.
  explicit PointIndex(const std::vector<Vec3>& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// Index of the nearest point and the squared distance to it.
  std::pair<int, double> nearest(const Vec3& query) const;
  /// Indices of the k nearest points, nearest first.
  std::vector<int> kNearest(const Vec3& query, int k) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Closest point on a triangle surface (CGAL AABB tree). Queries are thread-safe.
class SurfaceIndex
{
public:
  /// Copies the mesh: `mesh` need not outlive the index.
  explicit SurfaceIndex(const TriMesh& mesh);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  struct Hit
  {
    Vec3 point;        ///< closest point on the surface
    int triangle = -1; ///< index (in the input mesh) of the triangle it lies on
    double distance = 0;
  };
  Hit closest(const Vec3& query) const;
  /// Same closest point (up to ties between triangles at the same distance), the search
  /// started from `hint`, a hit of an earlier query (a point on the surface and its
  /// triangle): when the hint is near, as for the previous query in spatialOrder(), the tree
  /// is pruned from the start and the internal k-d tree search for a first hint is skipped.
  Hit closest(const Vec3& query, const Hit& hint) const;

  /// True if the open segment (a,b) crosses the surface (end points on it are ignored
  /// when they lie within `tolerance` of it).
  bool segmentCrosses(const Vec3& a, const Vec3& b, double tolerance) const;

  /// The first point where the segment from `a` to `b` meets the surface, as the parameter
  /// t in [from, 1] of a + t (b - a); a negative value when it does not meet it there.
  double firstHit(const Vec3& a, const Vec3& b, double from = 0.0) const;

  /// Number of triangles the ray from `origin` along `direction` crosses (for inside tests
  /// on closed surfaces: odd means inside).
  int rayCrossings(const Vec3& origin, const Vec3& direction) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The indices 0..n-1 of `points` in Hilbert-curve order (CGAL::hilbert_sort, deterministic):
/// consecutive points are near each other, so each query can start from the previous hit.
std::vector<std::size_t> spatialOrder(const std::vector<Vec3>& points);

} // namespace ligament
