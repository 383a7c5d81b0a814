// Internal to LigamentCore (not installed, not included by public headers): strict JSON
// reading with nlohmann-json and error messages that name the file, line and column.
#pragma once

#include "Mesh.h" // InputError

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

namespace ligament
{
namespace jsontext
{

/// Shortest text that reads back as exactly `v` (std::to_chars), with negative zero written
/// "-0.0": JSON readers (nlohmann-json, Python's json) take "-0" for the integer 0.
inline std::string exactNumber(double v)
{
  if (v == 0.0 && std::signbit(v))
  {
    return "-0.0";
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Parses `text` (the contents of `path`) as one JSON document (RFC 8259: no NaN, no
/// Infinity, no comments, nothing after the document). Throws InputError
/// "landmark file PATH line L column C: invalid JSON: ..." with a hint when the file ends early
/// or holds NaN/Infinity; `expected` (may be empty) is appended, e.g. the expected layout.
inline nlohmann::json parse(
  const std::string& text, const std::string& path, const std::string& expected = "")
{
  try
  {
    return nlohmann::json::parse(text);
  }
  catch (const nlohmann::json::parse_error& e)
  {
    // e.byte: 1-based index of the last character read (the offending one).
    const std::size_t at = std::min<std::size_t>(e.byte ? e.byte - 1 : 0, text.size());
    const std::size_t line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    const std::size_t nl = at ? text.rfind('\n', at - 1) : std::string::npos;
    const std::size_t column = nl == std::string::npos ? at + 1 : at - nl;
    std::string what = e.what();
    const std::size_t colPos = what.find("column ");
    const std::size_t sep = colPos == std::string::npos ? std::string::npos : what.find(": ", colPos);
    if (sep != std::string::npos)
      what = what.substr(sep + 2); // drop "[json.exception...] parse error at line .., column ..: "
    // The token at the error: NaN / Infinity are not JSON numbers.
    std::size_t b = std::min(at, text.size()), f = b;
    auto tokenChar = [&](std::size_t i) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      return std::isalnum(c) || c == '-' || c == '+' || c == '.';
    };
    while (b > 0 && tokenChar(b - 1))
      --b;
    while (f < text.size() && tokenChar(f))
      ++f;
    std::string token = text.substr(b, f - b), low = token;
    std::transform(low.begin(), low.end(), low.begin(),
      [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (!low.empty() && (low[0] == '-' || low[0] == '+'))
      low.erase(0, 1);
    std::string hint;
    if (low.rfind("nan", 0) == 0 || low.rfind("inf", 0) == 0)
      hint = "; '" + token + "' is not a JSON number (NaN/Infinity): every landmark needs a "
                             "finite position (place the landmark, or remove it)";
    else if (what.find("unexpected end of input") != std::string::npos)
      hint = " (the file ends early: truncated?)";
    throw InputError("landmark file " + path + " line " + std::to_string(line) + " column " +
      std::to_string(column) + ": invalid JSON: " + what + hint + expected);
  }
  catch (const nlohmann::json::exception& e)
  {
    // out_of_range.406: a number too large for a double (e.g. 1e999).
    std::string what = e.what();
    const std::size_t sep = what.find("] ");
    if (sep != std::string::npos)
      what = what.substr(sep + 2);
    throw InputError("landmark file " + path + ": invalid JSON: " + what +
      " (out of range: not finite); every landmark needs a finite position" + expected);
  }
}

/// Short description of a JSON value's type, for error messages.
inline std::string typeName(const nlohmann::json& v)
{
  return v.type_name();
}

} // namespace jsontext
} // namespace ligament
