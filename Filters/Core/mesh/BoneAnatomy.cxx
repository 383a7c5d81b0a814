// Bone preparation, what the bone is: units (convertUnits), boundary loops (cuts and holes),
// the length frame, the side (detectSide) and the anatomy (detectAnatomy: length axis,
// distal end, partial bone). The preparation as a whole: BonePreparation.cxx.
#include "BonePreparation.h"
#include "BonePreparationSteps.h"

#include "BoneAxis.h"
#include "MeshChecks.h"
#include "MeshEdges.h"
#include "RigidAlignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ligament
{

namespace
{
using bone_detail::extentAlong;
using bone_detail::fmt;
using bone_detail::reportProgress;

/// A reproducible sign for an axis: its largest coordinate component positive (as
/// orientedBoneAxis of BoneAxis.h, so "+axis" means the same in both filters).
Vec3 signedAxis(Vec3 a)
{
  int k = 0;
  a.cwiseAbs().maxCoeff(&k);
  return a[k] < 0 ? Vec3(-a) : a;
}

/// The length axis of a bone: the normal of its widest cut when it has one (a partial shaft,
/// whose principal axes need not follow the shaft), otherwise the principal axis.
struct LengthFrame
{
  Vec3 axis = Vec3::UnitZ(); ///< signed as signedAxis
  double length = 0;
  double lo = 0, hi = 0;     ///< extent along axis
  bool partial = false;
  bool cutAtPlus = false;    ///< the cut lies at the +axis end
  Vec3 centroid = Vec3::Zero();
  std::string method;
  std::size_t cuts = 0, holes = 0;
};

LengthFrame lengthFrame(const TriMesh& m, const std::vector<BoundaryLoop>& filledCuts)
{
  const PrincipalAxes pa = principalAxes(m, "bone");
  LengthFrame f;
  f.centroid = pa.centroid;
  const auto w = extentAlong(m.points, pa.axes.col(1).normalized());
  std::vector<BoundaryLoop> loops = boundaryLoops(m, w.second - w.first);
  loops.insert(loops.end(), filledCuts.begin(), filledCuts.end());
  const BoundaryLoop* widest = nullptr;
  for (const auto& l : loops)
  {
    if (l.cut)
    {
      ++f.cuts;
      if (!widest || l.diameter > widest->diameter)
      {
        widest = &l;
      }
    }
    else
    {
      ++f.holes;
    }
  }
  if (widest)
  {
    f.partial = true;
    f.axis = signedAxis(widest->areaVector.normalized());
    f.method = "cut normal";
    f.cutAtPlus = (widest->centroid - f.centroid).dot(f.axis) > 0;
  }
  else
  {
    f.axis = signedAxis(pa.axes.col(2).normalized());
    f.method = "principal axis";
  }
  const auto e = extentAlong(m.points, f.axis);
  f.lo = e.first;
  f.hi = e.second;
  f.length = e.second - e.first;
  return f;
}

} // namespace

LengthRange expectedLength(BoneType type, const LengthRange& genericRange)
{
  switch (type)
  {
    case BoneType::Radius:
      return { 190.0, 290.0 };
    case BoneType::Ulna:
      return { 210.0, 320.0 };
    case BoneType::Generic:
    default:
      return genericRange;
  }
}

const char* boneTypeName(BoneType type)
{
  switch (type)
  {
    case BoneType::Radius:
      return "radius";
    case BoneType::Ulna:
      return "ulna";
    case BoneType::Generic:
    default:
      return "generic bone";
  }
}

std::vector<BoundaryLoop> boundaryLoops(const TriMesh& m, double boneWidth)
{
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ++directed[directedEdgeKey(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)])];
    }
  }
  // Boundary halfedge b -> a for every triangle edge a -> b without a twin.
  std::unordered_map<int, int> next;
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (directed.find(directedEdgeKey(b, a)) == directed.end())
      {
        next.emplace(b, a);
      }
    }
  }
  std::vector<BoundaryLoop> loops;
  std::unordered_map<int, bool> used;
  for (const auto& kv : next)
  {
    if (used[kv.first])
    {
      continue;
    }
    BoundaryLoop loop;
    int v = kv.first;
    while (!used[v])
    {
      used[v] = true;
      loop.vertices.push_back(v);
      auto it = next.find(v);
      if (it == next.end())
      {
        break;
      }
      v = it->second;
    }
    const std::size_t n = loop.vertices.size();
    if (n < 3)
    {
      continue;
    }
    for (int i : loop.vertices)
    {
      loop.centroid += m.points[static_cast<std::size_t>(i)];
    }
    loop.centroid /= static_cast<double>(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i)
    {
      const Vec3 p = m.points[static_cast<std::size_t>(loop.vertices[i])] - loop.centroid;
      const Vec3 q = m.points[static_cast<std::size_t>(loop.vertices[(i + 1) % n])] - loop.centroid;
      loop.areaVector += 0.5 * p.cross(q);
      cov += p * p.transpose();
      for (std::size_t j = i + 1; j < n; ++j)
      {
        loop.diameter = std::max(loop.diameter,
          (m.points[static_cast<std::size_t>(loop.vertices[i])] -
            m.points[static_cast<std::size_t>(loop.vertices[j])])
            .norm());
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / static_cast<double>(n));
    const double rms = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
    loop.planarity = loop.diameter > 0 ? rms / loop.diameter : 1.0;
    const double d2 = loop.diameter * loop.diameter;
    loop.cut = loop.diameter >= 0.5 * boneWidth && loop.areaVector.norm() >= 0.25 * d2 &&
      loop.planarity < 0.15;
    loops.push_back(std::move(loop));
  }
  return loops;
}

UnitDecision convertUnits(TriMesh& mesh, const UnitOptions& o,
  const std::vector<BoundaryLoop>& filledCuts)
{
  const LengthFrame f = lengthFrame(mesh, filledCuts);
  UnitDecision d;
  // A partial bone's length along its cut normal can be small (a shallow distal cap); its
  // largest extent is the safer size to judge the unit by.
  double size = f.length;
  if (f.partial)
  {
    const PrincipalAxes pa = principalAxes(mesh, "bone");
    for (int k = 0; k < 3; ++k)
    {
      const auto e = extentAlong(mesh.points, pa.axes.col(k).normalized());
      size = std::max(size, e.second - e.first);
    }
  }
  d.inputLength = f.length;
  d.partial = f.partial;
  const LengthRange full = expectedLength(o.type, o.genericRange);
  if (!(full.min > 0) || !(full.max > full.min) || !std::isfinite(full.max))
  {
    throw InputError("PrepareBone: the expected length range of a generic bone must satisfy "
      "0 < min < max (mm), got " + fmt(full.min) + " .. " + fmt(full.max));
  }
  // A partial bone (cut end) can be much shorter than the full one.
  const LengthRange range{ f.partial ? 0.05 * full.min : full.min, full.max };
  const std::string what = std::string(boneTypeName(o.type)) + (f.partial ? " (partial: cut end)" : "");
  const std::string measured = f.partial
    ? "largest extent " + fmt(size) + " units (partial bone; length " + fmt(f.length) +
      " along its cut normal)"
    : "length " + fmt(f.length) + " units along its " + f.method;
  const std::string rangeText = fmt(range.min) + " to " + fmt(range.max) + " mm";
  switch (o.mode)
  {
    case UnitMode::Millimetres:
      d.scale = 1;
      d.unit = "mm";
      d.reason = "given: millimetres";
      break;
    case UnitMode::Centimetres:
      d.scale = 10;
      d.unit = "cm";
      d.reason = "given: centimetres";
      break;
    case UnitMode::Metres:
      d.scale = 1000;
      d.unit = "m";
      d.reason = "given: metres";
      break;
    case UnitMode::Explicit:
      if (!std::isfinite(o.scale) || !(o.scale > 0))
      {
        throw InputError("PrepareBone: ScaleFactor must be a positive number (mm per input "
          "unit), got " + fmt(o.scale));
      }
      d.scale = o.scale;
      d.unit = "explicit";
      d.reason = "given: x" + fmt(o.scale);
      break;
    case UnitMode::Normalise:
    {
      if (!(size > 0))
      {
        throw InputError("PrepareBone: the bone has zero length; nothing to normalise");
      }
      const double target = 0.5 * (full.min + full.max);
      d.scale = target / size;
      d.unit = "normalised";
      d.reason = "normalised: " + measured + " scaled to " + fmt(target) +
        " mm, the middle of the expected " + boneTypeName(o.type) + " length (arbitrary units)";
      break;
    }
    case UnitMode::Automatic:
    default:
    {
      struct Candidate
      {
        double scale;
        const char* unit;
      };
      // Preference order: millimetres first (the project's unit), then metres, centimetres,
      // micrometres.
      const Candidate candidates[] = { { 1.0, "mm" }, { 1000.0, "m" }, { 10.0, "cm" },
        { 0.001, "um" } };
      bool found = false;
      for (const auto& c : candidates)
      {
        const double l = c.scale * size;
        if (l >= range.min && l <= range.max)
        {
          d.scale = c.scale;
          d.unit = c.unit;
          d.reason = std::string("automatic: ") + measured + "; in " + c.unit + " that is " +
            fmt(l) + " mm, inside the expected " + what + " length " + rangeText;
          found = true;
          break;
        }
      }
      if (!found)
      {
        throw InputError("PrepareBone: cannot tell the units of the bone: its " + measured +
          " gives " + fmt(size) + " mm, " + fmt(10 * size) + " mm (cm), " +
          fmt(1000 * size) + " mm (m) or " + fmt(0.001 * size) + " mm (um), none "
          "inside the expected " + what + " length " + rangeText + ". Check BoneType, or set "
          "Units to a given unit, to Explicit with a ScaleFactor, or to Normalise (arbitrary "
          "units: scaled to the typical length)");
      }
      break;
    }
  }
  if (d.scale != 1.0)
  {
    for (auto& p : mesh.points)
    {
      p *= d.scale;
    }
  }
  const double l = d.scale * size;
  if (o.mode != UnitMode::Automatic && (l < range.min || l > range.max))
  {
    d.reason += "; note: the length " + fmt(l) + " mm is outside the expected " + what +
      " length " + rangeText;
  }
  return d;
}

const char* boneSideName(BoneSide side)
{
  return side == BoneSide::Left ? "left" : side == BoneSide::Right ? "right" : "unknown";
}

SideDecision detectSide(const TriMesh& bone, const TriMesh& reference, BoneSide referenceSide,
  double minRatio, int threads, const ProgressFn& progress)
{
  if (referenceSide != BoneSide::Left && referenceSide != BoneSide::Right)
  {
    throw InputError("PrepareBone: the side of the Reference bone is not known; set "
                     "ReferenceSide (left or right) or give a reference whose field data Side "
                     "is left or right");
  }
  if (!(minRatio > 1) || !std::isfinite(minRatio))
  {
    throw InputError("PrepareBone: SideRatioThreshold must be above 1 (got " + fmt(minRatio) + ")");
  }
  // The bone (all its vertices) onto the reference surface: a partial bone still finds its
  // counterpart on a full reference. One uniform scale absorbs the size difference between
  // people; exact closest points because references may be coarse (model bones).
  RigidAlignmentOptions ro;
  ro.allowScaling = true;
  ro.exactClosestPoints = true;
  ro.threads = threads;
  SideDecision d;
  d.minRatio = minRatio;
  ro.mirror = MirrorMode::Off;
  ro.progress = [&progress](double f) { reportProgress(progress, 0.5 * f); };
  d.rmsDirect = alignRigid(bone, reference, ro).rmsDistance;
  ro.mirror = MirrorMode::On;
  ro.progress = [&progress](double f) { reportProgress(progress, 0.5 + 0.5 * f); };
  d.rmsMirrored = alignRigid(bone, reference, ro).rmsDistance;
  const double better = std::min(d.rmsDirect, d.rmsMirrored);
  const double worse = std::max(d.rmsDirect, d.rmsMirrored);
  d.ratio = better > 0 ? worse / better : (worse > 0 ? std::numeric_limits<double>::infinity() : 1.0);
  const std::string numbers = "RMS mirrored " + fmt(d.rmsMirrored, 3) + " mm vs " +
    fmt(d.rmsDirect, 3) + " mm as it is, ratio " + fmt(d.ratio, 3) + ", threshold " + fmt(minRatio, 3);
  if (d.ratio >= minRatio)
  {
    d.determined = true;
    const bool same = d.rmsDirect < d.rmsMirrored;
    const BoneSide other = referenceSide == BoneSide::Left ? BoneSide::Right : BoneSide::Left;
    d.side = same ? referenceSide : other;
    d.method = "reference (" + numbers + "; the reference is " + boneSideName(referenceSide) +
      ", the bone fits it better " + (same ? "as it is" : "mirrored") + ")";
  }
  else
  {
    d.method = "undetermined (" + numbers + ": the bone and its mirror image fit the " +
      boneSideName(referenceSide) + " reference about equally; the shape is nearly mirror "
      "symmetric, give Side)";
  }
  return d;
}

Anatomy detectAnatomy(const TriMesh& mesh, const AnatomyOptions& o,
  const std::vector<BoundaryLoop>& filledCuts, const ProgressFn& progress)
{
  const LengthFrame f = lengthFrame(mesh, filledCuts);
  Anatomy a;
  a.centroid = f.centroid;
  a.axis = f.axis;
  a.length = f.length;
  a.partial = f.partial;
  a.axisMethod = f.method;
  a.side = o.side;
  a.sideMethod = o.side == BoneSide::Unknown ? "undetermined (no Side given, no Reference)" : "given";
  if (o.sideReference)
  {
    a.sideCompared = true;
    a.sideDecision =
      detectSide(mesh, *o.sideReference, o.referenceSide, o.sideRatioThreshold, 0, progress);
    if (o.side == BoneSide::Unknown)
    {
      a.side = a.sideDecision.side;
      a.sideMethod = a.sideDecision.method;
    }
  }
  a.endSizeMinus = endSectionSize(mesh, f.axis, false);
  a.endSizePlus = endSectionSize(mesh, f.axis, true);
  bool plus = false; // distal towards +axis
  switch (o.distal)
  {
    case DistalEndChoice::MinusAxis:
      a.distalKnown = true;
      a.distalMethod = "-axis";
      a.distalReason = "given: the -axis end";
      break;
    case DistalEndChoice::PlusAxis:
      a.distalKnown = true;
      plus = true;
      a.distalMethod = "+axis";
      a.distalReason = "given: the +axis end";
      break;
    case DistalEndChoice::NearerHint:
    {
      if (!o.distalHint.allFinite())
      {
        throw InputError("PrepareBone: DistalHint is not a finite point");
      }
      const double s = o.distalHint.dot(f.axis);
      const double dl = std::abs(s - f.lo), dh = std::abs(s - f.hi);
      if (std::abs(dl - dh) < 0.05 * f.length)
      {
        throw InputError("PrepareBone: DistalHint is about as far from both ends of the bone (" +
          fmt(dl) + " and " + fmt(dh) + " mm along its length axis); put the hint near the "
          "distal end");
      }
      a.distalKnown = true;
      plus = dh < dl;
      a.distalMethod = "hint";
      a.distalReason = std::string("given: the end nearer DistalHint, ") + (plus ? "+axis" : "-axis");
      break;
    }
    case DistalEndChoice::Automatic:
    default:
      a.distalMethod = "automatic";
      if (f.partial)
      {
        a.distalKnown = true;
        plus = !f.cutAtPlus;
        a.distalReason = std::string("partial bone: the cut end (") + (f.cutAtPlus ? "+axis" : "-axis") +
          ") is taken as proximal, the intact end as distal (distal segments, as from wrist CT)";
      }
      else if (o.type == BoneType::Generic)
      {
        a.distalMethod = "undetermined";
        a.distalReason = "generic bone: no shape rule; give DistalEnd (-axis, +axis or a hint)";
      }
      else
      {
        const double big = std::max(a.endSizeMinus, a.endSizePlus);
        const double small = std::min(a.endSizeMinus, a.endSizePlus);
        const std::string sizes = "largest section " + fmt(a.endSizeMinus, 3) + " mm at the -axis end, " +
          fmt(a.endSizePlus, 3) + " mm at the +axis end";
        if (!(small > 0) || big < 1.15 * small)
        {
          a.distalMethod = "undetermined";
          a.distalReason = sizes + ": the ends differ by less than 15 %, so the shape rule cannot "
            "tell; give DistalEnd (-axis, +axis or a hint)";
        }
        else
        {
          a.distalKnown = true;
          const bool plusIsLarger = a.endSizePlus > a.endSizeMinus;
          plus = o.type == BoneType::Radius ? plusIsLarger : !plusIsLarger;
          a.distalReason = sizes + (o.type == BoneType::Radius
              ? "; radius: distal = the larger end (distal flare vs radial head)"
              : "; ulna: distal = the smaller end (ulnar head vs olecranon)");
        }
      }
      break;
  }
  if (a.distalKnown)
  {
    a.axis = plus ? Vec3(-f.axis) : f.axis; // from distal to proximal
    double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
    for (const auto& p : mesh.points)
    {
      const double s = p.dot(a.axis);
      if (s < lo)
      {
        lo = s;
        a.distalEnd = p;
      }
      if (s > hi)
      {
        hi = s;
        a.proximalEnd = p;
      }
    }
  }
  return a;
}

} // namespace ligament
