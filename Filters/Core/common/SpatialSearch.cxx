#include "SpatialSearch.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>

#include <mutex>
#include <numeric>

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
// Intersection tests (segmentCrosses, rayCrossings) with exact predicates; closest-point
// queries in plain double arithmetic (also shape-model fitting's target): CGAL's closest-point traversal with
// Epick spends most of its time in filtered sphere/box and orientation predicates, while the
// constructed closest point is computed in double either way.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using TriIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using KD = CGAL::Simple_cartesian<double>;
using DTriangle = KD::Triangle_3;
using DTriIterator = std::vector<DTriangle>::const_iterator;
using DPrimitive = CGAL::AABB_triangle_primitive<KD, DTriIterator>;
using DTree = CGAL::AABB_tree<CGAL::AABB_traits<KD, DPrimitive>>;

K::Point_3 toCgal(const Vec3& v)
{
  return { v.x(), v.y(), v.z() };
}

KD::Point_3 toDouble(const Vec3& v)
{
  return { v.x(), v.y(), v.z() };
}
} // namespace

struct SurfaceIndex::Impl
{
  std::vector<Triangle> triangles;   // non-degenerate input triangles (exact predicates)
  std::vector<DTriangle> dTriangles; // the same, for the closest-point tree
  std::vector<int> original; // input triangle index of each stored triangle
  std::vector<int> stored;   // stored index of each input triangle (-1: degenerate, dropped)
  DTree closestTree;
  // Built on the first intersection query (most users only ask for closest points).
  mutable Tree intersectionTree;
  mutable std::once_flag intersectionTreeBuilt;

  const Tree& intersections() const
  {
    std::call_once(intersectionTreeBuilt, [this]() {
      intersectionTree.insert(triangles.cbegin(), triangles.cend());
      intersectionTree.build();
    });
    return intersectionTree;
  }

  SurfaceIndex::Hit hit(const Vec3& q, const DTree::Point_and_primitive_id& pp) const
  {
    SurfaceIndex::Hit h;
    h.point = Vec3(pp.first.x(), pp.first.y(), pp.first.z());
    h.triangle = original[static_cast<std::size_t>(pp.second - dTriangles.cbegin())];
    h.distance = (h.point - q).norm();
    return h;
  }
};

SurfaceIndex::SurfaceIndex(const TriMesh& mesh)
  : impl_(std::make_unique<Impl>())
{
  impl_->triangles.reserve(mesh.triangles.size());
  impl_->dTriangles.reserve(mesh.triangles.size());
  impl_->stored.assign(mesh.triangles.size(), -1);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
  {
    const auto& t = mesh.triangles[i];
    Triangle tri(toCgal(mesh.points[t[0]]), toCgal(mesh.points[t[1]]), toCgal(mesh.points[t[2]]));
    if (!tri.is_degenerate())
    {
      impl_->stored[i] = static_cast<int>(impl_->triangles.size());
      impl_->triangles.push_back(tri);
      impl_->dTriangles.emplace_back(
        toDouble(mesh.points[t[0]]), toDouble(mesh.points[t[1]]), toDouble(mesh.points[t[2]]));
      impl_->original.push_back(static_cast<int>(i));
    }
  }
  if (impl_->triangles.empty())
  {
    throw InputError("SurfaceIndex: the surface has no non-degenerate triangles");
  }
  impl_->closestTree.insert(impl_->dTriangles.cbegin(), impl_->dTriangles.cend());
  impl_->closestTree.build();
  impl_->closestTree.accelerate_distance_queries();
}

SurfaceIndex::~SurfaceIndex() = default;

SurfaceIndex::Hit SurfaceIndex::closest(const Vec3& q) const
{
  return impl_->hit(q, impl_->closestTree.closest_point_and_primitive(toDouble(q)));
}

SurfaceIndex::Hit SurfaceIndex::closest(const Vec3& q, const Hit& hint) const
{
  const int s = hint.triangle >= 0 && static_cast<std::size_t>(hint.triangle) < impl_->stored.size()
    ? impl_->stored[static_cast<std::size_t>(hint.triangle)]
    : -1;
  if (s < 0)
  {
    return closest(q);
  }
  const DTree::Point_and_primitive_id start(toDouble(hint.point), impl_->dTriangles.cbegin() + s);
  return impl_->hit(q, impl_->closestTree.closest_point_and_primitive(toDouble(q), start));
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
  return impl_->intersections().do_intersect(K::Segment_3(toCgal(a2), toCgal(b2)));
}

double SurfaceIndex::firstHit(const Vec3& a, const Vec3& b, double from) const
{
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  if (!(dd > 0))
  {
    return -1.0;
  }
  using Hit = Tree::Intersection_and_primitive_id<K::Segment_3>::Type;
  std::vector<Hit> hits;
  impl_->intersections().all_intersections(K::Segment_3(toCgal(a), toCgal(b)), std::back_inserter(hits));
  double best = -1.0;
  auto consider = [&](const K::Point_3& p) {
    const double t = (Vec3(p.x(), p.y(), p.z()) - a).dot(d) / dd;
    if (t >= from && (best < 0 || t < best))
    {
      best = t;
    }
  };
  for (const Hit& h : hits)
  {
    if (const K::Point_3* p = boost::get<K::Point_3>(&h.first))
    {
      consider(*p);
    }
    else if (const K::Segment_3* s = boost::get<K::Segment_3>(&h.first))
    {
      consider(s->source()); // the segment lies in the triangle's plane
      consider(s->target());
    }
  }
  return best;
}

int SurfaceIndex::rayCrossings(const Vec3& origin, const Vec3& direction) const
{
  K::Ray_3 ray(toCgal(origin), K::Vector_3(direction.x(), direction.y(), direction.z()));
  return static_cast<int>(impl_->intersections().number_of_intersected_primitives(ray));
}

std::vector<std::size_t> spatialOrder(const std::vector<Vec3>& points)
{
  std::vector<K::Point_3> cgalPoints;
  cgalPoints.reserve(points.size());
  for (const Vec3& v : points)
  {
    cgalPoints.push_back(toCgal(v));
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  using Map = CGAL::Pointer_property_map<K::Point_3>::type;
  CGAL::hilbert_sort(order.begin(), order.end(),
    CGAL::Spatial_sort_traits_adapter_3<K, Map>(CGAL::make_property_map(cgalPoints)));
  return order;
}

} // namespace ligament
