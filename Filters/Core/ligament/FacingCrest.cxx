#include "FacingCrest.h"
#include "TextFormat.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace ligament
{

namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kResampleSpacing = 0.25; // mm along the contour
constexpr double kMaxTurning = 120.0;     // degrees: sharpness counted up to this

double degrees(double radians)
{
  return radians * 180.0 / kPi;
}


/// Unit vectors e1, e2 with e1 x e2 = axis.
void planeBasis(const Vec3& axis, Vec3& e1, Vec3& e2)
{
  e1 = axis.cross(Vec3::UnitX());
  if (e1.norm() < 0.3)
  {
    e1 = axis.cross(Vec3::UnitY());
  }
  e1.normalize();
  e2 = axis.cross(e1);
}

/// Twice the signed area of a closed polygon about `axis` (positive: counter-clockwise).
double signedArea2(const std::vector<Vec3>& p, const Vec3& axis)
{
  double a = 0;
  const Vec3& o = p.front();
  for (std::size_t i = 1; i + 1 < p.size(); ++i)
  {
    a += (p[i] - o).cross(p[i + 1] - o).dot(axis);
  }
  return a;
}

/// The bone's contour in a section: the closed loop of largest area, else the longest open
/// chain (a cut bone), counter-clockwise about the axis. False when there is none.
bool mainContour(const std::vector<SectionContour>& contours, const Vec3& axis, SectionContour& out)
{
  double best = -1;
  bool found = false;
  for (const auto& c : contours)
  {
    if (c.points.size() < 3)
    {
      continue;
    }
    double size = 0;
    if (c.closed)
    {
      size = std::abs(signedArea2(c.points, axis)) + 1e12; // closed loops first
    }
    else
    {
      for (std::size_t i = 0; i + 1 < c.points.size(); ++i)
      {
        size += (c.points[i + 1] - c.points[i]).norm();
      }
    }
    if (size > best)
    {
      best = size;
      out = c;
      found = true;
    }
  }
  if (found && out.closed && signedArea2(out.points, axis) < 0)
  {
    std::reverse(out.points.begin(), out.points.end());
  }
  return found;
}

/// Uniform resampling by arc length (a closed contour wraps around). Returns the perimeter.
double resample(const SectionContour& c, double spacing, std::vector<Vec3>& out)
{
  std::vector<Vec3> p = c.points;
  if (c.closed)
  {
    p.push_back(c.points.front());
  }
  std::vector<double> cum(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i)
  {
    cum[i] = cum[i - 1] + (p[i] - p[i - 1]).norm();
  }
  const double perimeter = cum.back();
  const int n = std::max(12, static_cast<int>(perimeter / spacing));
  out.clear();
  out.reserve(static_cast<std::size_t>(n));
  std::size_t seg = 0;
  for (int i = 0; i < n; ++i)
  {
    const double s = c.closed ? perimeter * i / n : perimeter * i / (n - 1);
    while (seg + 2 < p.size() && cum[seg + 1] < s)
    {
      ++seg;
    }
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back((1 - t) * p[seg] + t * p[seg + 1]);
  }
  return perimeter;
}

/// Area centroid of a closed contour (mean of the points for an open one).
Vec3 contourCentroid(const SectionContour& c, const Vec3& axis)
{
  if (!c.closed)
  {
    Vec3 m = Vec3::Zero();
    for (const auto& p : c.points)
    {
      m += p;
    }
    return m / static_cast<double>(c.points.size());
  }
  const Vec3& o = c.points.front();
  Vec3 sum = Vec3::Zero();
  double area = 0;
  for (std::size_t i = 1; i + 1 < c.points.size(); ++i)
  {
    const double a = 0.5 * (c.points[i] - o).cross(c.points[i + 1] - o).dot(axis);
    sum += a * (o + c.points[i] + c.points[i + 1]) / 3.0;
    area += a;
  }
  if (std::abs(area) < 1e-12)
  {
    return o;
  }
  return sum / area;
}

/// One analysed cross-section of the bone.
struct Section
{
  double height = 0;
  std::vector<Vec3> points; ///< resampled contour
  std::vector<double> turning, cosFacing, psi, score;
  std::vector<int> candidates;
  Vec3 centroid = Vec3::Zero(), partnerCentroid = Vec3::Zero(), facing = Vec3::UnitX();
  bool partnerSection = true;
};

/// Centroid of the partner in the plane at `origin`: its section's, else the mean of its
/// vertices nearest to the plane. `inSection` says which.
Vec3 partnerCentre(const TriMesh& partner, const Vec3& origin, const Vec3& axis, bool& inSection)
{
  SectionContour c;
  if (mainContour(planeSection(partner, origin, axis), axis, c))
  {
    inSection = true;
    return contourCentroid(c, axis);
  }
  inSection = false;
  // The vertices within 5 mm of the plane, else the 20 nearest to it.
  std::vector<std::pair<double, int>> byDistance;
  byDistance.reserve(partner.points.size());
  for (std::size_t i = 0; i < partner.points.size(); ++i)
  {
    byDistance.emplace_back(std::abs((partner.points[i] - origin).dot(axis)), static_cast<int>(i));
  }
  std::sort(byDistance.begin(), byDistance.end());
  Vec3 m = Vec3::Zero();
  int n = 0;
  for (const auto& [d, i] : byDistance)
  {
    if (n >= 20 && d > 5.0)
    {
      break;
    }
    m += partner.points[static_cast<std::size_t>(i)];
    ++n;
  }
  return m / std::max(1, n);
}

/// Analyses the bone's section at `height`; false when the bone has none there.
bool analyseSection(const TriMesh& bone, const TriMesh& partner, const CrestFrame& frame,
  const CrestOptions& opt, double height, Section& s, const std::string& what)
{
  const Vec3& axis = frame.axis;
  const Vec3 origin = frame.distalEnd + height * axis;
  SectionContour contour;
  if (!mainContour(planeSection(bone, origin, axis), axis, contour))
  {
    return false;
  }
  s = Section();
  s.height = height;
  const double perimeter = resample(contour, kResampleSpacing, s.points);
  const int n = static_cast<int>(s.points.size());
  s.centroid = contourCentroid(contour, axis);
  s.partnerCentroid = partnerCentre(partner, origin, axis, s.partnerSection);
  Vec3 f = s.partnerCentroid - s.centroid;
  f -= f.dot(axis) * axis;
  if (!(f.norm() > 1e-6))
  {
    throw InputError("the partner bone's section centroid lies on the length axis of " + what +
      " at " + fixedText(height) + " mm from its distal end, so no side of " + what +
      " faces it: are the two inputs the two different bones of the pair?");
  }
  s.facing = f.normalized();
  Vec3 e1, e2;
  planeBasis(axis, e1, e2);
  const double ds = perimeter / (contour.closed ? n : std::max(1, n - 1));
  const int k = std::max(1, static_cast<int>(std::lround(opt.window / std::max(ds, 1e-9))));
  auto at = [&](int i) -> const Vec3& {
    if (contour.closed)
    {
      return s.points[static_cast<std::size_t>(((i % n) + n) % n)];
    }
    return s.points[static_cast<std::size_t>(std::clamp(i, 0, n - 1))];
  };
  const double cosLimit = std::cos(opt.facingHalfAngle * kPi / 180.0);
  s.turning.resize(static_cast<std::size_t>(n));
  s.cosFacing.resize(static_cast<std::size_t>(n));
  s.psi.resize(static_cast<std::size_t>(n));
  s.score.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    const Vec3 a = at(i) - at(i - k), b = at(i + k) - at(i);
    const std::size_t u = static_cast<std::size_t>(i);
    s.turning[u] = degrees(std::atan2(a.cross(b).dot(axis), a.dot(b)));
    Vec3 m = (at(i + k) - at(i - k)).cross(axis);
    s.cosFacing[u] = m.norm() > 0 ? m.normalized().dot(s.facing) : -1.0;
    const Vec3 r = s.points[u] - s.centroid;
    s.psi[u] = degrees(std::atan2(r.dot(e2), r.dot(e1)));
    // Sharpness counts up to kMaxTurning: a thin fin of a coarse model (turning near 180
    // degrees) is no more of a crest than a sharp border.
    s.score[u] = std::min(s.turning[u], kMaxTurning) + opt.facingWeight * s.cosFacing[u];
    const bool end = !contour.closed && (i < k || i >= n - k); // a cut's edge, not a crest
    if (!end && s.cosFacing[u] >= cosLimit)
    {
      s.candidates.push_back(i);
    }
  }
  if (s.candidates.empty())
  {
    for (int i = 0; i < n; ++i)
    {
      s.candidates.push_back(i);
    }
  }
  return true;
}

CrestPoint pointOf(const Section& s, int i)
{
  const std::size_t u = static_cast<std::size_t>(i);
  CrestPoint c;
  c.height = s.height;
  c.point = s.points[u];
  c.turning = s.turning[u];
  c.facingAngle = degrees(std::acos(std::clamp(s.cosFacing[u], -1.0, 1.0)));
  c.facing = s.facing;
  c.sectionCentroid = s.centroid;
  c.partnerCentroid = s.partnerCentroid;
  c.partnerSection = s.partnerSection;
  return c;
}

double wrapDegrees(double d)
{
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0)
  {
    d += 360.0;
  }
  return d - 180.0;
}

void checkOptions(const CrestOptions& o)
{
  if (!(o.step > 0) || !(o.window > 0) || !(o.facingHalfAngle > 0) || o.facingHalfAngle > 180 ||
    !(o.facingWeight >= 0) || !(o.continuityWeight >= 0) || !std::isfinite(o.step) ||
    !std::isfinite(o.window))
  {
    throw InputError("crest options: the section step and the sharpness window must be "
                     "positive millimetres, the facing half-angle in (0, 180] degrees and the "
                     "weights non-negative");
  }
}
} // namespace

std::vector<SectionContour> planeSection(const TriMesh& mesh, const Vec3& origin, const Vec3& normal)
{
  const std::size_t nv = mesh.points.size();
  std::vector<double> d(nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    d[i] = (mesh.points[i] - origin).dot(normal);
    if (std::abs(d[i]) < 1e-9)
    {
      d[i] = 1e-9; // a vertex on the plane counts as above it
    }
  }
  auto key = [nv](int a, int b) {
    return static_cast<std::uint64_t>(std::min(a, b)) * nv + static_cast<std::uint64_t>(std::max(a, b));
  };
  std::unordered_map<std::uint64_t, Vec3> crossing;
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> links;
  for (const auto& t : mesh.triangles)
  {
    std::uint64_t ends[2];
    int found = 0;
    for (int e = 0; e < 3; ++e)
    {
      const int a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)];
      const double da = d[static_cast<std::size_t>(a)], db = d[static_cast<std::size_t>(b)];
      if ((da > 0) == (db > 0) || found == 2)
      {
        continue;
      }
      const std::uint64_t k = key(a, b);
      if (!crossing.count(k))
      {
        const double s = da / (da - db);
        crossing[k] = mesh.points[static_cast<std::size_t>(a)] +
          s * (mesh.points[static_cast<std::size_t>(b)] - mesh.points[static_cast<std::size_t>(a)]);
      }
      ends[found++] = k;
    }
    if (found == 2)
    {
      links[ends[0]].push_back(ends[1]);
      links[ends[1]].push_back(ends[0]);
    }
  }
  // Deterministic order (the hash map's is not): chains from their ends first, then loops,
  // each started at its smallest crossing key.
  std::vector<std::uint64_t> keys;
  keys.reserve(links.size());
  for (const auto& kv : links)
  {
    keys.push_back(kv.first);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<SectionContour> out;
  std::unordered_map<std::uint64_t, bool> used;
  for (int pass = 0; pass < 2; ++pass)
  {
    for (const std::uint64_t start : keys)
    {
      if (used[start] || (pass == 0 && links.at(start).size() != 1))
      {
        continue;
      }
      SectionContour c;
      std::uint64_t cur = start;
      used[cur] = true;
      c.points.push_back(crossing.at(cur));
      for (;;)
      {
        std::uint64_t step = cur;
        for (const auto n : links.at(cur))
        {
          if (!used[n])
          {
            step = n;
            break;
          }
        }
        if (step == cur)
        {
          break;
        }
        cur = step;
        used[cur] = true;
        c.points.push_back(crossing.at(cur));
      }
      const auto& back = links.at(cur);
      c.closed = pass == 1 && c.points.size() > 2 &&
        std::find(back.begin(), back.end(), start) != back.end();
      out.push_back(std::move(c));
    }
  }
  return out;
}

Crest findFacingCrest(const TriMesh& bone, const TriMesh& partner, const CrestFrame& frame,
  const CrestOptions& opt, const std::string& what)
{
  checkOptions(opt);
  if (!(frame.length > 0) || !frame.axis.allFinite() || std::abs(frame.axis.norm() - 1) > 1e-6)
  {
    throw InputError("crest of " + what + ": the bone length must be positive and the axis a "
                     "unit vector");
  }
  Crest crest;
  crest.frame = frame;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (const auto& p : bone.points)
  {
    const double h = (p - frame.distalEnd).dot(frame.axis);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  const double from = std::max(opt.from * frame.length, lo + 0.5 * opt.step);
  const double to = std::min(opt.to * frame.length, hi - 0.5 * opt.step);
  std::vector<Section> sections;
  const int count = to >= from ? 1 + static_cast<int>(std::floor((to - from) / opt.step + 1e-9)) : 0;
  std::vector<double> heights;
  for (int k = 0; k < count; ++k)
  {
    heights.push_back(from + k * opt.step);
  }
  if (!heights.empty() && to - heights.back() > 0.25 * opt.step)
  {
    heights.push_back(to); // the end of the range itself
  }
  for (const double h : heights)
  {
    Section s;
    if (analyseSection(bone, partner, frame, opt, h, s, what))
    {
      sections.push_back(std::move(s));
    }
  }
  if (sections.empty())
  {
    throw InputError("crest of " + what + ": no cross-section of the bone between " +
      fixedText(from) + " and " + fixedText(to) + " mm from its distal end; is the length axis the bone's?");
  }
  // Viterbi over the sections: best[k][c] = best total score of a curve ending at candidate c
  // of section k.
  const std::size_t K = sections.size();
  std::vector<std::vector<double>> best(K);
  std::vector<std::vector<int>> back(K);
  for (std::size_t k = 0; k < K; ++k)
  {
    const Section& s = sections[k];
    best[k].assign(s.candidates.size(), 0.0);
    back[k].assign(s.candidates.size(), -1);
    for (std::size_t c = 0; c < s.candidates.size(); ++c)
    {
      const std::size_t i = static_cast<std::size_t>(s.candidates[c]);
      double prev = 0;
      if (k > 0)
      {
        const Section& p = sections[k - 1];
        const double dh = std::max(1e-9, s.height - p.height);
        prev = -std::numeric_limits<double>::max();
        for (std::size_t q = 0; q < p.candidates.size(); ++q)
        {
          const double dpsi = wrapDegrees(s.psi[i] - p.psi[static_cast<std::size_t>(p.candidates[q])]);
          const double v = best[k - 1][q] - opt.continuityWeight * dpsi * dpsi / dh;
          if (v > prev)
          {
            prev = v;
            back[k][c] = static_cast<int>(q);
          }
        }
      }
      best[k][c] = prev + s.score[i];
    }
  }
  int c = static_cast<int>(std::max_element(best[K - 1].begin(), best[K - 1].end()) - best[K - 1].begin());
  std::vector<int> path(K);
  for (std::size_t k = K; k-- > 0;)
  {
    path[k] = c;
    c = back[k][static_cast<std::size_t>(c)];
  }
  for (std::size_t k = 0; k < K; ++k)
  {
    crest.points.push_back(
      pointOf(sections[k], sections[k].candidates[static_cast<std::size_t>(path[k])]));
  }
  int without = 0;
  for (const auto& p : crest.points)
  {
    without += p.partnerSection ? 0 : 1;
  }
  if (without > 0)
  {
    crest.warnings.push_back("crest of " + what + ": the partner bone has no cross-section at " +
      std::to_string(without) + " of the " + std::to_string(K) +
      " heights; its vertices nearest to those planes gave the facing direction there");
  }
  return crest;
}

CrestPoint crestPointAt(const TriMesh& bone, const TriMesh& partner, const Crest& crest,
  double height, const CrestOptions& opt, const std::string& what)
{
  checkOptions(opt);
  if (crest.points.empty())
  {
    throw InputError("crest of " + what + ": empty");
  }
  const double first = crest.points.front().height, last = crest.points.back().height;
  if (height < first - opt.step || height > last + opt.step)
  {
    throw InputError("the height " + fixedText(height) + " mm from the distal end of " + what +
      " is outside its crest, found from " + fixedText(first) + " to " + fixedText(last) + " mm");
  }
  Section s;
  if (!analyseSection(bone, partner, crest.frame, opt, height, s, what))
  {
    throw InputError(what + " has no cross-section at " + fixedText(height) +
      " mm from its distal end (along its length axis)");
  }
  // The crest curve at this height, between its neighbouring points.
  Vec3 q = crest.points.front().point;
  if (height >= last)
  {
    q = crest.points.back().point;
  }
  else if (height > first)
  {
    std::size_t k = 1;
    while (k + 1 < crest.points.size() && crest.points[k].height < height)
    {
      ++k;
    }
    const CrestPoint& a = crest.points[k - 1];
    const CrestPoint& b = crest.points[k];
    const double t = std::clamp((height - a.height) / std::max(1e-12, b.height - a.height), 0.0, 1.0);
    q = (1 - t) * a.point + t * b.point;
  }
  int bestIndex = s.candidates.front();
  double bestDistance = std::numeric_limits<double>::max();
  for (const int i : s.candidates)
  {
    const double dist = (s.points[static_cast<std::size_t>(i)] - q).squaredNorm();
    if (dist < bestDistance)
    {
      bestDistance = dist;
      bestIndex = i;
    }
  }
  return pointOf(s, bestIndex);
}

} // namespace ligament
