// Bone preparation as a whole (prepareBone): units, repair, resolution, anatomy, in that
// order, with the report. The steps: BoneRepair.cxx (repair, resolution) and BoneAnatomy.cxx
// (units, boundary loops, side, anatomy).
#include "BonePreparation.h"
#include "BonePreparationSteps.h"

#include "MeshChecks.h"

#include <sstream>

namespace ligament
{

namespace
{
using bone_detail::fmt;
using bone_detail::reportProgress;
} // namespace

std::string PreparationReport::summary() const
{
  std::ostringstream os;
  for (const auto& l : log)
  {
    os << l << "\n";
  }
  for (const auto& w : warnings)
  {
    os << "warning: " << w << "\n";
  }
  return os.str();
}

TriMesh prepareBone(const TriMesh& input, const PreparationOptions& options,
  PreparationReport& report, const ProgressFn& progress)
{
  report = PreparationReport{};
  requireValidSurface(input, "PrepareBone input");
  report.inputPoints = input.points.size();
  report.inputTriangles = input.triangles.size();
  auto sub = [&](double from, double to) -> ProgressFn {
    return [&progress, from, to](double x) { reportProgress(progress, from + (to - from) * x); };
  };
  std::ostringstream line;
  TriMesh m = input;

  report.repair = repairMesh(m, options.repair, sub(0.0, 0.35));
  const RepairReport& rr = report.repair;
  line << "repair: merged " << rr.mergedPoints << " duplicate points; removed " << rr.degenerateFaces
       << " degenerate and " << rr.duplicateFaces << " duplicate triangles, " << rr.isolatedPoints
       << " unused points; split " << rr.nonManifoldSplits << " non-manifold vertices; stitched "
       << rr.stitchedEdges << " border edges; removed " << rr.removedComponents << " small pieces ("
       << rr.removedComponentFaces << " triangles); moved " << rr.spikes << " spikes; flipped "
       << rr.reorientedComponents << " inward components; filled " << rr.holesFilled << " holes and "
       << rr.cutsFilled << " cuts; open: " << rr.holesLeft << " holes, " << rr.cuts << " cuts; "
       << rr.selfIntersections << " self-intersecting triangle pairs";
  report.log.push_back(line.str());
  if (rr.selfIntersections > 0)
  {
    report.warnings.push_back(std::to_string(rr.selfIntersections) +
      " pairs of triangles intersect each other (reported, not repaired)");
  }
  if (rr.spikes > 0)
  {
    report.warnings.push_back(std::to_string(rr.spikes) + " spike vertices were moved onto their neighbours");
  }

  report.units = convertUnits(m, options.units, rr.filledCuts);
  std::vector<BoundaryLoop> filledCuts = rr.filledCuts;
  for (auto& c : filledCuts)
  {
    c.centroid *= report.units.scale;
    c.areaVector *= report.units.scale * report.units.scale;
    c.diameter *= report.units.scale;
  }
  report.log.push_back("units: " + report.units.unit + ", x" + fmt(report.units.scale) + " (" +
    report.units.reason + ")");
  if (report.units.scale != 1.0)
  {
    report.warnings.push_back("the bone was scaled by " + fmt(report.units.scale) + " to millimetres (" +
      report.units.unit + ")");
  }
  reportProgress(progress, 0.4);

  report.resolution = changeResolution(m, options.resolution, sub(0.4, 0.9));
  const ResolutionReport& res = report.resolution;
  line.str("");
  line << "resolution: " << res.method << ", " << res.pointsBefore << " -> " << res.pointsAfter
       << " vertices, target edge " << fmt(res.edgeLength) << " mm";
  if (options.resolution.method != ResolutionMethod::Keep)
  {
    line << ", Hausdorff distance " << fmt(res.hausdorff) << " mm (tolerance "
         << fmt(options.resolution.tolerance) << "), mean " << fmt(res.meanDistance) << " mm";
    if (!res.withinTolerance)
    {
      report.warnings.push_back("the remeshed bone is up to " + fmt(res.hausdorff) +
        " mm from the repaired one, more than the tolerance " + fmt(options.resolution.tolerance) +
        " mm; use more vertices (TargetVertices) or a shorter TargetEdgeLength");
    }
  }
  report.log.push_back(line.str());

  AnatomyOptions ao = options.anatomy;
  ao.type = options.units.type;
  TriMesh reference;
  if (ao.sideReference)
  {
    // The reference in mm (automatic units for the same bone type), as the bone.
    reference = *ao.sideReference;
    try
    {
      requireValidSurface(reference, "PrepareBone Reference");
      UnitOptions uo;
      uo.type = options.units.type;
      uo.genericRange = options.units.genericRange;
      const UnitDecision ud = convertUnits(reference, uo);
      report.log.push_back("reference: units " + ud.unit + ", x" + fmt(ud.scale));
    }
    catch (const InputError& e)
    {
      throw InputError(std::string("PrepareBone: the Reference input (used to tell the side): ") +
        e.what() + ". Give a bone surface of the same type in mm, m, cm or um (for example "
        "another PrepareBone output or an atlas mean)");
    }
    ao.sideReference = &reference;
  }
  reportProgress(progress, 0.92);
  report.anatomy = detectAnatomy(m, ao, filledCuts, sub(0.92, 0.99));
  const Anatomy& an = report.anatomy;
  line.str("");
  line << "anatomy: " << boneTypeName(ao.type) << (an.partial ? " (partial)" : "") << ", length "
       << fmt(an.length) << " mm along its " << an.axisMethod << "; distal end: " << an.distalMethod
       << " (" << an.distalReason << "); side: " << boneSideName(an.side) << " ("
       << an.sideMethod << ")";
  report.log.push_back(line.str());
  if (an.sideCompared && ao.side != BoneSide::Unknown)
  {
    const SideDecision& sd = an.sideDecision;
    if (sd.determined && sd.side != ao.side)
    {
      report.warnings.push_back(std::string("the given Side is ") + boneSideName(ao.side) +
        " but the Reference says " + boneSideName(sd.side) + ": " + sd.method +
        "; the given side is kept. Check Side, ReferenceSide and the Reference bone");
    }
    else
    {
      report.log.push_back("side check against the Reference: " + sd.method);
    }
  }
  else if (an.sideCompared && !an.sideDecision.determined)
  {
    report.warnings.push_back("the side is not known: " + an.sideDecision.method);
  }
  if (!an.distalKnown)
  {
    report.warnings.push_back("the distal end is not known: " + an.distalReason);
  }
  const LengthRange range = expectedLength(ao.type, options.units.genericRange);
  if (!an.partial && (an.length < range.min || an.length > range.max))
  {
    report.warnings.push_back("the bone is " + fmt(an.length) + " mm long, outside the expected " +
      boneTypeName(ao.type) + " length " + fmt(range.min) + " to " + fmt(range.max) + " mm");
  }

  const SurfaceReport s = analyseSurface(m);
  report.points = s.points;
  report.triangles = s.triangles;
  report.boundaryEdges = s.boundaryEdges;
  report.nonManifoldEdges = s.nonManifoldEdges;
  report.inconsistentEdges = s.inconsistentEdges;
  report.area = s.area;
  report.volume = s.signedVolume;
  report.closed = s.closed();
  line.str("");
  line << "output: " << s.points << " vertices, " << s.triangles << " triangles, "
       << (s.closed() ? "closed" : "open (" + std::to_string(s.boundaryEdges) + " boundary edges)")
       << ", area " << fmt(s.area) << " mm^2" << (s.closed() ? ", volume " + fmt(s.signedVolume) + " mm^3" : "");
  report.log.push_back(line.str());
  if (!s.manifold() || !s.consistentlyOriented())
  {
    throw AlgorithmError("PrepareBone: the prepared bone still has " + std::to_string(s.nonManifoldEdges) +
      " non-manifold and " + std::to_string(s.inconsistentEdges) + " inconsistently oriented "
      "edges; please report this mesh");
  }
  reportProgress(progress, 1.0);
  return m;
}

} // namespace ligament
