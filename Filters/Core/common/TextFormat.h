// Numbers in messages: fixed notation with a given number of decimals (mm, degrees, %).
#pragma once

#include <sstream>
#include <string>

namespace ligament
{

/// `v` in fixed notation with `precision` decimals, e.g. fixedText(2.345, 1) == "2.3".
inline std::string fixedText(double v, int precision = 1)
{
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << v;
  return os.str();
}

} // namespace ligament
