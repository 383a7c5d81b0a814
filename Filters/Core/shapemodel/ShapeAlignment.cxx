#include "ShapeAlignment.h"

#include "RigidAlignment.h"

namespace ligament
{

RigidMotion rigidMotion(const Eigen::Matrix4d& t)
{
  RigidMotion m;
  m.rotation = t.topLeftCorner<3, 3>();
  m.translation = t.topRightCorner<3, 1>();
  return m;
}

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
  return rigidMotion(landmarkTransform(moving, fixed, false, false, "rigid landmark alignment"));
}

} // namespace ligament
