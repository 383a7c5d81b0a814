#include "LandmarkPlacement.h"

#include "BoneAxis.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace ligament
{

namespace
{
std::string fmt(double v, int precision = 1)
{
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << v;
  return os.str();
}

Vec3 centroidOf(const std::vector<Vec3>& pts, const std::vector<int>& ids)
{
  Vec3 c = Vec3::Zero();
  for (int i : ids)
  {
    c += pts[static_cast<std::size_t>(i)];
  }
  return c / static_cast<double>(std::max<std::size_t>(1, ids.size()));
}

/// Ids of the points whose height lies within `half` of `h`.
std::vector<int> slab(const std::vector<double>& heights, double h, double half)
{
  std::vector<int> ids;
  for (std::size_t i = 0; i < heights.size(); ++i)
  {
    if (std::abs(heights[i] - h) <= half)
    {
      ids.push_back(static_cast<int>(i));
    }
  }
  return ids;
}
} // namespace

Vec3 orientedBoneAxis(const TriMesh& bone)
{
  Vec3 a = boneMainAxis(bone).axis;
  Eigen::Index k = 0;
  a.cwiseAbs().maxCoeff(&k);
  return a[k] < 0 ? Vec3(-a) : a;
}

double endSectionSize(const TriMesh& bone, const Vec3& axis, bool plus, double bandFraction)
{
  std::vector<double> s(bone.points.size());
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (std::size_t i = 0; i < bone.points.size(); ++i)
  {
    s[i] = bone.points[i].dot(axis);
    lo = std::min(lo, s[i]);
    hi = std::max(hi, s[i]);
  }
  const double length = hi - lo;
  const double thickness = std::max(2.0, 0.02 * length);
  double best = 0;
  for (double t = 0; t + thickness <= bandFraction * length + 1e-9; t += 0.5 * thickness)
  {
    const double a = plus ? hi - t - thickness : lo + t;
    std::vector<Vec3> q;
    for (std::size_t i = 0; i < s.size(); ++i)
    {
      if (s[i] >= a && s[i] <= a + thickness)
      {
        q.push_back(bone.points[i] - s[i] * axis);
      }
    }
    const std::size_t stride = 1 + q.size() / 1500; // bound the quadratic diameter search
    for (std::size_t i = 0; i < q.size(); i += stride)
    {
      for (std::size_t j = i + stride; j < q.size(); j += stride)
      {
        best = std::max(best, (q[i] - q[j]).norm());
      }
    }
  }
  return best;
}

DistalDecision detectDistalEnd(const TriMesh& bone, const TriMesh& other, const Vec3& axis)
{
  DistalDecision d;
  d.method = "automatic";
  const double length = boneMainAxis(bone).length;
  const double otherLength = boneMainAxis(other).length;
  d.lengthRatio = length / otherLength;
  d.endSizeMinus = endSectionSize(bone, axis, false);
  d.endSizePlus = endSectionSize(bone, axis, true);
  const double sizeRatio = std::max(d.endSizeMinus, d.endSizePlus) /
    std::max(1e-9, std::min(d.endSizeMinus, d.endSizePlus));
  const std::string advice = " Set DistalEnd to -axis (1) or +axis (2), or give a DistalHint "
                             "point near the distal end (DistalEnd 3)";
  const double kLength = 1.03, kSize = 1.15;
  if (d.lengthRatio < kLength && d.lengthRatio > 1.0 / kLength)
  {
    throw InputError("PlaceLandmarksByPercentage: cannot tell the distal end of Bone "
                     "automatically: Bone (" + fmt(length) + " mm) and OtherBone (" +
      fmt(otherLength) + " mm) differ in length by less than 3 %, so it cannot tell which is "
                         "the radius (the shorter) and which the ulna (the longer)." + advice);
  }
  if (sizeRatio < kSize)
  {
    throw InputError("PlaceLandmarksByPercentage: cannot tell the distal end of Bone "
                     "automatically: its ends are about equally wide (largest section " +
      fmt(d.endSizeMinus) + " mm at the -axis end, " + fmt(d.endSizePlus) +
      " mm at the +axis end; the rule needs 15 % difference)." + advice);
  }
  const bool isUlna = d.lengthRatio > 1.0;
  const bool plusLarger = d.endSizePlus > d.endSizeMinus;
  // radius: distal = larger end (flare); ulna: distal = smaller end (head)
  d.plus = isUlna ? !plusLarger : plusLarger;
  std::ostringstream os;
  os << "automatic: Bone is " << fmt(100.0 * std::abs(d.lengthRatio - 1.0)) << " % "
     << (isUlna ? "longer" : "shorter") << " than OtherBone, so taken as the "
     << (isUlna ? "ulna" : "radius") << "; largest end sections " << fmt(d.endSizeMinus)
     << " mm (-axis) and " << fmt(d.endSizePlus) << " mm (+axis); distal = the "
     << (isUlna ? "smaller end (ulnar head)" : "larger end (distal flare)") << ", "
     << (d.plus ? "+axis" : "-axis");
  d.reason = os.str();
  // Supporting cue: the other bone has its large end at the opposite end of the pair.
  Vec3 otherAxis = boneMainAxis(other).axis;
  if (otherAxis.dot(axis) < 0)
  {
    otherAxis = -otherAxis;
  }
  const double om = endSectionSize(other, otherAxis, false);
  const double op = endSectionSize(other, otherAxis, true);
  const double otherRatio = std::max(om, op) / std::max(1e-9, std::min(om, op));
  if (otherRatio >= kSize && ((op > om) == plusLarger))
  {
    d.warnings.push_back("PlaceLandmarksByPercentage: OtherBone has its larger end at the same "
                         "end as Bone, but a radius and an ulna in place have them at opposite "
                         "ends: the two bones may not be articulated (for example laid out "
                         "separately); the distal end of Bone was decided from Bone alone (" +
      d.reason + ")");
  }
  return d;
}

PlacementResult placeLandmarksByPercentage(
  const TriMesh& bone, const TriMesh& other, const PlacementOptions& opt)
{
  const std::string name = "PlaceLandmarksByPercentage";
  PlacementResult r;
  requireBoneSurface(bone, name + ": Bone", &r.warnings);
  requireBoneSurface(other, name + ": OtherBone", &r.warnings);
  if (opt.labels.size() != opt.percentages.size())
  {
    throw InputError(name + ": " + std::to_string(opt.labels.size()) + " Labels but " +
      std::to_string(opt.percentages.size()) +
      " Percentages; give one percentage (of bone length from the distal end) per label");
  }
  if (opt.labels.empty())
  {
    throw InputError(name + ": no landmarks asked for; set Labels and Percentages (for the IOM "
                            "radius e.g. CBP_R 64, CBD_R 53)");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < opt.labels.size(); ++i)
  {
    const double p = opt.percentages[i];
    if (opt.labels[i].empty())
    {
      throw InputError(name + ": label " + std::to_string(i + 1) + " is empty; name every landmark");
    }
    if (!seen.insert(opt.labels[i]).second)
    {
      throw InputError(name + ": label '" + opt.labels[i] + "' is given twice; labels must be unique");
    }
    if (!std::isfinite(p) || p < 0.0 || p > 100.0)
    {
      throw InputError(name + ": percentage " + fmt(p, 3) + " of landmark '" + opt.labels[i] +
        "' is outside 0..100; give the position as a percentage of bone length from the "
        "distal end");
    }
  }
  if (!std::isfinite(opt.slabThickness) || !(opt.slabThickness > 0))
  {
    throw InputError(name + ": SlabThickness must be a positive number of mm (default 2), got " +
      fmt(opt.slabThickness, 3));
  }

  // Frame: oriented principal axis, then the distal end.
  Vec3 axis = orientedBoneAxis(bone);
  if (opt.lengthAxis.allFinite() && opt.lengthAxis.norm() > 0)
  {
    axis = opt.lengthAxis.normalized();
    int k = 0;
    axis.cwiseAbs().maxCoeff(&k);
    if (axis[k] < 0)
    {
      axis = -axis;
    }
  }
  std::vector<double> s(bone.points.size());
  int iMin = 0, iMax = 0;
  for (std::size_t i = 0; i < bone.points.size(); ++i)
  {
    s[i] = bone.points[i].dot(axis);
    if (s[i] < s[static_cast<std::size_t>(iMin)])
    {
      iMin = static_cast<int>(i);
    }
    if (s[i] > s[static_cast<std::size_t>(iMax)])
    {
      iMax = static_cast<int>(i);
    }
  }
  const double length = s[static_cast<std::size_t>(iMax)] - s[static_cast<std::size_t>(iMin)];
  r.boneLength = length;

  // OtherBone must lie beside Bone (same frame, same units).
  {
    PointIndex otherIndex(other.points);
    double gap = std::numeric_limits<double>::max();
    for (const auto& p : bone.points)
    {
      gap = std::min(gap, std::sqrt(otherIndex.nearest(p).second));
    }
    if (gap > opt.maxBoneGap)
    {
      throw InputError(name + ": OtherBone is " + fmt(gap) + " mm from Bone at their closest "
        "(more than MaxBoneGap " + fmt(opt.maxBoneGap) + " mm); the two bones of a forearm lie "
        "side by side a few mm apart, so they are probably in different frames or units. "
        "Bring both into the same frame (for example RigidAlign or Transform) and try again");
    }
  }

  switch (opt.distalEnd)
  {
    case DistalEndMode::MinusAxis:
      r.distal.plus = false;
      r.distal.method = "-axis";
      r.distal.reason = "given: the -axis end";
      break;
    case DistalEndMode::PlusAxis:
      r.distal.plus = true;
      r.distal.method = "+axis";
      r.distal.reason = "given: the +axis end";
      break;
    case DistalEndMode::NearerHint:
    {
      if (!opt.distalHint.allFinite())
      {
        throw InputError(name + ": DistalHint is not a finite point");
      }
      const Vec3& lo = bone.points[static_cast<std::size_t>(iMin)];
      const Vec3& hi = bone.points[static_cast<std::size_t>(iMax)];
      const double dl = (opt.distalHint - lo).norm(), dh = (opt.distalHint - hi).norm();
      if (std::abs(dl - dh) < 0.05 * length)
      {
        throw InputError(name + ": DistalHint is about as far from both ends of Bone (" +
          fmt(dl) + " and " + fmt(dh) + " mm); put the hint near the distal end");
      }
      r.distal.plus = dh < dl;
      r.distal.method = "hint";
      r.distal.reason = "given: the end nearer " +
        (opt.distalHintSource.empty() ? std::string("DistalHint") : opt.distalHintSource) + ", " +
        (r.distal.plus ? "+axis" : "-axis");
      break;
    }
    case DistalEndMode::Automatic:
    default:
      r.distal = detectDistalEnd(bone, other, axis);
      break;
  }
  for (const auto& w : r.distal.warnings)
  {
    r.warnings.push_back(w);
  }
  r.lengthAxis = r.distal.plus ? Vec3(-axis) : axis;
  r.distalEnd = bone.points[static_cast<std::size_t>(r.distal.plus ? iMax : iMin)];

  auto height = [&](const Vec3& p) { return (p - r.distalEnd).dot(r.lengthAxis); };
  std::vector<double> hb(bone.points.size()), ho(other.points.size());
  for (std::size_t i = 0; i < bone.points.size(); ++i)
  {
    hb[i] = height(bone.points[i]);
  }
  double oLo = std::numeric_limits<double>::max(), oHi = -oLo;
  for (std::size_t i = 0; i < other.points.size(); ++i)
  {
    ho[i] = height(other.points[i]);
    oLo = std::min(oLo, ho[i]);
    oHi = std::max(oHi, ho[i]);
  }
  if (std::min(oHi, length) - std::max(oLo, 0.0) < 0.25 * length)
  {
    throw InputError(name + ": OtherBone overlaps Bone over only " +
      fmt(std::max(0.0, std::min(oHi, length) - std::max(oLo, 0.0))) + " mm of its " +
      fmt(length) + " mm length; the bones of a pair lie side by side. Are they in the same "
      "frame? Bring them into one (for example RigidAlign or Transform) and try again");
  }

  // Crest at each height: the slab vertex most prominent towards the other bone.
  const double half = 0.5 * opt.slabThickness;
  for (std::size_t k = 0; k < opt.labels.size(); ++k)
  {
    PlacedLandmark lm;
    lm.label = opt.labels[k];
    lm.requestedPercent = opt.percentages[k];
    const double h = 0.01 * lm.requestedPercent * length;
    double w = half;
    std::vector<int> ids = slab(hb, h, w);
    while (ids.size() < 3 && w < length)
    {
      w *= 2;
      ids = slab(hb, h, w);
    }
    if (w > half)
    {
      r.warnings.push_back(name + ": landmark '" + lm.label + "': the " +
        fmt(opt.slabThickness) + " mm slab held fewer than 3 bone vertices; widened to " +
        fmt(2 * w) + " mm (a coarse bone: refine it, for example Loop Subdivision)");
    }
    double wo = std::max(half, w);
    std::vector<int> oids = slab(ho, h, wo);
    while (oids.size() < 3 && wo < 2 * length)
    {
      wo *= 2;
      oids = slab(ho, h, wo);
    }
    if (wo > 5.0 && wo > w)
    {
      r.warnings.push_back(name + ": landmark '" + lm.label + "': OtherBone has no section at " +
        fmt(lm.requestedPercent) + " % of Bone's length; its vertices within " + fmt(wo) +
        " mm of that height give the direction to it");
    }
    // Centroid of a slab of at least +/-3 mm (a thin slab can hold a partial ring, whose
    // centroid is off-centre); it only sets the direction to the other bone.
    lm.sectionCentroid = centroidOf(bone.points, slab(hb, h, std::max(w, 3.0)));
    lm.otherSectionCentroid = centroidOf(other.points, oids);
    Vec3 dir = lm.otherSectionCentroid - lm.sectionCentroid;
    dir -= dir.dot(r.lengthAxis) * r.lengthAxis;
    if (!(dir.norm() > 1e-6))
    {
      throw InputError(name + ": landmark '" + lm.label + "': OtherBone's section centroid lies "
        "on Bone's length axis, so no side of Bone faces it; are Bone and OtherBone the two "
        "different bones of the pair?");
    }
    dir.normalize();
    // The slab must reach the side facing the other bone: a slab edge cutting a tilted ring
    // of vertices can leave only its far side. Widen (up to 4x) until some slab vertex lies
    // within 20 degrees of the facing direction.
    auto reachesFacingSide = [&]() {
      for (int i : ids)
      {
        Vec3 q = bone.points[static_cast<std::size_t>(i)] - lm.sectionCentroid;
        q -= q.dot(r.lengthAxis) * r.lengthAxis;
        if (q.norm() > 0 && q.dot(dir) >= std::cos(20.0 * M_PI / 180.0) * q.norm())
        {
          return true;
        }
      }
      return false;
    };
    while (!reachesFacingSide() && w < 4 * half)
    {
      w *= 1.5;
      ids = slab(hb, h, w);
    }
    lm.slabVertices = static_cast<int>(ids.size());
    double best = -std::numeric_limits<double>::max();
    for (int i : ids)
    {
      const double v = (bone.points[static_cast<std::size_t>(i)] - lm.sectionCentroid).dot(dir);
      if (v > best)
      {
        best = v;
        lm.vertexId = i;
      }
    }
    lm.point = bone.points[static_cast<std::size_t>(lm.vertexId)];
    lm.percent = 100.0 * hb[static_cast<std::size_t>(lm.vertexId)] / length;
    for (const auto& earlier : r.landmarks)
    {
      if (earlier.vertexId == lm.vertexId)
      {
        // Short (partial) bones: percentages closer than the slab land on one vertex, and a
        // ligament between the two would have no width.
        r.warnings.push_back(name + ": landmarks '" + earlier.label + "' and '" + lm.label +
          "' are the same bone vertex (requested " + fmt(earlier.requestedPercent, 2) + " and " +
          fmt(lm.requestedPercent, 2) + " %: " +
          fmt(std::abs(earlier.requestedPercent - lm.requestedPercent) * length / 100.0, 2) +
          " mm apart on this " + fmt(length) + " mm bone, SlabThickness " +
          fmt(opt.slabThickness) + " mm); a ligament between them has no width: place them "
          "farther apart");
      }
    }
    r.landmarks.push_back(lm);
  }
  return r;
}

} // namespace ligament
