#include "SpatialSearch.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <nanoflann.hpp>

namespace ligament
{

// ---------------------------------------------------------------------------------------
// PointIndex
namespace
{
struct PointCloudAdaptor
{
  const std::vector<Vec3>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const
  {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
  nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>, PointCloudAdaptor, 3, unsigned int>;
} // namespace

struct PointIndex::Impl
{
  PointCloudAdaptor adaptor;
  KdTree tree;
  explicit Impl(const std::vector<Vec3>& p)
    : adaptor{ p }
    , tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16))
  {
  }
};

PointIndex::PointIndex(const std::vector<Vec3>& points)
{
  if (points.empty())
  {
    throw InputError("PointIndex: the point set is empty");
  }
  impl_ = std::make_unique<Impl>(points);
}

PointIndex::~PointIndex() = default;

std::pair<int, double> PointIndex::nearest(const Vec3& q) const
{
  unsigned int index = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double, unsigned int> result(1);
  result.init(&index, &d2);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return { static_cast<int>(index), d2 };
}

std::vector<int> PointIndex::kNearest(const Vec3& q, int k) const
{
  k = std::max(1, std::min<int>(k, static_cast<int>(impl_->adaptor.pts.size())));
  std::vector<unsigned int> idx(k);
  std::vector<double> d2(k);
  const std::size_t n = impl_->tree.knnSearch(q.data(), k, idx.data(), d2.data());
  return std::vector<int>(idx.begin(), idx.begin() + static_cast<long>(n));
}

// ---------------------------------------------------------------------------------------
// SurfaceIndex
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using TriIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 toCgal(const Vec3& v)
{
  return { v.x(), v.y(), v.z() };
}
} // namespace

struct SurfaceIndex::Impl
{
  std::vector<Triangle> triangles;
  std::vector<int> original; // input triangle index of each stored triangle
  Tree tree;
};

SurfaceIndex::SurfaceIndex(const TriMesh& mesh)
  : impl_(std::make_unique<Impl>())
{
  impl_->triangles.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
  {
    const auto& t = mesh.triangles[i];
    Triangle tri(toCgal(mesh.points[t[0]]), toCgal(mesh.points[t[1]]), toCgal(mesh.points[t[2]]));
    if (!tri.is_degenerate())
    {
      impl_->triangles.push_back(tri);
      impl_->original.push_back(static_cast<int>(i));
    }
  }
  if (impl_->triangles.empty())
  {
    throw InputError("SurfaceIndex: the surface has no non-degenerate triangles");
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

SurfaceIndex::~SurfaceIndex() = default;

SurfaceIndex::Hit SurfaceIndex::closest(const Vec3& q) const
{
  const auto pp = impl_->tree.closest_point_and_primitive(toCgal(q));
  Hit hit;
  hit.point = Vec3(pp.first.x(), pp.first.y(), pp.first.z());
  hit.triangle = impl_->original[static_cast<std::size_t>(pp.second - impl_->triangles.cbegin())];
  hit.distance = (hit.point - q).norm();
  return hit;
}

bool SurfaceIndex::segmentCrosses(const Vec3& a, const Vec3& b, double tolerance) const
{
  const Vec3 d = b - a;
  const double len = d.norm();
  if (len <= 2 * tolerance)
  {
    return false;
  }
  const Vec3 u = d / len;
  const Vec3 a2 = a + tolerance * u;
  const Vec3 b2 = b - tolerance * u;
  return impl_->tree.do_intersect(K::Segment_3(toCgal(a2), toCgal(b2)));
}

int SurfaceIndex::rayCrossings(const Vec3& origin, const Vec3& direction) const
{
  K::Ray_3 ray(toCgal(origin), K::Vector_3(direction.x(), direction.y(), direction.z()));
  return static_cast<int>(impl_->tree.number_of_intersected_primitives(ray));
}

} // namespace ligament
