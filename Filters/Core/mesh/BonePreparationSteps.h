// Private helpers shared by the steps of bone preparation (BoneRepair.cxx, BoneAnatomy.cxx,
// BonePreparation.cxx). Not part of the public core API.
#pragma once

#include "Mesh.h"

#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ligament
{
namespace bone_detail
{

/// A number in messages: `precision` significant digits.
inline std::string fmt(double v, int precision = 4)
{
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

/// Extent of the points along a unit direction.
inline std::pair<double, double> extentAlong(const std::vector<Vec3>& pts, const Vec3& axis)
{
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (const auto& p : pts)
  {
    const double s = p.dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return { lo, hi };
}

inline void reportProgress(const ProgressFn& p, double f)
{
  if (p)
  {
    p(f);
  }
}

} // namespace bone_detail
} // namespace ligament
