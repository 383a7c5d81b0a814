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

  LigamentSheetResult res;
  res.warnings = boneA.warnings();
  res.warnings.insert(res.warnings.end(), boneB.warnings().begin(), boneB.warnings().end());

  // Steps 2-3: contact lines on both bones.
  // Where a bone is coarser than the sampling, neighbouring samples would snap to the same
  // bone vertex (zero-area or sliver triangles, which TetGen turns into thousands of bad
  // tetrahedra): use fewer samples along the bones until each has a vertex of its own.
  int columns = nI;
  ContactLine la, lb;
  for (;; --columns)
  {
    la = sampleContactLine(boneA, c.a1, c.a2, columns, opt.snapToBoneVertices);
    lb = sampleContactLine(boneB, c.b1, c.b2, columns, opt.snapToBoneVertices);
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
         << "3,000 vertices) or turn SnapToBoneVertices off";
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
  res.intraBoneSamples = columns;

  // The free (inter-bone) segments must not run through either bone: landmarks on the far
  // side of a bone, or bones in different frames, show up here.
  for (int i = 0; i < columns; ++i)
  {
    const double len = (lb.contact[i] - la.contact[i]).norm();
    if (len < 1e-6)
    {
      throw InputError("LigamentSheet: a contact point on " + boneA.name() +
        " coincides with one on " + boneB.name() +
        "; the bones touch or overlap where the ligament should span");
    }
    const double tol = std::min(0.5, 0.1 * len);
    for (const Bone* bone : { &boneA, &boneB })
    {
      if (bone->surface().segmentCrosses(la.contact[i], lb.contact[i], tol))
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
        if (bone->contains(p, 1e-3))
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
  const Vec3 quadNormal = (c.a2 - c.a1).cross(c.b1 - c.a1) + (c.b2 - c.b1).cross(c.b1 - c.a1);
  for (const auto f : sm.faces())
  {
    std::array<int, 3> tri{};
    int n = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
    {
      tri[static_cast<std::size_t>(n++)] = static_cast<int>(v.idx());
    }
    const Vec3 e = (res.sheet.points[tri[1]] - res.sheet.points[tri[0]])
                     .cross(res.sheet.points[tri[2]] - res.sheet.points[tri[0]]);
    if (!(e.norm() > 1e-12) || e.dot(quadNormal) <= 0)
    {
      throw InputError("LigamentSheet: the sheet of " + opt.name +
        " folds over itself (the snapped contact vertices zig-zag): the bone mesh is too "
        "coarse or irregular for the sampling. Refine the bones or lower IntraBoneSamples");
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

} // namespace ligament
