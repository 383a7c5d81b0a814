#include "FiberField.h"

#include "FEExport.h"
#include "MeshChecks.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ligament
{
namespace
{
std::string num(double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// Weighted sample points of a contact wall: the wall's boundary triangles (all three corners
/// carry the wall's label) sampled by a 6-point rule exact to degree 4 and weighted by area, so
/// that the fit does not depend on how TetGen spread its Steiner points over the wall; the
/// wall's nodes with equal weights when it has no triangles.
struct Samples
{
  std::vector<Vec3> p;
  std::vector<double> w;
};

Samples wallSamples(const TetMesh& mesh, const std::vector<BoundaryFace>& faces,
  const std::vector<int>& labels, int label, const std::vector<Vec3>& nodes)
{
  static const double a = 0.445948490915965, wa = 0.223381589678011;
  static const double b = 0.091576213509771, wb = 0.109951743655322;
  static const double bary[6][3] = { { a, a, 1 - 2 * a }, { a, 1 - 2 * a, a }, { 1 - 2 * a, a, a },
    { b, b, 1 - 2 * b }, { b, 1 - 2 * b, b }, { 1 - 2 * b, b, b } };
  static const double weight[6] = { wa, wa, wa, wb, wb, wb };
  Samples s;
  for (const BoundaryFace& f : faces)
  {
    if (labels[static_cast<std::size_t>(f.nodes[0])] != label ||
      labels[static_cast<std::size_t>(f.nodes[1])] != label ||
      labels[static_cast<std::size_t>(f.nodes[2])] != label)
      continue;
    const Vec3& p0 = mesh.points[static_cast<std::size_t>(f.nodes[0])];
    const Vec3& p1 = mesh.points[static_cast<std::size_t>(f.nodes[1])];
    const Vec3& p2 = mesh.points[static_cast<std::size_t>(f.nodes[2])];
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    if (!(area > 0))
      continue;
    for (int k = 0; k < 6; ++k)
    {
      s.p.push_back(bary[k][0] * p0 + bary[k][1] * p1 + bary[k][2] * p2);
      s.w.push_back(weight[k] * area);
    }
  }
  if (s.p.empty())
  {
    s.p = nodes;
    s.w.assign(nodes.size(), 1.0);
  }
  return s;
}

/// Least-squares centre line of a contact wall (see FiberField.h): the main axis and the
/// quadratic from the weighted samples, the parameter range from the wall's nodes.
ContactCurve fitCurve(const Samples& smp, const std::vector<Vec3>& nodes)
{
  ContactCurve cv;
  double W = 0;
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < smp.p.size(); ++i)
  {
    c += smp.w[i] * smp.p[i];
    W += smp.w[i];
  }
  c /= W;
  cv.origin = c;
  cv.c[0] = c;
  if (nodes.size() < 2)
    return cv;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < smp.p.size(); ++i)
    cov += smp.w[i] * (smp.p[i] - c) * (smp.p[i] - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Vec3 axis = es.eigenvectors().col(2).normalized();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, extent = 0;
  for (const Vec3& p : nodes)
  {
    const double s = (p - c).dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    extent = std::max(extent, (p - c).norm());
  }
  if (!(hi - lo > 1e-9 * std::max(extent, 1e-300)))
    return cv; // a point-like wall: constant curve
  cv.axis = axis;
  cv.sMin = lo;
  cv.sMax = hi;
  // Degree: quadratic when the samples have at least 3 distinct parameters, else linear.
  std::vector<double> t(smp.p.size());
  for (std::size_t i = 0; i < smp.p.size(); ++i)
    t[i] = ((smp.p[i] - c).dot(axis) - cv.sMin) / (cv.sMax - cv.sMin);
  std::vector<double> sorted = t;
  std::sort(sorted.begin(), sorted.end());
  int distinct = 1;
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] - sorted[i - 1] > 1e-6)
      ++distinct;
  const int degree = distinct >= 3 ? 2 : 1;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(smp.p.size()), degree + 1);
  Eigen::MatrixXd B(static_cast<Eigen::Index>(smp.p.size()), 3);
  for (std::size_t i = 0; i < smp.p.size(); ++i)
  {
    const auto r = static_cast<Eigen::Index>(i);
    const double sw = std::sqrt(smp.w[i]);
    A(r, 0) = sw;
    A(r, 1) = sw * t[i];
    if (degree == 2)
      A(r, 2) = sw * t[i] * t[i];
    B.row(r) = sw * smp.p[i].transpose();
  }
  const Eigen::MatrixXd X = A.colPivHouseholderQr().solve(B);
  for (int k = 0; k <= degree; ++k)
    cv.c[static_cast<std::size_t>(k)] = X.row(k).transpose();
  return cv;
}

/// C(1 - t) in the monomial basis, and the parameter reversed.
ContactCurve reversed(const ContactCurve& in)
{
  ContactCurve out = in;
  out.c[0] = in.c[0] + in.c[1] + in.c[2];
  out.c[1] = -in.c[1] - 2.0 * in.c[2];
  out.c[2] = in.c[2];
  out.reversed = !in.reversed;
  return out;
}

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b)
{
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double s = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + s * d - p).norm();
}
} // namespace

double ContactCurve::parameter(const Vec3& p) const
{
  if (!(sMax > sMin))
    return 0.5;
  const double t = std::clamp(((p - origin).dot(axis) - sMin) / (sMax - sMin), 0.0, 1.0);
  return reversed ? 1.0 - t : t;
}

FiberField fiberField(const TetMesh& mesh, const std::vector<int>& labels,
  const std::string& what, const ProgressFn& progress)
{
  if (mesh.points.empty() || mesh.tets.empty())
    throw InputError(what + ": the mesh is empty; connect the output of Tetrahedralize Ligament");
  requireFinitePoints(mesh.points, what);
  if (labels.size() != mesh.points.size())
    throw InputError(what + ": the fibre direction needs one contact label per node (point "
      "array BoneContact: 1 bone A, 2 bone B), but there are " + std::to_string(labels.size()) +
      " labels for " + std::to_string(mesh.points.size()) + " nodes; tetrahedralize the "
      "ExtrudeLigament solid of a LigamentSheet, or export the mesh only");
  std::vector<Vec3> pa, pb;
  for (std::size_t i = 0; i < labels.size(); ++i)
  {
    if (labels[i] == 1)
      pa.push_back(mesh.points[i]);
    else if (labels[i] == 2)
      pb.push_back(mesh.points[i]);
  }
  if (pa.empty() || pb.empty())
    throw InputError(what + ": no nodes in contact with bone " +
      std::string(pa.empty() && pb.empty() ? "A or bone B" : pa.empty() ? "A" : "B") +
      " (point array BoneContact = " + (pa.empty() && pb.empty() ? "1 or 2" : pa.empty() ? "1" : "2") +
      "; " + std::to_string(pa.size()) + " nodes on bone A, " + std::to_string(pb.size()) +
      " on bone B): a complete FE model needs both contact node sets for its boundary "
      "conditions and the fibre direction from bone A to bone B; mesh a LigamentSheet "
      "solid (its contact walls carry the labels) or export the mesh only");

  FiberField f;
  f.nodesA = pa.size();
  f.nodesB = pb.size();
  const std::vector<BoundaryFace> faces = boundaryFaces(mesh);
  f.lineA = fitCurve(wallSamples(mesh, faces, labels, 1, pa), pa);
  ContactCurve lb = fitCurve(wallSamples(mesh, faces, labels, 2, pb), pb);
  // Pair the lines end to end: the orientation of B with the smaller summed squared ruling.
  {
    const ContactCurve flipped = reversed(lb);
    double same = 0, flip = 0;
    for (int k = 0; k <= 20; ++k)
    {
      const double t = k / 20.0;
      same += (lb.at(t) - f.lineA.at(t)).squaredNorm();
      flip += (flipped.at(t) - f.lineA.at(t)).squaredNorm();
    }
    if (flip < same)
      lb = flipped;
  }
  f.lineB = lb;

  Vec3 lo = mesh.points[0], hi = mesh.points[0];
  for (const Vec3& p : mesh.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  f.minLength = std::numeric_limits<double>::infinity();
  double sum = 0;
  constexpr int kSamples = 64;
  for (int k = 0; k <= kSamples; ++k)
  {
    const double l = (f.lineB.at(k / double(kSamples)) - f.lineA.at(k / double(kSamples))).norm();
    f.minLength = std::min(f.minLength, l);
    f.maxLength = std::max(f.maxLength, l);
    sum += l;
  }
  f.meanLength = sum / (kSamples + 1);
  if (!(f.minLength > 1e-2 * diag) || !(diag > 0))
    throw InputError(what + ": the bone-A and bone-B contact lines (nearly) coincide (shortest "
      "fibre " + num(f.minLength) + " mm, under 1 % of the mesh's " + num(diag) + " mm): the fibre "
      "direction from bone A to bone B cannot be defined; check the BoneContact labels (1 on "
      "the bone-A wall, 2 on the bone-B wall) or export the mesh only");

  // Per tetrahedron: the ruling through (closest to) its centroid.
  const std::size_t nt = mesh.tets.size();
  f.direction.resize(nt);
  f.ruling.resize(nt);
  f.distance.resize(nt);
  auto dist = [&](const Vec3& c, double t) {
    return segmentDistance(c, f.lineA.at(t), f.lineB.at(t));
  };
  constexpr int kGrid = 32;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  for (std::size_t e = 0; e < nt; ++e)
  {
    const auto& tet = mesh.tets[e];
    Vec3 c = Vec3::Zero();
    for (int v : tet)
    {
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
        throw InputError(what + ": tetrahedron " + std::to_string(e) + " references node " +
          std::to_string(v) + " outside the mesh; the mesh is corrupt");
      c += mesh.points[static_cast<std::size_t>(v)];
    }
    c /= 4.0;
    int best = 0;
    double bestD = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kGrid; ++k)
    {
      const double d = dist(c, k / double(kGrid));
      if (d < bestD)
      {
        bestD = d;
        best = k;
      }
    }
    double a = std::max(0, best - 1) / double(kGrid), b = std::min(kGrid, best + 1) / double(kGrid);
    double x1 = b - golden * (b - a), x2 = a + golden * (b - a);
    double f1 = dist(c, x1), f2 = dist(c, x2);
    for (int it = 0; it < 40 && b - a > 1e-10; ++it)
    {
      if (f1 < f2)
      {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - golden * (b - a);
        f1 = dist(c, x1);
      }
      else
      {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + golden * (b - a);
        f2 = dist(c, x2);
      }
    }
    double t = 0.5 * (a + b);
    double dt = dist(c, t);
    if (bestD < dt) // the grid point was better (an end of the range)
    {
      t = best / double(kGrid);
      dt = bestD;
    }
    const Vec3 d = f.lineB.at(t) - f.lineA.at(t);
    f.direction[e] = d / d.norm();
    f.ruling[e] = t;
    f.distance[e] = dt;
    if (progress && (e % 4096) == 0)
      progress(0.9 * static_cast<double>(e) / static_cast<double>(nt));
  }
  f.nodeRuling.assign(mesh.points.size(), Vec3::Zero());
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == 2)
    {
      const double t = f.lineB.parameter(mesh.points[i]);
      f.nodeRuling[i] = f.lineB.at(t) - f.lineA.at(t);
    }
  if (progress)
    progress(1.0);
  return f;
}

} // namespace ligament
