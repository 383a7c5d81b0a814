#include "RigidAlignment.h"

#include "BoneAxis.h"

#include "MeshChecks.h"
#include "Parallel.h"
#include "SpatialSearch.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>

namespace ligament
{

namespace
{
const char* const kMovingName = "RigidAlign input Moving";
const char* const kFixedName = "RigidAlign input Fixed";

using detail::threadCount;
using detail::WorkPool;

/// Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0)
    return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3)
    return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6)
    return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Closest points on the fixed surface with the normal of the triangle they lie on (with
/// scaling also used for the Moving surface, in its own coordinates).
class FixedSurface
{
public:
  FixedSurface(const TriMesh& mesh, bool exact)
    : mesh_(mesh)
  {
    const std::size_t nt = mesh.triangles.size();
    normals_.resize(nt, Vec3::Zero());
    std::vector<int> count(mesh.points.size() + 1, 0);
    for (std::size_t t = 0; t < nt; ++t)
    {
      const auto& tri = mesh.triangles[t];
      const Vec3 n = (mesh.points[tri[1]] - mesh.points[tri[0]])
                       .cross(mesh.points[tri[2]] - mesh.points[tri[0]]);
      const double len = n.norm();
      if (!(len > 0))
      {
        continue; // degenerate: never a correspondence
      }
      normals_[t] = n / len;
      for (int k = 0; k < 3; ++k)
      {
        ++count[static_cast<std::size_t>(tri[k]) + 1];
      }
    }
    if (exact)
    {
      surface_ = std::make_unique<SurfaceIndex>(mesh);
      return;
    }
    // Vertex -> incident non-degenerate triangles (CSR), and a k-d tree of the vertices that
    // have at least one.
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      count[v + 1] += count[v];
    }
    ringStart_ = count;
    ring_.resize(static_cast<std::size_t>(count.back()));
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
    {
      if (normals_[t].isZero())
      {
        continue;
      }
      for (int k = 0; k < 3; ++k)
      {
        ring_[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh.triangles[t][k])]++)] =
          static_cast<int>(t);
      }
    }
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      if (ringStart_[v + 1] > ringStart_[v])
      {
        usedPoints_.push_back(mesh.points[v]);
        usedIds_.push_back(static_cast<int>(v));
      }
    }
    if (usedPoints_.empty())
    {
      throw InputError(std::string(kFixedName) +
        " has only degenerate (zero-area) triangles: connect a real triangle surface");
    }
    points_ = std::make_unique<PointIndex>(usedPoints_);
  }

  struct Match
  {
    Vec3 point;
    Vec3 normal;
  };

  Match closest(const Vec3& p) const
  {
    if (surface_)
    {
      const SurfaceIndex::Hit h = surface_->closest(p);
      return { h.point, normals_[static_cast<std::size_t>(h.triangle)] };
    }
    const int v = usedIds_[static_cast<std::size_t>(points_->nearest(p).first)];
    Match best{ mesh_.points[static_cast<std::size_t>(v)], Vec3::Zero() };
    double bestD2 = std::numeric_limits<double>::infinity();
    for (int k = ringStart_[static_cast<std::size_t>(v)];
         k < ringStart_[static_cast<std::size_t>(v) + 1]; ++k)
    {
      const int t = ring_[static_cast<std::size_t>(k)];
      const auto& tri = mesh_.triangles[static_cast<std::size_t>(t)];
      const Vec3 q = closestOnTriangle(p, mesh_.points[tri[0]], mesh_.points[tri[1]],
        mesh_.points[tri[2]]);
      const double d2 = (q - p).squaredNorm();
      if (d2 < bestD2)
      {
        bestD2 = d2;
        best = { q, normals_[static_cast<std::size_t>(t)] };
      }
    }
    return best;
  }

private:
  const TriMesh& mesh_;
  std::vector<Vec3> normals_;
  std::vector<int> ringStart_;
  std::vector<int> ring_;
  std::vector<Vec3> usedPoints_;
  std::vector<int> usedIds_;
  std::unique_ptr<PointIndex> points_;
  std::unique_ptr<SurfaceIndex> surface_;
};

/// Landmark pairs that take part in ICP (landmark-weighted ICP): Moving landmarks (moving
/// coordinates), the Fixed ones, and the weight of their mean squared distance.
struct LandmarkPairs
{
  const std::vector<Vec3>* moving = nullptr;
  const std::vector<Vec3>* fixed = nullptr;
  double weight = 0;
};

struct IcpRun
{
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  double rms = 0;
  double rmsAll = 0;
  /// RMS distance of the transformed Moving landmarks to the Fixed ones (with LandmarkPairs).
  double landmarkRms = 0;
  /// With scaling: sqrt of the mean of the two trimmed mean squared distances (Moving ->
  /// Fixed and Fixed -> Moving); without it, rms. With landmark pairs: sqrt(that squared +
  /// weight x the landmarks' mean squared distance), the objective ICP lowers.
  double symmetricRms = 0;
  int iterations = 0;
  bool converged = false;
};

Vec3 apply(const Eigen::Matrix4d& T, const Vec3& p)
{
  return T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>();
}

/// The trimmed reverse (Fixed -> Moving) matches used with scaling: `points` (Fixed
/// vertices, fixed coordinates) and the Moving surface (in moving coordinates).
struct ReverseMatches
{
  const std::vector<Vec3>* points;
  const FixedSurface* moving;
};

/// Keeps the `keep` smallest of `order` first; returns their sum.
double trimmed(std::vector<std::pair<double, std::size_t>>& order, std::size_t keep)
{
  if (keep < order.size())
  {
    std::nth_element(order.begin(), order.begin() + static_cast<long>(keep), order.end());
  }
  double kept = 0;
  for (std::size_t k = 0; k < keep; ++k)
  {
    kept += order[k].first;
  }
  return kept;
}

std::size_t keptCount(std::size_t n, double fraction)
{
  return std::max<std::size_t>(
    std::min<std::size_t>(n, 3), static_cast<std::size_t>(std::ceil(fraction * n)));
}

/// Trimmed point-to-plane ICP of `source` (moving coordinates) from T0. With `reverse`
/// (only with scaling) the objective is symmetric: see alignRigid.
IcpRun runIcp(const std::vector<Vec3>& source, const Eigen::Matrix4d& T0,
  const FixedSurface& fixed, const RigidAlignmentOptions& opt, int maxIterations, WorkPool& pool,
  const ProgressFn& progress, const ReverseMatches* reverse = nullptr,
  const LandmarkPairs* landmarks = nullptr)
{
  const std::size_t nl =
    landmarks && landmarks->weight > 0 && landmarks->moving ? landmarks->moving->size() : 0;
  const std::size_t n = source.size();
  const std::size_t keep = keptCount(n, opt.trimFraction);
  const int unknowns = opt.allowScaling ? 7 : 6;
  std::vector<Vec3> x(n), q(n), nrm(n);
  std::vector<std::pair<double, std::size_t>> order(n);
  // Reverse matches: Fixed vertex p[j] <-> closest point xr[j] on the transformed Moving
  // surface, with that surface's normal nrmR[j] there.
  const std::size_t nr = reverse ? reverse->points->size() : 0;
  const std::size_t keepR = reverse ? keptCount(nr, opt.trimFraction) : 0;
  std::vector<Vec3> xr(nr), nrmR(nr);
  std::vector<std::pair<double, std::size_t>> orderR(nr);
  IcpRun run;
  run.transform = T0;
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it)
  {
    pool.run(n, [&](std::size_t i) {
      x[i] = apply(run.transform, source[i]);
      const FixedSurface::Match m = fixed.closest(x[i]);
      q[i] = m.point;
      nrm[i] = m.normal;
      order[i] = { (q[i] - x[i]).squaredNorm(), i };
    });
    double all = 0;
    for (const auto& o : order)
    {
      all += o.first;
    }
    const double kept = trimmed(order, keep);
    Vec3 c = Vec3::Zero();
    for (std::size_t k = 0; k < keep; ++k)
    {
      c += x[order[k].second];
    }
    c /= static_cast<double>(keep);
    run.rms = std::sqrt(kept / static_cast<double>(keep));
    run.rmsAll = std::sqrt(all / static_cast<double>(n));
    run.symmetricRms = run.rms;
    if (reverse)
    {
      // A similarity keeps the closest point: search in moving coordinates, so the Moving
      // surface index is built once. Normals map with the inverse transpose.
      const Eigen::Matrix4d inverse = run.transform.inverse();
      const Eigen::Matrix3d normalMap = inverse.topLeftCorner<3, 3>().transpose();
      pool.run(nr, [&](std::size_t j) {
        const Vec3& p = (*reverse->points)[j];
        const FixedSurface::Match m = reverse->moving->closest(apply(inverse, p));
        xr[j] = apply(run.transform, m.point);
        nrmR[j] = (normalMap * m.normal).normalized();
        orderR[j] = { (p - xr[j]).squaredNorm(), j };
      });
      const double keptR = trimmed(orderR, keepR);
      run.symmetricRms = std::sqrt(
        0.5 * (kept / static_cast<double>(keep) + keptR / static_cast<double>(keepR)));
    }
    double landmarkMean = 0;
    for (std::size_t l = 0; l < nl; ++l)
      landmarkMean += (apply(run.transform, (*landmarks->moving)[l]) - (*landmarks->fixed)[l]).squaredNorm();
    if (nl > 0)
    {
      landmarkMean /= static_cast<double>(nl);
      run.landmarkRms = std::sqrt(landmarkMean);
      run.symmetricRms =
        std::sqrt(run.symmetricRms * run.symmetricRms + landmarks->weight * landmarkMean);
    }
    if (!std::isfinite(run.symmetricRms))
    {
      throw AlgorithmError("RigidAlign: the ICP distances became non-finite at iteration " +
        std::to_string(it) + "; check the inputs for extreme coordinates");
    }
    if (it > 0 && std::abs(previous - run.symmetricRms) < opt.tolerance)
    {
      run.converged = true;
      break;
    }
    if (it >= maxIterations)
    {
      break;
    }
    // Linearised point-to-plane step about the centroid c of the kept moving points:
    // x' = c + (1 + sigma)(I + [w]x)(x - c) + t; residual n.(x' - q) = 0.
    double L2 = 0;
    for (std::size_t k = 0; k < keep; ++k)
    {
      L2 += (x[order[k].second] - c).squaredNorm();
    }
    const double L = std::max(std::sqrt(L2 / static_cast<double>(keep)), 1e-12);
    Eigen::Matrix<double, 7, 7> AtA = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> Atb = Eigen::Matrix<double, 7, 1>::Zero();
    // One row n.(x' - q) = 0 for a point x moving with the transform, matched with q.
    auto addRow = [&](const Vec3& xi, const Vec3& qi, const Vec3& nn, double weight) {
      const Vec3 y = (xi - c) / L;
      Eigen::Matrix<double, 7, 1> a;
      a.head<3>() = y.cross(nn);
      a.segment<3>(3) = nn;
      a[6] = nn.dot(y);
      const double b = nn.dot(qi - xi) / L;
      AtA.selfadjointView<Eigen::Lower>().rankUpdate(a, weight);
      Atb += (weight * b) * a;
    };
    // Symmetric: both directions weigh the same (means), whatever the vertex counts.
    const double weight = reverse ? 1.0 / static_cast<double>(keep) : 1.0;
    for (std::size_t k = 0; k < keep; ++k)
    {
      const std::size_t i = order[k].second;
      addRow(x[i], q[i], nrm[i], weight);
    }
    for (std::size_t k = 0; k < keepR; ++k)
    {
      const std::size_t j = orderR[k].second;
      addRow(xr[j], (*reverse->points)[j], nrmR[j], 1.0 / static_cast<double>(keepR));
    }
    // Landmark pairs: point-to-point, one row per coordinate (a "plane" normal to each axis),
    // weighted so that the landmark term is weight x their mean against the surface mean.
    if (nl > 0)
    {
      // One-sided: the surface rows (weight 1) sum to keep x their mean. Symmetric: the two
      // means sum to 2 x the squared symmetric RMS.
      const double wl = landmarks->weight / static_cast<double>(nl) *
        (reverse ? 2.0 : static_cast<double>(keep));
      for (std::size_t l = 0; l < nl; ++l)
      {
        const Vec3 xl = apply(run.transform, (*landmarks->moving)[l]);
        for (int d = 0; d < 3; ++d)
          addRow(xl, (*landmarks->fixed)[l], Vec3::Unit(d), wl);
      }
    }
    Eigen::VectorXd u;
    {
      const Eigen::MatrixXd A =
        AtA.topLeftCorner(unknowns, unknowns).selfadjointView<Eigen::Lower>();
      Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
      u = ldlt.solve(Atb.head(unknowns));
      if (ldlt.info() != Eigen::Success || !u.allFinite())
      {
        throw AlgorithmError("RigidAlign: the ICP step is undetermined at iteration " +
          std::to_string(it) +
          " (the matched part of Fixed is flat or too small); provide more overlap, a higher "
          "TrimFraction, or a better initial alignment");
      }
    }
    const Vec3 w = u.head<3>();
    const Vec3 t = L * u.segment<3>(3);
    const double sigma = opt.allowScaling ? u[6] : 0.0;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    const double angle = w.norm();
    if (angle > 0)
    {
      R = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    }
    Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
    U.topLeftCorner<3, 3>() = (1.0 + sigma) * R;
    U.topRightCorner<3, 1>() = c + t - (1.0 + sigma) * R * c;
    run.transform = U * run.transform;
    run.iterations = it + 1;
    previous = run.symmetricRms;
    if (progress)
    {
      progress(static_cast<double>(it + 1) / maxIterations);
    }
    if (angle < 1e-15 && t.norm() < 1e-15 * L && std::abs(sigma) < 1e-15)
    {
      // Nothing moves any more: evaluate once more and stop.
      maxIterations = it + 1;
    }
  }
  return run;
}

void requireOptions(const RigidAlignmentOptions& o)
{
  auto fail = [](const std::string& m) { throw InputError("RigidAlign: " + m); };
  if (o.maxIterations < 1)
    fail("MaximumIterations is " + std::to_string(o.maxIterations) +
      "; it must be at least 1 (default 100)");
  if (!(o.trimFraction > 0 && o.trimFraction <= 1))
  {
    std::ostringstream os;
    os << "TrimFraction is " << o.trimFraction
       << "; it must be in (0, 1]: 1 for full overlap, for example 0.9 for partial overlap";
    fail(os.str());
  }
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
  {
    std::ostringstream os;
    os << "Tolerance is " << o.tolerance
       << "; it must be a positive RMS change in mm (default 1e-6)";
    fail(os.str());
  }
  if (!(o.landmarkWeight >= 0) || !std::isfinite(o.landmarkWeight))
  {
    std::ostringstream os;
    os << "the landmark weight is " << o.landmarkWeight
       << "; it must be >= 0 (0: landmarks only start ICP)";
    fail(os.str());
  }
  if (o.candidateIterations < 1)
    fail("the candidate iterations must be at least 1");
  if (o.candidateSamples < 3)
    fail("the candidate samples must be at least 3");
  if (o.threads < 0)
    fail("the number of threads must be 0 (all) or positive");
  if (static_cast<int>(o.mirror) < 0 || static_cast<int>(o.mirror) > 2)
    fail("Mirror must be 0 (off), 1 (on) or 2 (automatic)");
}

/// The checks of requireBoneSurface (empty, non-finite, bad indices, millimetre coordinates and
/// scale) without its edge-topology analysis, which would cost more than the alignment of a
/// 35k-vertex bone; open and non-manifold surfaces are fine here. Returns the largest bounding-box extent.
double requireAlignableSurface(const TriMesh& m, const char* what)
{
  if (m.points.empty() || m.triangles.empty())
  {
    throw InputError(std::string(what) + " is empty (" + std::to_string(m.points.size()) +
      " points, " + std::to_string(m.triangles.size()) +
      " triangles): connect a triangle surface mesh to this input");
  }
  requireTriangleIndices(m, what);
  std::vector<bool> used(m.points.size(), false);
  for (const auto& t : m.triangles)
  {
    for (const int v : t)
    {
      used[static_cast<std::size_t>(v)] = true;
    }
  }
  requireFinitePoints(m.points, what);
  requireMillimetreCoordinates(m.points, what);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    if (used[i])
    {
      lo = lo.cwiseMin(m.points[i]);
      hi = hi.cwiseMax(m.points[i]);
    }
  }
  const double extent = (hi - lo).maxCoeff();
  requireMillimetreExtent(extent, what);
  return extent;
}

/// The vertices of `m` that belong to a triangle.
std::vector<Vec3> surfaceVertices(const TriMesh& m)
{
  std::vector<bool> used(m.points.size(), false);
  for (const auto& t : m.triangles)
    used[static_cast<std::size_t>(t[0])] = used[static_cast<std::size_t>(t[1])] =
      used[static_cast<std::size_t>(t[2])] = true;
  std::vector<Vec3> out;
  out.reserve(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (used[i])
      out.push_back(m.points[i]);
  return out;
}

/// At most `count` points of `p`, evenly spread over its order.
std::vector<Vec3> evenSample(const std::vector<Vec3>& p, int count)
{
  const std::size_t n = p.size();
  const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(count));
  std::vector<Vec3> out;
  out.reserve(m);
  for (std::size_t k = 0; k < m; ++k)
    out.push_back(p[k * n / m]);
  return out;
}

double cbrtAbsDet(const Eigen::Matrix4d& T)
{
  return std::cbrt(std::abs(T.topLeftCorner<3, 3>().determinant()));
}
} // namespace

RigidAlignmentResult alignRigid(
  const TriMesh& moving, const TriMesh& fixed, const RigidAlignmentOptions& opt)
{
  requireOptions(opt);
  RigidAlignmentResult result;
  const double extentMoving = requireAlignableSurface(moving, kMovingName);
  const double extentFixed = requireAlignableSurface(fixed, kFixedName);
  const double ratio =
    std::max(extentMoving, extentFixed) / std::min(extentMoving, extentFixed);
  if (ratio > kMaxUnitsRatio)
  {
    std::ostringstream os;
    os << kMovingName << " is " << extentMoving << " and " << kFixedName << " "
       << extentFixed << " units long in their largest extents, a factor of " << ratio
       << ": that looks like different units (mm, cm or m), not two surfaces of one bone.";
    if (!opt.allowScaling)
    {
      os << " Scale both to millimetres (for example with the Transform filter), or turn "
            "AllowScaling on to estimate the scale";
      throw InputError(os.str());
    }
    os << " AllowScaling is on, so the scale is estimated; check the units";
    result.warnings.push_back(os.str());
  }

  // Principal frames (these also refuse surfaces with only zero-area triangles).
  const PrincipalAxes fm = principalAxes(moving, kMovingName);
  const PrincipalAxes ff = principalAxes(fixed, kFixedName);
  WorkPool pool(threadCount(opt.threads));
  const FixedSurface surface(fixed, opt.exactClosestPoints);
  if (opt.progress)
    opt.progress(0.05);

  // Initial transforms to try.
  const double s0 = opt.allowScaling && fm.variance.sum() > 0
    ? std::sqrt(ff.variance.sum() / fm.variance.sum())
    : 1.0;
  struct Candidate
  {
    Eigen::Matrix4d T;
    Eigen::Vector3i signs;
  };
  std::vector<Candidate> candidates;
  const bool wantProper = opt.mirror != MirrorMode::On;
  const bool wantMirrored = opt.mirror != MirrorMode::Off;
  const bool useLandmarks = !opt.movingLandmarks.empty() || !opt.fixedLandmarks.empty();
  if (useLandmarks)
  {
    result.initialisation = "landmarks";
    for (const bool mirrored : { false, true })
    {
      if ((!mirrored && wantProper) || (mirrored && wantMirrored))
      {
        candidates.push_back({ landmarkTransform(opt.movingLandmarks, opt.fixedLandmarks,
                                 opt.allowScaling, mirrored),
          Eigen::Vector3i::Ones() });
      }
    }
  }
  else if (opt.usePrincipalAxes)
  {
    result.initialisation = "principal axes";
    // Q = Ef D Em^T maps the moving axes onto the fixed ones; det Q = +1 is a rotation,
    // det Q = -1 a rotation composed with the mirror (about the moving centroid).
    for (int code = 0; code < 8; ++code)
    {
      const Eigen::Vector3i s((code & 1) ? -1 : 1, (code & 2) ? -1 : 1, (code & 4) ? -1 : 1);
      const Eigen::Matrix3d Q = ff.axes * s.cast<double>().asDiagonal() * fm.axes.transpose();
      const bool proper = Q.determinant() > 0;
      if ((proper && !wantProper) || (!proper && !wantMirrored))
        continue;
      Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
      T.topLeftCorner<3, 3>() = s0 * Q;
      T.topRightCorner<3, 1>() = ff.centroid - s0 * Q * fm.centroid;
      candidates.push_back({ T, s });
    }
  }
  if (!useLandmarks)
  {
    // The input pose itself (scaled about the Moving centroid, mirrored across the plane
    // x = c_x through it): the only start without principal axes, and one more candidate with
    // them, for meshes that are already roughly aligned (where the principal axes of, say,
    // two differently cut bone segments can be a worse start).
    if (!opt.usePrincipalAxes)
      result.initialisation = "identity";
    Eigen::Matrix4d scaleAbout = Eigen::Matrix4d::Identity();
    scaleAbout.topLeftCorner<3, 3>() *= s0;
    scaleAbout.topRightCorner<3, 1>() = (1.0 - s0) * fm.centroid;
    if (wantProper)
      candidates.push_back({ scaleAbout, Eigen::Vector3i::Zero() });
    if (wantMirrored)
    {
      Eigen::Matrix4d M = Eigen::Matrix4d::Identity(); // x -> 2 c_x - x
      M(0, 0) = -1;
      M(0, 3) = 2 * fm.centroid.x();
      candidates.push_back({ scaleAbout * M, Eigen::Vector3i::Zero() });
    }
  }

  // The vertices that belong to a triangle (isolated points take no part).
  const std::vector<Vec3> source = surfaceVertices(moving);

  // Scaling: ICP on the Moving -> Fixed distances alone is degenerate, because shrinking
  // Moving towards a point of Fixed's surface makes every one of them vanish (s -> 0 is
  // always downhill unless the two shapes match exactly; a different bone collapsed to scale
  // ~0 with RMS ~0). With scaling the objective is therefore symmetric: the mean of the
  // trimmed squared point-to-plane distances Moving -> Fixed plus the mean of those
  // Fixed -> Moving (each Fixed vertex matched with its closest point on the transformed
  // Moving surface). A shrunken Moving leaves most of Fixed far away, so the minimum is the
  // scale at which each surface covers the other; for exact copies it is still exact.
  std::unique_ptr<FixedSurface> movingSurface;
  std::vector<Vec3> fixedVertices;
  if (opt.allowScaling)
  {
    movingSurface = std::make_unique<FixedSurface>(moving, opt.exactClosestPoints);
    fixedVertices = surfaceVertices(fixed);
  }
  const ReverseMatches reverse{ &fixedVertices, movingSurface.get() };
  const ReverseMatches* reversePtr = opt.allowScaling ? &reverse : nullptr;

  // Landmark-weighted ICP: the landmark pairs take part in every step (landmarkWeight > 0).
  LandmarkPairs landmarkPairs;
  if (useLandmarks && opt.landmarkWeight > 0)
    landmarkPairs = { &opt.movingLandmarks, &opt.fixedLandmarks, opt.landmarkWeight };

  // Rank the candidates by the trimmed RMS after a few ICP iterations on a subsample.
  Eigen::Matrix4d start = candidates.front().T;
  if (candidates.size() > 1)
  {
    const std::vector<Vec3> sample = evenSample(source, opt.candidateSamples);
    const std::vector<Vec3> fixedSample = evenSample(fixedVertices, opt.candidateSamples);
    const ReverseMatches reverseSample{ &fixedSample, movingSurface.get() };
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < candidates.size(); ++c)
    {
      IcpRun r;
      try
      {
        r = runIcp(sample, candidates[c].T, surface, opt, opt.candidateIterations, pool, {},
          opt.allowScaling ? &reverseSample : nullptr, &landmarkPairs);
      }
      catch (const AlgorithmError&)
      {
        r.rms = r.symmetricRms = std::numeric_limits<double>::infinity(); // hopeless
      }
      result.candidateRms.push_back(r.rms);
      // With scaling, rank by the symmetric RMS, which a candidate that shrinks Moving onto
      // part of Fixed cannot make small.
      const double score = r.symmetricRms;
      if (score < best)
      {
        best = score;
        start = r.transform;
        result.candidate = static_cast<int>(c);
      }
      if (opt.progress)
        opt.progress(0.05 + 0.25 * static_cast<double>(c + 1) / candidates.size());
    }
    if (result.candidate < 0)
    {
      throw AlgorithmError("RigidAlign: no initial alignment could be refined (every "
                           "candidate's ICP step was undetermined); check that the meshes "
                           "overlap and that TrimFraction is not too small");
    }
  }
  else
  {
    result.candidate = 0;
  }
  if (useLandmarks)
  {
    // The landmark residual of the chosen (unrefined) landmark transform.
    const Eigen::Matrix4d& L = candidates[static_cast<std::size_t>(result.candidate)].T;
    double sum = 0;
    for (std::size_t i = 0; i < opt.movingLandmarks.size(); ++i)
    {
      sum += (apply(L, opt.movingLandmarks[i]) - opt.fixedLandmarks[i]).squaredNorm();
    }
    result.landmarkRms = std::sqrt(sum / static_cast<double>(opt.movingLandmarks.size()));
  }
  if (!opt.usePrincipalAxes || useLandmarks)
  {
    result.candidate = -1;
  }
  else
  {
    result.candidateSigns = candidates[static_cast<std::size_t>(result.candidate)].signs;
  }

  ProgressFn icpProgress;
  if (opt.progress)
  {
    icpProgress = [&](double f) { opt.progress(0.3 + 0.7 * f); };
  }
  const IcpRun run =
    runIcp(source, start, surface, opt, opt.maxIterations, pool, icpProgress, reversePtr,
      &landmarkPairs);
  result.transform = run.transform;
  result.rmsDistance = run.rms;
  result.rmsDistanceAll = run.rmsAll;
  result.iterations = run.iterations;
  result.converged = run.converged;
  result.scale = cbrtAbsDet(run.transform);
  if (useLandmarks)
  {
    double sum = 0;
    for (std::size_t i = 0; i < opt.movingLandmarks.size(); ++i)
      sum += (apply(run.transform, opt.movingLandmarks[i]) - opt.fixedLandmarks[i]).squaredNorm();
    result.finalLandmarkRms = std::sqrt(sum / static_cast<double>(opt.movingLandmarks.size()));
  }
  result.mirrored = run.transform.topLeftCorner<3, 3>().determinant() < 0;
  if (opt.allowScaling && (result.scale < 0.5 * s0 || result.scale > 2 * s0))
  {
    std::ostringstream os;
    os << "RigidAlign: the scale went from " << s0 << " (ratio of the surfaces' sizes) to "
       << result.scale
       << " during ICP; the fit may have shrunk or grown the Moving mesh onto part of Fixed. "
          "Check the result, or align without AllowScaling";
    result.warnings.push_back(os.str());
  }
  if (!run.converged)
  {
    std::ostringstream os;
    os << "RigidAlign: ICP did not converge in " << opt.maxIterations
       << " iterations (last RMS " << run.rms
       << " mm); raise MaximumIterations or Tolerance if the result is not good enough";
    result.warnings.push_back(os.str());
  }
  if (opt.progress)
    opt.progress(1.0);
  return result;
}

} // namespace ligament
