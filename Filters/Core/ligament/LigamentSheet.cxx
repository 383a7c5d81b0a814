#include "LigamentSheet.h"

#include "BoneAxis.h"
#include "FacingCrest.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace ligament
{

// ---------------------------------------------------------------------------------------
// Bone
Bone::Bone(TriMesh mesh, std::string name)
  : mesh_(std::move(mesh))
  , name_(std::move(name))
{
  const SurfaceReport r = requireBoneSurface(mesh_, name_, &warnings_);
  closed_ = r.closed();
  surface_ = std::make_unique<SurfaceIndex>(mesh_);
  vertices_ = std::make_unique<PointIndex>(mesh_.points);
  axis_ = boneMainAxis(mesh_).axis;
}

Bone::~Bone() = default;

void Bone::setMainAxis(const Vec3& axis)
{
  if (axis.allFinite() && axis.norm() > 0)
  {
    axis_ = axis.normalized();
  }
}

bool Bone::contains(const Vec3& p, double tolerance) const
{
  const SurfaceIndex::Hit hit = surface_->closest(p);
  if (hit.distance <= tolerance)
  {
    return false;
  }
  if (closed_)
  {
    // Ray parity, voted over three generic directions (robust to rays through edges).
    static const Vec3 dirs[3] = { Vec3(0.5773, 0.5774, 0.5775).normalized(),
      Vec3(-0.6123, 0.2211, 0.7591).normalized(), Vec3(0.1302, -0.9411, 0.3121).normalized() };
    int inside = 0;
    for (const Vec3& d : dirs)
    {
      inside += surface_->rayCrossings(p, d) % 2;
    }
    return inside >= 2;
  }
  const auto& t = mesh_.triangles[static_cast<std::size_t>(hit.triangle)];
  const Vec3 n =
    (mesh_.points[t[1]] - mesh_.points[t[0]]).cross(mesh_.points[t[2]] - mesh_.points[t[0]]);
  return (p - hit.point).dot(n) < 0;
}

// ---------------------------------------------------------------------------------------
SheetCorners cornersFromMidPoints(const Vec3& midA, double widthA, const Vec3& axisA,
  const Vec3& midB, double widthB, const Vec3& axisB)
{
  for (double w : { widthA, widthB })
  {
    if (!(w > 0) || !std::isfinite(w))
    {
      std::ostringstream os;
      os << "LigamentSheet: the ligament width must be a positive number of millimetres (got "
         << w << "); set BoneAWidth and BoneBWidth (for example 9.7 mm for the IOM central band)";
      throw InputError(os.str());
    }
  }
  if (!midA.allFinite() || !midB.allFinite())
  {
    throw InputError("LigamentSheet: a mid-point landmark has a NaN or Inf coordinate");
  }
  if (!(axisA.norm() > 0) || !(axisB.norm() > 0) || !axisA.allFinite() || !axisB.allFinite())
  {
    throw InputError("LigamentSheet: a bone axis is zero or not finite; give a direction "
                     "(three numbers, not all zero) or let the filter compute it");
  }
  const Vec3 ua = axisA.normalized();
  Vec3 ub = axisB.normalized();
  if (ua.dot(ub) < 0)
  {
    ub = -ub; // the same end of the ligament on both bones
  }
  SheetCorners c;
  c.a1 = midA + 0.5 * widthA * ua;
  c.a2 = midA - 0.5 * widthA * ua;
  c.b1 = midB + 0.5 * widthB * ub;
  c.b2 = midB - 0.5 * widthB * ub;
  return c;
}

SheetCorners cornersFromMidPoints(const Vec3& midA, double widthA, const Vec3& axisA,
  const Vec3& midB, double widthB, const Vec3& axisB, const Bone& boneA, const Bone& boneB)
{
  SheetCorners c = cornersFromMidPoints(midA, widthA, axisA, midB, widthB, axisB);
  // Per bone: the half-length s of the segment mid +/- s u whose projected ends are `width`
  // apart (bisection; the projected distance grows with s).
  auto fit = [](const Bone& bone, const Vec3& mid, const Vec3& u, double width, Vec3& e1, Vec3& e2) {
    auto gap = [&](double s) {
      return (bone.surface().closest(mid + s * u).point - bone.surface().closest(mid - s * u).point).norm();
    };
    double lo = 0.0, hi = 0.5 * width;
    for (int k = 0; k < 8 && gap(hi) < width; ++k)
    {
      lo = hi;
      hi *= 1.5;
    }
    if (gap(hi) < width)
    {
      return; // the bone ends: keep the plain corners
    }
    for (int k = 0; k < 40; ++k)
    {
      const double m = 0.5 * (lo + hi);
      (gap(m) < width ? lo : hi) = m;
    }
    e1 = mid + hi * u;
    e2 = mid - hi * u;
  };
  const Vec3 ua = (c.a1 - c.a2).normalized(), ub = (c.b1 - c.b2).normalized();
  fit(boneA, midA, ua, widthA, c.a1, c.a2);
  fit(boneB, midB, ub, widthB, c.b1, c.b2);
  return c;
}

namespace
{

/// mm: sheet points deeper than this inside a bone make the sheet refused (it passes through).
/// (0.04: a margin below the 0.05 mm that the tests check with VTK's own signed distance.)
constexpr double kInsideTolerance = 0.04;
/// mm: contact points on the two bones closer than this: the bones touch there (a joint, such
/// as the distal radioulnar joint; the IOM's fibres are 8 mm and longer on the real pairs).
constexpr double kTouchingGap = 2.0;
/// mm: neighbouring fibres of a sheet at least this far apart (across the fibres).
constexpr double kMinFibreSpacing = 0.5;

struct ContactLine
{
  std::vector<Vec3> projected; ///< samples projected onto the bone surface
  std::vector<int> vertexIds;  ///< snapped bone vertex per sample, or -1 without snapping
  std::vector<Vec3> contact;   ///< the contact positions: snapped vertices or projections
};

/// Steps 2-3 for one bone: sample the segment from `from` to `to`, project every sample onto
/// the bone, and (with `snap`) snap it to the nearest bone vertex.
ContactLine sampleContactLine(
  const Bone& bone, const Vec3& from, const Vec3& to, int samples, bool snap)
{
  ContactLine line;
  for (int i = 0; i < samples; ++i)
  {
    const double s = static_cast<double>(i) / (samples - 1);
    const Vec3 onBone = bone.surface().closest((1 - s) * from + s * to).point;
    line.projected.push_back(onBone);
    if (snap)
    {
      const int id = bone.vertices().nearest(onBone).first;
      line.vertexIds.push_back(id);
      line.contact.push_back(bone.mesh().points[static_cast<std::size_t>(id)]);
    }
    else
    {
      line.vertexIds.push_back(-1);
      line.contact.push_back(onBone);
    }
  }
  return line;
}

/// True when every snapped sample has a bone vertex of its own.
bool distinctVertices(const ContactLine& line)
{
  std::set<int> seen;
  for (const int id : line.vertexIds)
  {
    if (id >= 0 && !seen.insert(id).second)
    {
      return false;
    }
  }
  return true;
}

void requireNearBone(const Bone& bone, const Vec3& p, const std::string& label, double limit)
{
  if (!p.allFinite())
  {
    throw InputError("LigamentSheet: landmark " + label + " has a NaN or Inf coordinate");
  }
  const double d = bone.surface().closest(p).distance;
  if (d > limit)
  {
    std::ostringstream os;
    os << "LigamentSheet: landmark " << label << " is " << d << " mm from " << bone.name()
       << " (the limit is " << limit << " mm, MaxLandmarkDistance). Check that it belongs to "
       << "this bone, that both are in millimetres, and that they are in the same frame";
    throw InputError(os.str());
  }
}

/// How deep (mm) the segment a-b goes inside `bone` (0 when it stays outside; points every
/// 0.2 mm; closed bones: ray parity, open ones: the side of the closest triangle).
double fibreDepth(const Bone& bone, const Vec3& a, const Vec3& b)
{
  const double len = (b - a).norm();
  const int steps = std::max(2, static_cast<int>(std::ceil(len / 0.2)));
  double depth = 0;
  for (int k = 1; k < steps; ++k)
  {
    const Vec3 p = a + (static_cast<double>(k) / steps) * (b - a);
    if (bone.contains(p, kInsideTolerance))
    {
      depth = std::max(depth, bone.surface().closest(p).distance);
    }
  }
  return depth;
}

/// The bone's cross-section through a contact point (normal to the bone's main axis),
/// oriented counter-clockwise about the axis, walked by arc length from the point.
struct ContourWalk
{
  std::vector<Vec3> points;
  bool closed = false;
  std::vector<double> cum; ///< arc length at each point (and at the closing point)
  double at = 0;           ///< arc length of the contact point
  bool valid = false;

  ContourWalk(const Bone& bone, const Vec3& contact)
  {
    const Vec3& axis = bone.mainAxis();
    double bestDistance = 0.05;
    for (auto c : planeSection(bone.mesh(), contact, axis))
    {
      if (c.points.size() < 2)
      {
        continue;
      }
      if (c.closed)
      {
        double area = 0;
        for (std::size_t i = 1; i + 1 < c.points.size(); ++i)
        {
          area += (c.points[i] - c.points[0]).cross(c.points[i + 1] - c.points[0]).dot(axis);
        }
        if (area < 0)
        {
          std::reverse(c.points.begin(), c.points.end());
        }
      }
      const std::size_t n = c.points.size();
      std::vector<double> arc{ 0.0 };
      double where = -1;
      for (std::size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i)
      {
        const Vec3& p = c.points[i];
        const Vec3& q = c.points[(i + 1) % n];
        const double len = (q - p).norm();
        const double t = len > 0 ? std::clamp((contact - p).dot(q - p) / (len * len), 0.0, 1.0) : 0.0;
        const double d = (p + t * (q - p) - contact).norm();
        if (d < bestDistance)
        {
          bestDistance = d;
          where = arc.back() + t * len;
        }
        arc.push_back(arc.back() + len);
      }
      if (where >= 0)
      {
        points = c.points;
        closed = c.closed;
        cum = arc;
        at = where;
        valid = true;
      }
    }
  }

  /// The point `shift` mm of arc from the contact (counter-clockwise positive).
  bool pointAt(double shift, Vec3& out) const
  {
    if (!valid)
    {
      return false;
    }
    const double perimeter = cum.back();
    double s = at + shift;
    if (closed)
    {
      s = std::fmod(s, perimeter);
      if (s < 0)
      {
        s += perimeter;
      }
    }
    else if (s < 0 || s > perimeter)
    {
      return false;
    }
    std::size_t i = static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());
    i = std::clamp<std::size_t>(i, 1, cum.size() - 1) - 1;
    const double len = cum[i + 1] - cum[i];
    const double t = len > 0 ? (s - cum[i]) / len : 0.0;
    out = (1 - t) * points[i] + t * points[(i + 1) % points.size()];
    return true;
  }
};

constexpr double kShiftStep = 0.1; // mm of arc between the tried contact positions

/// The smallest signed arc shift (a multiple of kShiftStep, |shift| <= maxShift; `sign` 0:
/// either way, +1 or -1: that way only) of the contact round its section on `bone` after
/// which the fibre to `other` stays outside that bone; NaN when there is none.
double clearingShift(const ContourWalk& walk, const Bone& bone, const Vec3& other,
  double maxShift, int sign)
{
  for (double shift = kShiftStep; shift <= maxShift + 1e-9; shift += kShiftStep)
  {
    for (const double dir : { 1.0, -1.0 })
    {
      if (sign != 0 && dir != sign)
      {
        continue;
      }
      Vec3 q;
      if (walk.pointAt(dir * shift, q) && fibreDepth(bone, q, other) <= kInsideTolerance)
      {
        return dir * shift;
      }
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

} // namespace

namespace
{
/// The sheet folds over itself (fewer samples along the bones may cure it).
struct SheetFolds : InputError
{
  using InputError::InputError;
};

/// Steps 2-5 with `nColumns` samples along the bones (the checks of buildLigamentSheet done).
LigamentSheetResult buildSheetOnce(const Bone& boneA, const Bone& boneB, const SheetCorners& c,
  const SheetOptions& opt, int nColumns)
{
  const int nI = nColumns;
  const int nJ = opt.interBoneSamples;
  LigamentSheetResult res;
  res.warnings = boneA.warnings();
  res.warnings.insert(res.warnings.end(), boneB.warnings().begin(), boneB.warnings().end());

  // Steps 2-3: contact lines on both bones.
  const bool snap = opt.contactMode == ContactMode::Snap;
  int columns = nColumns;
  ContactLine la, lb;
  if (snap)
  {
    // Where a bone is coarser than the sampling, neighbouring samples would snap to the same
    // bone vertex (zero-area or sliver triangles, which TetGen turns into thousands of bad
    // tetrahedra): use fewer samples along the bones until each has a vertex of its own.
    for (;; --columns)
    {
      la = sampleContactLine(boneA, c.a1, c.a2, columns, true);
      lb = sampleContactLine(boneB, c.b1, c.b2, columns, true);
      const bool okA = distinctVertices(la), okB = distinctVertices(lb);
      if (okA && okB)
      {
        break;
      }
      if (columns == 2)
      {
        const Bone& bone = okA ? boneB : boneA;
        const double width = okA ? (c.b2 - c.b1).norm() : (c.a2 - c.a1).norm();
        std::ostringstream os;
        os << "LigamentSheet: both ends of ligament " << opt.name << " snap to the same vertex of "
           << bone.name() << ": the bone mesh is far coarser than the attachment (" << width
           << " mm). Refine the bone mesh (for example Loop Subdivision or PrepareBone to about "
           << "3,000 vertices) or insert the contact points into the bone (ContactVertices "
           << "Insert, the default)";
        throw InputError(os.str());
      }
    }
    if (columns < nI)
    {
      res.warnings.push_back("LigamentSheet: " + opt.name + " uses " + std::to_string(columns) +
        " intra-bone samples instead of " + std::to_string(nI) +
        ": the bone mesh is coarser than the sampling, and with more samples some would snap "
        "to the same bone vertex");
    }
  }
  else
  {
    la = sampleContactLine(boneA, c.a1, c.a2, columns, false);
    lb = sampleContactLine(boneB, c.b1, c.b2, columns, false);
    // A fibre (the line between matching contact points) that would enter a bone (it reaches
    // a crest at a grazing angle, or passes over a bulge of the bone) attaches a little round
    // the bone instead. The whole contact line on that bone moves round the bone's
    // cross-sections at the same heights (so the attachment keeps its extent along the bone)
    // by the arc the worst fibre needs, so that the line stays smooth; a fibre that then still
    // enters moves on by itself (the same way).
    for (int round = 0; round < 3; ++round)
    {
      bool changed = false;
      for (const bool onB : { false, true })
      {
        const Bone& bone = onB ? boneB : boneA;
        ContactLine& line = onB ? lb : la;
        const ContactLine& opposite = onB ? la : lb;
        auto enters = [&](int i) {
          return (lb.contact[i] - la.contact[i]).norm() >= kTouchingGap &&
            fibreDepth(bone, la.contact[i], lb.contact[i]) > kInsideTolerance;
        };
        auto refuse = [&](int i) {
          std::ostringstream os;
          os << "LigamentSheet: the ligament " << opt.name << " would pass through " << bone.name()
             << " (its fibre number " << i << " enters " << bone.name() << " by "
             << fibreDepth(bone, la.contact[i], lb.contact[i]) << " mm, and no point within "
             << "MaxContactShift " << opt.maxContactShift << " mm round the bone at that height "
             << "clears it). The landmarks " << opt.cornerLabels[0] << ", " << opt.cornerLabels[1]
             << ", " << opt.cornerLabels[2] << ", " << opt.cornerLabels[3] << " should lie on the "
             << "borders of the bones that face each other";
          throw InputError(os.str());
        };
        std::vector<ContourWalk> walks;
        for (int i = 0; i < columns; ++i)
        {
          walks.emplace_back(bone, line.contact[i]);
        }
        double worst = 0;
        for (int i = 0; i < columns; ++i)
        {
          if (enters(i))
          {
            const double shift = clearingShift(walks[static_cast<std::size_t>(i)], bone,
              opposite.contact[i], opt.maxContactShift, 0);
            if (std::isnan(shift))
            {
              refuse(i);
            }
            if (std::abs(shift) > std::abs(worst))
            {
              worst = shift;
            }
          }
        }
        if (worst == 0)
        {
          continue;
        }
        changed = true;
        std::vector<Vec3> moved = line.contact;
        for (int i = 0; i < columns; ++i)
        {
          walks[static_cast<std::size_t>(i)].pointAt(worst, moved[static_cast<std::size_t>(i)]);
        }
        for (int i = 0; i < columns; ++i)
        {
          line.contact[i] = moved[static_cast<std::size_t>(i)];
        }
        for (int i = 0; i < columns; ++i)
        {
          if (enters(i))
          {
            const ContourWalk walk(bone, line.contact[i]);
            const double more =
              clearingShift(walk, bone, opposite.contact[i], opt.maxContactShift, 0);
            if (std::isnan(more) || !walk.pointAt(more, line.contact[i]))
            {
              refuse(i);
            }
          }
        }
      }
      if (!changed)
      {
        break;
      }
    }
    for (int i = 0; i < columns; ++i)
    {
      for (const bool onB : { true, false })
      {
        ContactLine& line = onB ? lb : la;
        res.maxContactShift =
          std::max(res.maxContactShift, (line.contact[i] - line.projected[i]).norm());
      }
    }
    la.projected = la.contact; // the interior rows start at the contact points
    lb.projected = lb.contact;
  }
  res.intraBoneSamples = columns;

  // The free (inter-bone) segments must not run through either bone: landmarks on the far
  // side of a bone, bones in different frames, or bones that touch where the ligament should
  // run show up here. Checked by depth: points of each segment (every 0.2 mm) inside a bone
  // by more than kInsideTolerance (a segment that leaves its bone at a grazing angle over a
  // faceted surface is not refused for touching it).
  for (int i = 0; i < columns; ++i)
  {
    const double len = (lb.contact[i] - la.contact[i]).norm();
    if (len < kTouchingGap)
    {
      std::ostringstream os;
      os << "LigamentSheet: the bones touch where the ligament " << opt.name << " should run: "
         << "its contact points on " << boneA.name() << " and " << boneB.name() << " (number "
         << i << ") are " << len << " mm apart. The landmarks " << opt.cornerLabels[0] << ", "
         << opt.cornerLabels[1] << ", " << opt.cornerLabels[2] << ", " << opt.cornerLabels[3]
         << " lie where the bones meet (for example the distal radioulnar joint): place the "
         << "ligament where the bones are apart";
      throw InputError(os.str());
    }
    for (const Bone* bone : { &boneA, &boneB })
    {
      const double depth = fibreDepth(*bone, la.contact[i], lb.contact[i]);
      if (depth > kInsideTolerance)
      {
        std::ostringstream os;
        os << "LigamentSheet: the ligament " << opt.name << " would pass through "
           << bone->name() << " (between its contact points number " << i << ", " << depth
           << " mm deep). The landmarks " << opt.cornerLabels[0] << ", " << opt.cornerLabels[1]
           << ", " << opt.cornerLabels[2] << ", " << opt.cornerLabels[3]
           << " should lie on the borders of the bones that face each other";
        throw InputError(os.str());
      }
    }
  }

  // Insert mode: the contact points become vertices of locally refined bones.
  if (opt.contactMode == ContactMode::Insert)
  {
    for (const bool onB : { false, true })
    {
      const Bone& bone = onB ? boneB : boneA;
      ContactLine& line = onB ? lb : la;
      RefinedSurface& refined = onB ? res.refinedB : res.refinedA;
      refined = insertSurfacePoints(bone.mesh(), bone.surface(), line.contact, opt.insertTolerance);
      for (int i = 0; i < columns; ++i)
      {
        const int id = refined.vertexIds[static_cast<std::size_t>(i)];
        if (i > 0 && id == line.vertexIds[static_cast<std::size_t>(i - 1)])
        {
          std::ostringstream os;
          os << "LigamentSheet: the contact points of " << opt.name << " on " << bone.name()
             << " are closer than " << opt.insertTolerance << " mm to each other: the "
             << "attachment is too narrow for " << columns << " samples; lower IntraBoneSamples "
             << "or widen the attachment";
          throw InputError(os.str());
        }
        line.vertexIds[static_cast<std::size_t>(i)] = id;
        line.contact[static_cast<std::size_t>(i)] = refined.mesh.points[static_cast<std::size_t>(id)];
        line.projected[static_cast<std::size_t>(i)] = line.contact[static_cast<std::size_t>(i)];
      }
    }
  }

  // Step 4: sheet vertices. Grid node (i, j), row j = 0 on bone A and j = nJ - 1 on bone B;
  // interior rows interpolated between the contact lines. Consecutive bone-row
  // samples that snapped to the same bone vertex share one sheet vertex.
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  SM sm;
  std::vector<SM::Vertex_index> node(static_cast<std::size_t>(columns * nJ));
  auto addVertex = [&](const Vec3& p, int contact, int boneVertex) {
    res.boneContact.push_back(contact);
    res.boneVertexId.push_back(boneVertex);
    return sm.add_vertex(K::Point_3(p.x(), p.y(), p.z()));
  };
  for (int j = 0; j < nJ; ++j)
  {
    const double v = static_cast<double>(j) / (nJ - 1);
    for (int i = 0; i < columns; ++i)
    {
      const std::size_t k = static_cast<std::size_t>(j * columns + i);
      const ContactLine* line = j == 0 ? &la : (j == nJ - 1 ? &lb : nullptr);
      if (line)
      {
        node[k] = addVertex(line->contact[i], j == 0 ? 1 : 2, line->vertexIds[i]);
        continue;
      }
      // Linear between the projected lines, plus the snapping offsets of both contact points
      // fading out quadratically, so that the rows next to a bone follow its snapped
      // vertices (no skewed triangles there) and the middle stays smooth.
      const Vec3 p = (1 - v) * la.projected[i] + v * lb.projected[i] +
        (1 - v) * (1 - v) * (la.contact[i] - la.projected[i]) +
        v * v * (lb.contact[i] - lb.projected[i]);
      for (const Bone* bone : { &boneA, &boneB })
      {
        if (bone->contains(p, kInsideTolerance))
        {
          throw InputError("LigamentSheet: an interior vertex of ligament " + opt.name +
            " lies inside " + bone->name() +
            "; the landmarks should lie on the borders of the bones that face each other");
        }
      }
      node[k] = addVertex(p, 0, -1);
    }
  }
  // Step 5: quads (consistently oriented by construction; a quad with a merged bone-row edge
  // is a triangle) triangulated by CGAL along the shorter diagonal.
  for (int j = 0; j + 1 < nJ; ++j)
  {
    for (int i = 0; i + 1 < columns; ++i)
    {
      std::vector<SM::Vertex_index> face;
      for (const std::size_t k : { static_cast<std::size_t>(j * columns + i),
             static_cast<std::size_t>(j * columns + i + 1), static_cast<std::size_t>((j + 1) * columns + i + 1),
             static_cast<std::size_t>((j + 1) * columns + i) })
      {
        if (face.empty() || (node[k] != face.back() && node[k] != face.front()))
        {
          face.push_back(node[k]);
        }
      }
      if (face.size() < 3)
      {
        continue; // both bone sides merged in a two-row sheet: nothing to span
      }
      if (sm.add_face(face) == SM::null_face())
      {
        throw AlgorithmError("LigamentSheet: could not build the sheet's halfedge structure");
      }
    }
  }
  CGAL::Polygon_mesh_processing::triangulate_faces(sm);

  res.sheet.points.reserve(sm.number_of_vertices());
  for (const auto v : sm.vertices())
  {
    const auto& p = sm.point(v);
    res.sheet.points.emplace_back(p.x(), p.y(), p.z());
  }
  // A fold: a triangle turned against its cell's expected normal, the overall direction of
  // the contact lines x the cell's fibre direction (a sheet may twist from fibre to fibre,
  // but its contact lines must not zig-zag back).
  const Vec3 along = (la.contact.back() - la.contact.front()) + (lb.contact.back() - lb.contact.front());
  for (const auto f : sm.faces())
  {
    std::array<int, 3> tri{};
    int n = 0;
    int column = columns;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
    {
      tri[static_cast<std::size_t>(n++)] = static_cast<int>(v.idx());
      column = std::min(column, static_cast<int>(v.idx()) % columns); // nodes are row-major
    }
    column = std::min(column, columns - 2);
    const Vec3 fibre = (lb.contact[column] - la.contact[column]) +
      (lb.contact[column + 1] - la.contact[column + 1]);
    const Vec3 expected = along.cross(fibre);
    const Vec3 e = (res.sheet.points[tri[1]] - res.sheet.points[tri[0]])
                     .cross(res.sheet.points[tri[2]] - res.sheet.points[tri[0]]);
    if (!(e.norm() > 1e-12) || e.dot(expected) <= 0)
    {
      throw SheetFolds("LigamentSheet: the sheet of " + opt.name +
        " folds over itself (its contact line on a bone zig-zags) even with " +
        std::to_string(columns) + " intra-bone samples: the bone mesh is too coarse or "
        "irregular for the sampling, or the landmarks are not on a smooth border. Refine the "
        "bones or lower IntraBoneSamples");
    }
    res.sheet.triangles.push_back(tri);
  }

  res.widthA = (la.contact.front() - la.contact.back()).norm();
  res.widthB = (lb.contact.front() - lb.contact.back()).norm();
  double sum = 0;
  for (int i = 0; i < columns; ++i)
  {
    sum += (lb.contact[i] - la.contact[i]).norm();
  }
  res.length = sum / columns;
  return res;
}
} // namespace

LigamentSheetResult buildLigamentSheet(
  const Bone& boneA, const Bone& boneB, const SheetCorners& c, const SheetOptions& opt)
{
  const int nI = opt.intraBoneSamples;
  const int nJ = opt.interBoneSamples;
  if (nI < 2 || nI > 1000 || nJ < 2 || nJ > 1000)
  {
    std::ostringstream os;
    os << "LigamentSheet: IntraBoneSamples and InterBoneSamples must be between 2 and 1000 "
       << "(got " << nI << " and " << nJ << "); the method uses 10 and 12";
    throw InputError(os.str());
  }
  const double limit = opt.maxLandmarkDistance > 0 ? opt.maxLandmarkDistance : 5.0;
  requireNearBone(boneA, c.a1, opt.cornerLabels[0], limit);
  requireNearBone(boneA, c.a2, opt.cornerLabels[1], limit);
  requireNearBone(boneB, c.b1, opt.cornerLabels[2], limit);
  requireNearBone(boneB, c.b2, opt.cornerLabels[3], limit);
  for (const bool onA : { true, false })
  {
    if (((onA ? c.a2 : c.b2) - (onA ? c.a1 : c.b1)).norm() < 1e-6)
    {
      const std::size_t k = onA ? 0 : 2;
      throw InputError("LigamentSheet: the two end vertices of " + opt.name + " on " +
        (onA ? boneA : boneB).name() + " coincide (" + opt.cornerLabels[k] + " and " +
        opt.cornerLabels[k + 1] + " are the same point); the ligament needs a width. On a "
        "short (partial) bone, landmarks placed at percentages of its length closer than the "
        "placement slab (2 mm) land on the same vertex: place them farther apart, or use one "
        "mid-point landmark and a width (EndPointMode 1)");
    }
  }
  // A1 and B1 are the same end of the ligament. Given the other way round, the quadrilateral
  // A1-A2-B2-B1 is a bow tie: its "sides" A1-B1 and A2-B2 are then the crossing diagonals,
  // longer together than the true sides A1-B2 and A2-B1 (triangle inequality), and the
  // sheet would cross itself.
  if ((c.b1 - c.a1).norm() + (c.b2 - c.a2).norm() >
    (c.b2 - c.a1).norm() + (c.b1 - c.a2).norm())
  {
    throw InputError("LigamentSheet: the landmarks of " + opt.name + " cross: " +
      opt.cornerLabels[0] + "-" + opt.cornerLabels[2] + " and " + opt.cornerLabels[1] + "-" +
      opt.cornerLabels[3] + " would be the crossing diagonals of the sheet, which would twist "
      "through itself. The first landmark on each bone must be the same end of the ligament "
      "(for example both proximal): swap " + opt.cornerLabels[2] + " and " +
      opt.cornerLabels[3] + " (BoneBLandmark1 and BoneBLandmark2)");
  }

  // An oblique ligament whose attachments run almost along its fibres (the width is given
  // along the bones) is a narrow ribbon across its fibres: its fibres are kept at least
  // kMinFibreSpacing apart (fewer samples along the bones, with a warning), or its cells would
  // be slivers that fold when the sheet is thickened.
  int start = nI;
  std::string narrowWarning;
  {
    const Vec3 fibre = ((c.b1 - c.a1) + (c.b2 - c.a2)).normalized();
    double across = std::numeric_limits<double>::max();
    for (const Vec3& w : { Vec3(c.a2 - c.a1), Vec3(c.b2 - c.b1) })
    {
      across = std::min(across, (w - w.dot(fibre) * fibre).norm());
    }
    const int fit = 1 + static_cast<int>(std::floor(across / kMinFibreSpacing));
    if (fit < nI && opt.contactMode != ContactMode::Snap)
    {
      start = std::max(2, fit);
      std::ostringstream os;
      os.precision(2);
      os << std::fixed << "LigamentSheet: " << opt.name << " uses " << start
         << " intra-bone samples instead of " << nI << ": its attachments run nearly along its "
         << "fibres, so the ligament is only " << across << " mm wide across them, and fibres "
         << "are kept at least " << kMinFibreSpacing << " mm apart";
      narrowWarning = os.str();
    }
  }
  // A strongly sheared sheet folds where its contact lines wiggle over the bone's facets by
  // more than a cell is wide: fewer samples along the bones give wider cells, and are used
  // with a warning.
  for (int columns = start;; --columns)
  {
    try
    {
      LigamentSheetResult r = buildSheetOnce(boneA, boneB, c, opt, columns);
      if (!narrowWarning.empty())
      {
        r.warnings.push_back(narrowWarning);
      }
      if (columns < start)
      {
        r.warnings.push_back("LigamentSheet: " + opt.name + " uses " + std::to_string(columns) +
          " intra-bone samples instead of " + std::to_string(start) + ": with more, the sheet "
          "folds over itself (its contact lines wiggle over the bone's facets by more than a "
          "cell of this strongly sheared sheet is wide)");
      }
      return r;
    }
    catch (const SheetFolds&)
    {
      if (columns <= 2 || opt.contactMode == ContactMode::Snap)
      {
        throw;
      }
    }
  }
}

} // namespace ligament
