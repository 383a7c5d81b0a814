#include "FittingTarget.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

namespace ligament
{

namespace
{
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point toCgal(const Vec3& v)
{
  return Point(v.x(), v.y(), v.z());
}
} // namespace

struct FittingTarget::Impl
{
  std::vector<Triangle> triangles;
  Tree tree;
};

FittingTarget::FittingTarget(const TriMesh& surface)
  : impl_(std::make_unique<Impl>())
{
  for (const auto& t : surface.triangles)
  {
    const Triangle tri(toCgal(surface.points[static_cast<std::size_t>(t[0])]),
      toCgal(surface.points[static_cast<std::size_t>(t[1])]),
      toCgal(surface.points[static_cast<std::size_t>(t[2])]));
    if (!tri.is_degenerate())
      impl_->triangles.push_back(tri);
  }
  if (impl_->triangles.empty())
  {
    throw InputError("shape model fitting: the target surface has no non-degenerate triangles; "
                     "give a triangle surface");
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

FittingTarget::~FittingTarget() = default;

Vec3 FittingTarget::closest(const Vec3& q) const
{
  const Point p = impl_->tree.closest_point(toCgal(q));
  return Vec3(p.x(), p.y(), p.z());
}

Vec3 FittingTarget::closest(const Vec3& q, const Vec3& hint) const
{
  const Point p = impl_->tree.closest_point(toCgal(q), toCgal(hint));
  return Vec3(p.x(), p.y(), p.z());
}

} // namespace ligament
