// The target surface of shape-model fitting: closest points on a triangle surface (CGAL AABB
// tree in plain double arithmetic), with an optional hint (the previous closest point of the
// same query vertex), which is what makes the many fitting evaluations fast. Thread-safe.
#pragma once

#include "Mesh.h"

#include <memory>

namespace ligament
{

class FittingTarget
{
public:
  /// Copies the surface. Throws InputError when it has no non-degenerate triangle.
  explicit FittingTarget(const TriMesh& surface);
  ~FittingTarget();
  FittingTarget(const FittingTarget&) = delete;
  FittingTarget& operator=(const FittingTarget&) = delete;

  /// Closest point on the surface to q.
  Vec3 closest(const Vec3& q) const;
  /// Same, starting the search from `hint` (any point on the surface, e.g. the last answer).
  Vec3 closest(const Vec3& q, const Vec3& hint) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace ligament
