#include "ShapeAlignment.h"

#include "RigidAlignment.h"

namespace ligament
{

namespace
{
RigidMotion motionOf(const Eigen::Matrix4d& t)
{
  RigidMotion m;
  m.rotation = t.topLeftCorner<3, 3>();
  m.translation = t.topRightCorner<3, 1>();
  return m;
}
} // namespace

TriMesh transformed(const TriMesh& mesh, const RigidMotion& m)
{
  TriMesh out = mesh;
  out.points = transformed(mesh.points, m);
  return out;
}

std::vector<Vec3> transformed(const std::vector<Vec3>& points, const RigidMotion& m)
{
  std::vector<Vec3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = m.apply(points[i]);
  return out;
}

RigidMotion alignPoints(const std::vector<Vec3>& moving, const std::vector<Vec3>& fixed)
{
  return motionOf(landmarkTransform(moving, fixed, false, false, "rigid landmark alignment"));
}

RigidAlignmentReport alignRigidly(const TriMesh& moving, const TriMesh& fixed,
  const RigidMotion* initial, int threads, const AlignmentLandmarks* landmarks)
{
  // The RigidAlign filter's algorithm (principal-axis candidates, point-to-plane ICP); with a
  // start, ICP refines it alone; with landmarks, landmark-weighted ICP from their fit.
  RigidAlignmentOptions opt;
  opt.threads = threads;
  RigidMotion start;
  if (landmarks)
  {
    opt.movingLandmarks = landmarks->moving;
    opt.fixedLandmarks = landmarks->fixed;
    opt.landmarkWeight = landmarks->weight;
    opt.usePrincipalAxes = false;
  }
  else if (initial)
  {
    start = *initial;
    opt.usePrincipalAxes = false;
  }
  const RigidAlignmentResult r = alignRigid(transformed(moving, start), fixed, opt);
  RigidAlignmentReport report;
  report.motion = motionOf(r.transform).after(start);
  report.rmsDistance = r.rmsDistanceAll;
  report.landmarkRms = r.finalLandmarkRms;
  return report;
}

} // namespace ligament
