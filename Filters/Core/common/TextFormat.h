// Numbers in messages: fixed notation with a given number of decimals (mm, degrees, %); the
// current time as ISO 8601 text (model build times).
#pragma once

#include <chrono>
#include <ctime>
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

/// `s` with the XML special characters & < > " escaped (attribute values and text).
inline std::string xmlEscape(const std::string& s)
{
  std::string o;
  for (char c : s)
  {
    switch (c)
    {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

/// Current UTC time as ISO 8601, e.g. "2026-12-17T01:40:00Z" (ShapeModel::buildTime, the
/// build times of Statismo files).
inline std::string isoTimeNow()
{
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

} // namespace ligament
