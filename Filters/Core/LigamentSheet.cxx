#include "LigamentSheet.h"

#include "BoneAxis.h"
#include "MeshChecks.h"
#include "SpatialSearch.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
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

namespace
{

struct ContactLine
{
  std::vector<Vec3> points;
  std::vector<int> vertexIds;
};

/// Steps 2-3 for one bone: sample the segment from `from` to `to`, project every sample onto
/// the bone, and snap it to the nearest bone vertex not already taken by this line.
ContactLine sampleContactLine(
  const Bone& bone, const Vec3& from, const Vec3& to, int samples, bool snap)
{
  ContactLine line;
  const double spacing = (to - from).norm() / (samples - 1);
  std::set<int> used;
  for (int i = 0; i < samples; ++i)
  {
    const double s = static_cast<double>(i) / (samples - 1);
    const Vec3 sample = (1 - s) * from + s * to;
    const Vec3 onBone = bone.surface().closest(sample).point;
    if (!snap)
    {
      line.points.push_back(onBone);
      line.vertexIds.push_back(-1);
      continue;
    }
    int chosen = -1;
    for (int id : bone.vertices().kNearest(onBone, 8))
    {
      if (!used.count(id))
      {
        chosen = id;
        break;
      }
    }
    const double limit = std::max(1.0, 1.5 * spacing);
    if (chosen < 0 || (bone.mesh().points[chosen] - onBone).norm() > limit)
    {
      std::ostringstream os;
      os << "LigamentSheet: " << bone.name() << " is too coarse for " << samples
         << " intra-bone samples over " << (to - from).norm() << " mm (sample spacing "
         << spacing << " mm): no distinct bone vertex within " << limit
         << " mm of sample " << i << ". Refine the bone mesh (for example Loop Subdivision "
         << "or PrepareBone to about 3,000 vertices), lower IntraBoneSamples, or turn "
         << "SnapToBoneVertices off";
      throw InputError(os.str());
    }
    used.insert(chosen);
    line.points.push_back(bone.mesh().points[chosen]);
    line.vertexIds.push_back(chosen);
  }
  return line;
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
  if ((c.a2 - c.a1).norm() < 1e-6 || (c.b2 - c.b1).norm() < 1e-6)
  {
    throw InputError("LigamentSheet: the two end vertices on a bone coincide (" +
      opt.cornerLabels[0] + "/" + opt.cornerLabels[1] + " or " + opt.cornerLabels[2] + "/" +
      opt.cornerLabels[3] + "); the ligament needs a width");
  }

  LigamentSheetResult res;
  res.warnings = boneA.warnings();
  res.warnings.insert(res.warnings.end(), boneB.warnings().begin(), boneB.warnings().end());

  // Steps 2-3: contact lines on both bones.
  const ContactLine la = sampleContactLine(boneA, c.a1, c.a2, nI, opt.snapToBoneVertices);
  const ContactLine lb = sampleContactLine(boneB, c.b1, c.b2, nI, opt.snapToBoneVertices);

  // The free (inter-bone) segments must not run through either bone: landmarks on the far
  // side of a bone, or bones in different frames, show up here.
  for (int i = 0; i < nI; ++i)
  {
    const double len = (lb.points[i] - la.points[i]).norm();
    if (len < 1e-6)
    {
      throw InputError("LigamentSheet: a contact point on " + boneA.name() + " coincides with one on " +
        boneB.name() + "; the bones touch or overlap where the ligament should span");
    }
    const double tol = std::min(0.5, 0.1 * len);
    for (const Bone* bone : { &boneA, &boneB })
    {
      if (bone->surface().segmentCrosses(la.points[i], lb.points[i], tol))
      {
        std::ostringstream os;
        os << "LigamentSheet: the ligament " << opt.name << " would pass through "
           << bone->name() << " (between its contact points number " << i
           << "). The landmarks " << opt.cornerLabels[0] << ", " << opt.cornerLabels[1]
           << ", " << opt.cornerLabels[2] << ", " << opt.cornerLabels[3]
           << " should lie on the borders of the bones that face each other";
        throw InputError(os.str());
      }
    }
  }

  // Step 4: grid vertices, interpolated between the contact lines. Vertex (i, j) has index
  // j * nI + i; row j = 0 lies on bone A, row nJ - 1 on bone B.
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  SM sm;
  std::vector<SM::Vertex_index> vid(static_cast<std::size_t>(nI * nJ));
  res.boneContact.assign(vid.size(), 0);
  res.boneVertexId.assign(vid.size(), -1);
  for (int j = 0; j < nJ; ++j)
  {
    const double v = static_cast<double>(j) / (nJ - 1);
    for (int i = 0; i < nI; ++i)
    {
      const Vec3 p = (1 - v) * la.points[i] + v * lb.points[i];
      const std::size_t k = static_cast<std::size_t>(j * nI + i);
      vid[k] = sm.add_vertex(K::Point_3(p.x(), p.y(), p.z()));
      if (j == 0)
      {
        res.boneContact[k] = 1;
        res.boneVertexId[k] = la.vertexIds[i];
      }
      else if (j == nJ - 1)
      {
        res.boneContact[k] = 2;
        res.boneVertexId[k] = lb.vertexIds[i];
      }
      else
      {
        for (const Bone* bone : { &boneA, &boneB })
        {
          if (bone->contains(p, 1e-3))
          {
            throw InputError("LigamentSheet: an interior vertex of ligament " + opt.name +
              " lies inside " + bone->name() +
              "; the landmarks should lie on the borders of the bones that face each other");
          }
        }
      }
    }
  }
  // Step 5: quads (consistently oriented by construction) triangulated by CGAL.
  for (int j = 0; j + 1 < nJ; ++j)
  {
    for (int i = 0; i + 1 < nI; ++i)
    {
      const auto f = sm.add_face(vid[j * nI + i], vid[j * nI + i + 1], vid[(j + 1) * nI + i + 1],
        vid[(j + 1) * nI + i]);
      if (f == SM::null_face())
      {
        throw AlgorithmError("LigamentSheet: could not build the sheet's halfedge structure");
      }
    }
  }
  CGAL::Polygon_mesh_processing::triangulate_faces(sm);

  res.sheet.points.resize(vid.size());
  for (std::size_t k = 0; k < vid.size(); ++k)
  {
    const auto& p = sm.point(vid[k]);
    res.sheet.points[k] = Vec3(p.x(), p.y(), p.z());
  }
  const Vec3 quadNormal = (c.a2 - c.a1).cross(c.b1 - c.a1) + (c.b2 - c.b1).cross(c.b1 - c.a1);
  for (const auto f : sm.faces())
  {
    std::array<int, 3> tri{};
    int n = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
    {
      tri[static_cast<std::size_t>(n++)] = static_cast<int>(v.idx());
    }
    const Vec3 e =
      (res.sheet.points[tri[1]] - res.sheet.points[tri[0]])
        .cross(res.sheet.points[tri[2]] - res.sheet.points[tri[0]]);
    if (!(e.norm() > 1e-12) || e.dot(quadNormal) <= 0)
    {
      throw InputError("LigamentSheet: the sheet of " + opt.name +
        " folds over itself (the snapped contact vertices zig-zag): the bone mesh is too coarse or "
        "irregular for the sampling. Refine the bones or lower IntraBoneSamples");
    }
    res.sheet.triangles.push_back(tri);
  }

  res.widthA = (la.points.front() - la.points.back()).norm();
  res.widthB = (lb.points.front() - lb.points.back()).norm();
  double sum = 0;
  for (int i = 0; i < nI; ++i)
  {
    sum += (lb.points[i] - la.points[i]).norm();
  }
  res.length = sum / nI;
  return res;
}

} // namespace ligament
