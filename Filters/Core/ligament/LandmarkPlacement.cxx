#include "LandmarkPlacement.h"
#include "TextFormat.h"

#include "BoneAxis.h"
#include "FacingCrest.h"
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
                     "automatically: Bone (" + fixedText(length) + " mm) and OtherBone (" +
      fixedText(otherLength) + " mm) differ in length by less than 3 %, so it cannot tell which is "
                         "the radius (the shorter) and which the ulna (the longer)." + advice);
  }
  if (sizeRatio < kSize)
  {
    throw InputError("PlaceLandmarksByPercentage: cannot tell the distal end of Bone "
                     "automatically: its ends are about equally wide (largest section " +
      fixedText(d.endSizeMinus) + " mm at the -axis end, " + fixedText(d.endSizePlus) +
      " mm at the +axis end; the rule needs 15 % difference)." + advice);
  }
  const bool isUlna = d.lengthRatio > 1.0;
  const bool plusLarger = d.endSizePlus > d.endSizeMinus;
  // radius: distal = larger end (flare); ulna: distal = smaller end (head)
  d.plus = isUlna ? !plusLarger : plusLarger;
  std::ostringstream os;
  os << "automatic: Bone is " << fixedText(100.0 * std::abs(d.lengthRatio - 1.0)) << " % "
     << (isUlna ? "longer" : "shorter") << " than OtherBone, so taken as the "
     << (isUlna ? "ulna" : "radius") << "; largest end sections " << fixedText(d.endSizeMinus)
     << " mm (-axis) and " << fixedText(d.endSizePlus) << " mm (+axis); distal = the "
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
  const TriMesh& bone, const TriMesh& other, const PlacementOptions& given)
{
  const std::string name = "PlaceLandmarksByPercentage";
  PlacementOptions opt = given;
  const bool atPoints = !opt.atPoints.empty();
  if (atPoints)
  {
    if (opt.atPoints.size() != opt.labels.size())
    {
      throw InputError(name + ": " + std::to_string(opt.atPoints.size()) + " points for " +
        std::to_string(opt.labels.size()) + " labels; give one point (whose height is used) per "
        "label");
    }
    for (std::size_t i = 0; i < opt.atPoints.size(); ++i)
    {
      if (!opt.atPoints[i].allFinite())
      {
        throw InputError(name + ": the point of landmark '" + opt.labels[i] +
          "' is not finite; give finite coordinates (mm)");
      }
    }
    opt.percentages.assign(opt.labels.size(), 50.0); // measured below, once the frame is known
  }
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
      throw InputError(name + ": percentage " + fixedText(p, 3) + " of landmark '" + opt.labels[i] +
        "' is outside 0..100; give the position as a percentage of bone length from the "
        "distal end");
    }
  }
  if (!std::isfinite(opt.boneLength) || opt.boneLength < 0)
  {
    throw InputError(name + ": BoneLength must be 0 (the measured length) or the bone's length "
                            "in mm, got " + fixedText(opt.boneLength, 3));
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
  const double extent = s[static_cast<std::size_t>(iMax)] - s[static_cast<std::size_t>(iMin)];
  r.measuredLength = extent;
  if (opt.partialBone && !(opt.boneLength > 0))
  {
    throw InputError(name + ": Bone is a partial segment (PrepareBone's PartialBone; " +
      fixedText(extent) + " mm long along its axis), so percentages of the whole bone's length cannot "
      "be measured on it: give BoneLength, the whole bone's length in mm (for example from a "
      "radiograph), and the landmarks that fall inside the segment are placed");
  }
  const double length = opt.boneLength > 0 ? opt.boneLength : extent;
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
      throw InputError(name + ": OtherBone is " + fixedText(gap) + " mm from Bone at their closest "
        "(more than MaxBoneGap " + fixedText(opt.maxBoneGap) + " mm); the two bones of a forearm lie "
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
          fixedText(dl) + " and " + fixedText(dh) + " mm); put the hint near the distal end");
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
  if (atPoints)
  {
    for (std::size_t k = 0; k < opt.labels.size(); ++k)
    {
      opt.percentages[k] = std::clamp(100.0 * height(opt.atPoints[k]) / length, 0.0, 100.0);
    }
  }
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
  if (std::min(oHi, extent) - std::max(oLo, 0.0) < 0.25 * extent)
  {
    throw InputError(name + ": OtherBone overlaps Bone over only " +
      fixedText(std::max(0.0, std::min(oHi, extent) - std::max(oLo, 0.0))) + " mm of its " +
      fixedText(extent) + " mm length; the bones of a pair lie side by side. Are they in the same "
      "frame? Bring them into one (for example RigidAlign or Transform) and try again");
  }

  // Every landmark must fall inside the bone (a partial bone: inside the segment).
  double lowest = 100, highest = 0;
  for (std::size_t k = 0; k < opt.labels.size(); ++k)
  {
    const double h = 0.01 * opt.percentages[k] * length;
    if (h > extent + 1e-9)
    {
      throw InputError(name + ": landmark '" + opt.labels[k] + "' at " +
        fixedText(opt.percentages[k]) + " % of the " + fixedText(length) + " mm bone length lies " + fixedText(h) +
        " mm from the distal end, beyond Bone, which reaches " + fixedText(extent) + " mm: no crest in "
        "the segment there (leave it out, or check BoneLength and the distal end)");
    }
    lowest = std::min(lowest, opt.percentages[k]);
    highest = std::max(highest, opt.percentages[k]);
  }

  // The crest facing OtherBone over the default range and every landmark's height.
  CrestOptions co = opt.crest;
  co.from = std::max(0.0, std::min(co.from, 0.01 * lowest - co.step / length));
  co.to = std::min(extent / length, std::max(co.to, 0.01 * highest + co.step / length));
  CrestFrame frame;
  frame.axis = r.lengthAxis;
  frame.distalEnd = r.distalEnd;
  frame.length = length;
  r.crest = findFacingCrest(bone, other, frame, co, "Bone");
  for (const auto& w : r.crest.warnings)
  {
    r.warnings.push_back(name + ": " + w);
  }

  PointIndex vertices(bone.points);
  for (std::size_t k = 0; k < opt.labels.size(); ++k)
  {
    PlacedLandmark lm;
    lm.label = opt.labels[k];
    lm.requestedPercent = opt.percentages[k];
    // The tips (0 and 100 %) have no section: the plane just inside the bone.
    const double h = std::clamp(0.01 * lm.requestedPercent * length, 0.05 * co.step,
      extent - 0.05 * co.step);
    const CrestPoint c = crestPointAt(bone, other, r.crest, h, co, "Bone");
    lm.point = c.point;
    lm.percent = 100.0 * c.height / length;
    lm.turning = c.turning;
    lm.facingAngle = c.facingAngle;
    lm.sectionCentroid = c.sectionCentroid;
    lm.otherSectionCentroid = c.partnerCentroid;
    const auto nearest = vertices.nearest(c.point);
    lm.vertexId = nearest.first;
    lm.vertexDistance = std::sqrt(nearest.second);
    for (const auto& earlier : r.landmarks)
    {
      if ((earlier.point - lm.point).norm() < 0.5)
      {
        // Percentages too close on a short (partial) bone: a ligament between them would
        // have no width.
        r.warnings.push_back(name + ": landmarks '" + earlier.label + "' and '" + lm.label +
          "' are " + fixedText((earlier.point - lm.point).norm(), 2) + " mm apart (requested " +
          fixedText(earlier.requestedPercent, 2) + " and " + fixedText(lm.requestedPercent, 2) + " % of " +
          fixedText(length) + " mm); a ligament between them has no width: place them farther apart");
      }
    }
    r.landmarks.push_back(lm);
  }
  return r;
}

} // namespace ligament
