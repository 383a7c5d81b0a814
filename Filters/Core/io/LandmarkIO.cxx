#include "LandmarkIO.h"

#include "AtomicFile.h"
#include "TextFormat.h"

#include "ShapeModel.h"
#include "JsonText.h"
#include "StatismoIO.h"

#include <expat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <type_traits>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ligament
{
namespace
{

const char* const kSupported =
  "supported landmark files: .mrk.json (3D Slicer markups), .fcsv (Slicer fiducial CSV), "
  ".json (Scalismo landmarks), .pp (MeshLab picked points), .csv (label,x,y,z)";

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string trim(const std::string& s)
{
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
    ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])))
    --e;
  return s.substr(b, e - b);
}

std::string readText(const std::string& path)
{
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("landmark file " + path + " not found (" + std::strerror(errno) +
      "): check the file name");
  if (!S_ISREG(st.st_mode))
    throw InputError("landmark file " + path + " is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("cannot open landmark file " + path + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0)
    text.erase(0, 3); // UTF-8 byte order mark (Windows editors)
  if (trim(text).empty())
    throw InputError("landmark file " + path + " is empty: save the landmarks again (" +
      std::string(kSupported) + ")");
  return text;
}

/// A coordinate as text: a plain decimal number (the same grammar as the Python reader).
double parseNumber(const std::string& text, const std::string& where)
{
  static const std::regex number(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  const std::string t = trim(text);
  const std::string l = lower(t);
  if (l == "nan" || l == "+nan" || l == "-nan")
    throw InputError(where + ": coordinate is NaN; every landmark needs a finite position "
                             "(place the landmark, or remove it)");
  if (!std::regex_match(t, number))
    throw InputError(where + ": '" + t + "' is not a number; coordinates are decimal numbers in mm");
  const double v = std::strtod(t.c_str(), nullptr);
  if (!std::isfinite(v))
    throw InputError(where + ": coordinate '" + t + "' is out of range (not finite)");
  return v;
}

// ---------------------------------------------------------------------------------------
// CSV (RFC 4180 quoting) for .csv and .fcsv

std::vector<std::string> splitCsv(const std::string& line, const std::string& where)
{
  std::vector<std::string> out;
  std::string field;
  bool quoted = false, wasQuoted = false;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (quoted)
    {
      if (c == '"')
      {
        if (i + 1 < line.size() && line[i + 1] == '"')
        {
          field += '"';
          ++i;
        }
        else
          quoted = false;
      }
      else
        field += c;
    }
    else if (c == '"' && trim(field).empty())
    {
      quoted = wasQuoted = true;
      field.clear();
    }
    else if (c == ',')
    {
      out.push_back(wasQuoted ? field : trim(field));
      field.clear();
      wasQuoted = false;
    }
    else if (wasQuoted && !std::isspace(static_cast<unsigned char>(c)))
      throw InputError(where + ": text after a closing quote");
    else
      field += c;
  }
  if (quoted)
    throw InputError(where + ": unterminated quote");
  out.push_back(wasQuoted ? field : trim(field));
  return out;
}

std::string csvField(const std::string& s)
{
  if (s.find_first_of(",\"") == std::string::npos)
    return s;
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"')
      out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> lines(const std::string& text)
{
  std::vector<std::string> out;
  std::string cur;
  for (char c : text)
  {
    if (c == '\n')
    {
      if (!cur.empty() && cur.back() == '\r')
        cur.pop_back();
      out.push_back(cur);
      cur.clear();
    }
    else
      cur += c;
  }
  if (!cur.empty())
  {
    if (cur.back() == '\r')
      cur.pop_back();
    out.push_back(cur);
  }
  return out;
}

std::vector<Landmark> readCsv(const std::string& path)
{
  const std::vector<std::string> ls = lines(readText(path));
  std::size_t first = 0;
  while (first < ls.size() && trim(ls[first]).empty())
    ++first;
  const std::string where0 = "landmark file " + path + " line " + std::to_string(first + 1);
  std::vector<std::string> header = splitCsv(ls[first], where0);
  for (auto& h : header)
    h = lower(h);
  if (header != std::vector<std::string>{ "label", "x", "y", "z" })
    throw InputError(where0 + ": the first line must be the header label,x,y,z (CSV "
                              "landmarks: one line label,x,y,z per landmark, in mm)");
  std::vector<Landmark> out;
  for (std::size_t i = first + 1; i < ls.size(); ++i)
  {
    if (trim(ls[i]).empty())
      continue;
    const std::string where = "landmark file " + path + " line " + std::to_string(i + 1);
    const std::vector<std::string> f = splitCsv(ls[i], where);
    if (f.size() != 4)
      throw InputError(where + ": " + std::to_string(f.size()) +
        " fields, expected 4 (label,x,y,z)");
    Landmark l;
    l.label = f[0];
    if (l.label.empty())
      throw InputError(where + ": empty label; every landmark needs a name");
    static const char* axis[3] = { "x", "y", "z" };
    for (int d = 0; d < 3; ++d)
      l.position[d] = parseNumber(f[static_cast<std::size_t>(d) + 1], where + " field " + axis[d]);
    out.push_back(l);
  }
  return out;
}

/// RAS or LPS from a Slicer coordinate system value (fcsv: also 0 = RAS, 1 = LPS).
bool isRas(const std::string& value, const std::string& where)
{
  const std::string v = lower(trim(value));
  if (v == "ras" || v == "0")
    return true;
  if (v == "lps" || v == "1")
    return false;
  throw InputError(where + ": coordinate system '" + trim(value) +
    "' is not supported; expected LPS or RAS");
}

std::vector<Landmark> readFcsv(const std::string& path)
{
  const std::vector<std::string> ls = lines(readText(path));
  bool ras = true; // Slicer 4.x files without the line are RAS
  std::map<std::string, std::size_t> col = { { "x", 1 }, { "y", 2 }, { "z", 3 }, { "label", 11 } };
  bool sawVersion = false;
  std::vector<Landmark> out;
  for (std::size_t i = 0; i < ls.size(); ++i)
  {
    const std::string where = "landmark file " + path + " line " + std::to_string(i + 1);
    const std::string t = trim(ls[i]);
    if (t.empty())
      continue;
    if (t[0] == '#')
    {
      const std::string body = trim(t.substr(1));
      const auto eq = body.find('=');
      if (eq == std::string::npos)
        continue;
      const std::string key = lower(trim(body.substr(0, eq)));
      const std::string value = trim(body.substr(eq + 1));
      if (key.rfind("markups fiducial file version", 0) == 0)
        sawVersion = true;
      else if (key == "coordinatesystem")
        ras = isRas(value, where);
      else if (key == "columns")
      {
        col.clear();
        const std::vector<std::string> names = splitCsv(value, where);
        for (std::size_t c = 0; c < names.size(); ++c)
          col[lower(names[c])] = c;
        for (const char* need : { "x", "y", "z", "label" })
          if (!col.count(need))
            throw InputError(where + ": the columns line lacks '" + need +
              "' (Slicer writes id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID)");
      }
      continue;
    }
    if (!sawVersion)
      throw InputError(where + ": not a Slicer fiducial file; it must start with "
                               "'# Markups fiducial file version = 4.x'");
    const std::vector<std::string> f = splitCsv(ls[i], where);
    const std::size_t need = std::max({ col["x"], col["y"], col["z"], col["label"] }) + 1;
    if (f.size() < need)
      throw InputError(where + ": " + std::to_string(f.size()) + " fields, expected at least " +
        std::to_string(need) + " (id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,...)");
    Landmark l;
    l.label = f[col["label"]];
    if (l.label.empty())
      throw InputError(where + ": empty label; every landmark needs a name");
    static const char* axis[3] = { "x", "y", "z" };
    for (int d = 0; d < 3; ++d)
      l.position[d] = parseNumber(f[col[axis[d]]], where + " field " + axis[d]);
    if (ras)
    {
      l.position[0] = -l.position[0];
      l.position[1] = -l.position[1];
    }
    out.push_back(l);
  }
  if (!sawVersion)
    throw InputError("landmark file " + path + ": no '# Markups fiducial file version' line; "
                                               "not a Slicer .fcsv file");
  return out;
}

const char* const kSlicerSchema = "https://raw.githubusercontent.com/slicer/slicer/master/"
                                  "Modules/Loadable/Markups/Resources/Schema/"
                                  "markups-schema-v1.0.3.json#";

std::vector<Landmark> readSlicerJson(const std::string& path)
{
  const std::string text = readText(path);
  const nlohmann::json doc = jsontext::parse(text, path);
  const std::string file = "landmark file " + path;
  const std::string expected =
    "; expected a Slicer markups file {\"markups\": [{\"coordinateSystem\": \"LPS\", "
    "\"controlPoints\": [{\"label\": ..., \"position\": [x, y, z]}, ...]}]}";
  if (!doc.is_object())
    throw InputError(file + ": the top level is not a JSON object" + expected);
  const auto markups = doc.find("markups");
  if (markups == doc.end() || !markups->is_array())
    throw InputError(file + ": no \"markups\" array" + expected);
  if (markups->empty())
    throw InputError(file + ": the \"markups\" array is empty; it holds no landmarks");
  std::vector<Landmark> out;
  for (std::size_t m = 0; m < markups->size(); ++m)
  {
    const nlohmann::json& mk = (*markups)[m];
    const std::string wm = file + " markups[" + std::to_string(m) + "]";
    if (!mk.is_object())
      throw InputError(wm + " is not an object" + expected);
    bool ras = false; // the schema's default is LPS
    if (const auto cs = mk.find("coordinateSystem"); cs != mk.end())
    {
      if (!cs->is_string())
        throw InputError(wm + ".coordinateSystem is not a string; expected \"LPS\" or \"RAS\"");
      ras = isRas(cs->get<std::string>(), wm + ".coordinateSystem");
    }
    if (const auto units = mk.find("coordinateUnits"); units != mk.end())
    {
      if (!units->is_string() || units->get<std::string>() != "mm")
        throw InputError(wm + ".coordinateUnits is not \"mm\"; LigamentModeling works in mm "
                              "and does not convert units: save the markups in mm");
    }
    const auto cps = mk.find("controlPoints");
    if (cps == mk.end() || !cps->is_array())
      throw InputError(wm + " has no \"controlPoints\" array" + expected);
    for (std::size_t i = 0; i < cps->size(); ++i)
    {
      const nlohmann::json& cp = (*cps)[i];
      const std::string wc = wm + ".controlPoints[" + std::to_string(i) + "]";
      if (!cp.is_object())
        throw InputError(wc + " is not an object" + expected);
      const auto label = cp.find("label");
      if (label == cp.end() || !label->is_string())
        throw InputError(wc + " has no string \"label\"; name every control point");
      Landmark l;
      l.label = label->get<std::string>();
      const auto pos = cp.find("position");
      if (pos == cp.end())
        throw InputError(wc + " ('" + l.label + "') has no \"position\"; place the point "
                                                "in Slicer or remove it");
      if (!pos->is_array() || pos->size() != 3)
        throw InputError(wc + ".position ('" + l.label + "') is not an array of 3 numbers");
      for (int d = 0; d < 3; ++d)
      {
        const nlohmann::json& c = (*pos)[static_cast<std::size_t>(d)];
        if (!c.is_number())
          throw InputError(wc + ".position[" + std::to_string(d) + "] ('" + l.label +
            "') is not a number");
        l.position[d] = c.get<double>();
      }
      if (ras)
      {
        l.position[0] = -l.position[0];
        l.position[1] = -l.position[1];
      }
      out.push_back(l);
    }
  }
  return out;
}

std::string jsonString(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"' || c == '\\')
    {
      out += '\\';
      out += c;
    }
    else
      out += c; // control characters are refused by validateLandmarks
  }
  return out + "\"";
}

// ---------------------------------------------------------------------------------------
// MeshLab .pp files: XML read with expat into a small element tree (names, attributes, line).

struct XElement
{
  std::string name;
  std::vector<std::pair<std::string, std::string>> attrs;
  std::vector<XElement> children;
  std::size_t line = 0;
  const std::string* attr(const std::string& n) const
  {
    for (const auto& a : attrs)
      if (a.first == n)
        return &a.second;
    return nullptr;
  }
};

/// Parses `text` (the contents of `file`) with expat. Throws InputError
/// "landmark file FILE line L column C: invalid XML: <expat's message>" with the unclosed or
/// mismatched element and a hint when the file ends early.
XElement parseXml(const std::string& text, const std::string& file)
{
  struct State
  {
    XElement root;
    std::vector<XElement*> open; // the elements not yet closed, outermost first
    XML_Parser parser = nullptr;
  } st;
  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(
    XML_ParserCreate(nullptr), &XML_ParserFree);
  if (!parser)
    throw InputError("reading landmark file " + file + ": out of memory (XML parser)");
  st.parser = parser.get();
  XML_SetUserData(parser.get(), &st);
  XML_SetElementHandler(
    parser.get(),
    [](void* data, const XML_Char* name, const XML_Char** atts) {
      State& s = *static_cast<State*>(data);
      XElement el;
      el.name = name;
      el.line = static_cast<std::size_t>(XML_GetCurrentLineNumber(s.parser));
      for (std::size_t i = 0; atts[i]; i += 2)
        el.attrs.emplace_back(atts[i], atts[i + 1]);
      if (s.open.empty())
      {
        s.root = std::move(el);
        s.open.push_back(&s.root);
      }
      else
      {
        XElement& parent = *s.open.back();
        parent.children.push_back(std::move(el));
        s.open.push_back(&parent.children.back());
      }
    },
    [](void* data, const XML_Char*) { static_cast<State*>(data)->open.pop_back(); });
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError("landmark file " + file + " is too large for a picked-points file");
  if (XML_Parse(parser.get(), text.data(), static_cast<int>(text.size()), /*isFinal=*/1) ==
    XML_STATUS_ERROR)
  {
    const XML_Error code = XML_GetErrorCode(parser.get());
    std::string what = XML_ErrorString(code);
    if (code == XML_ERROR_TAG_MISMATCH && !st.open.empty())
    {
      // expat stops in the end tag that does not match: take its name from the text.
      const XML_Index at = XML_GetCurrentByteIndex(parser.get());
      std::string closing = "...";
      const std::size_t lt =
        at < 0 ? std::string::npos : text.rfind("</", static_cast<std::size_t>(at));
      if (lt != std::string::npos && static_cast<std::size_t>(at) - lt <= 2)
      {
        std::size_t e = lt + 2;
        while (e < text.size() && text[e] != '>' && !std::isspace(static_cast<unsigned char>(text[e])))
          ++e;
        closing = text.substr(lt + 2, e - lt - 2);
      }
      what += ": </" + closing + "> closes <" + st.open.back()->name + ">";
    }
    const bool early = code == XML_ERROR_NO_ELEMENTS || code == XML_ERROR_UNCLOSED_TOKEN ||
      code == XML_ERROR_PARTIAL_CHAR || code == XML_ERROR_UNCLOSED_CDATA_SECTION;
    if (early && !st.open.empty())
      what += ": missing </" + st.open.back()->name + ">";
    throw InputError("landmark file " + file + " line " +
      std::to_string(XML_GetCurrentLineNumber(parser.get())) + " column " +
      std::to_string(XML_GetCurrentColumnNumber(parser.get()) + 1) + ": invalid XML: " + what +
      (early ? " (the file ends early: truncated?)" : ""));
  }
  return st.root;
}

std::vector<Landmark> readPP(const std::string& path)
{
  const std::string text = readText(path);
  const XElement root = parseXml(text, path);
  const std::string file = "landmark file " + path;
  if (root.name != "PickedPoints")
    throw InputError(file + ": the root element is <" + root.name +
      ">, expected <PickedPoints> (MeshLab picked points)");
  std::vector<Landmark> out;
  for (const XElement& p : root.children)
  {
    if (p.name != "point")
      continue;
    const std::string where = file + " line " + std::to_string(p.line) + " <point>";
    const std::string* name = p.attr("name");
    if (!name)
      throw InputError(where + " has no name attribute; name every picked point");
    const std::string* active = p.attr("active");
    if (active && trim(*active) == "0")
      continue; // unticked in MeshLab's PickPoints: not used
    Landmark l;
    l.label = *name;
    static const char* axis[3] = { "x", "y", "z" };
    for (int d = 0; d < 3; ++d)
    {
      const std::string* v = p.attr(axis[d]);
      if (!v)
        throw InputError(where + " ('" + *name + "') has no " + axis[d] + " attribute");
      l.position[d] = parseNumber(*v, where + " ('" + *name + "') attribute " + axis[d]);
    }
    out.push_back(l);
  }
  return out;
}

std::vector<Landmark> readScalismo(const std::string& path)
{
  readText(path); // existence, emptiness
  std::vector<Landmark> out;
  for (const ModelLandmark& m : readLandmarksJson(path))
  {
    if (!m.position.allFinite())
      throw InputError("landmark file " + path + ": landmark '" + m.label +
        "' has a NaN or infinite coordinate; every landmark needs a finite position");
    out.push_back({ m.label, m.position });
  }
  return out;
}

} // namespace

// =========================================================================================

std::string formatExact(double v)
{
  return jsontext::exactNumber(v);
}

LandmarkFormat landmarkFormatFromPath(const std::string& path)
{
  const std::string l = lower(path);
  if (endsWith(l, ".mrk.json"))
    return LandmarkFormat::SlicerJson;
  if (endsWith(l, ".fcsv"))
    return LandmarkFormat::SlicerFcsv;
  if (endsWith(l, ".json"))
    return LandmarkFormat::ScalismoJson;
  if (endsWith(l, ".pp"))
    return LandmarkFormat::MeshLabPP;
  if (endsWith(l, ".csv"))
    return LandmarkFormat::Csv;
  throw InputError("landmark file " + path + ": unknown extension; " + kSupported);
}

std::string landmarkFormatName(LandmarkFormat f)
{
  switch (f)
  {
    case LandmarkFormat::SlicerJson: return "Slicer markups JSON";
    case LandmarkFormat::SlicerFcsv: return "Slicer fiducial CSV";
    case LandmarkFormat::ScalismoJson: return "Scalismo landmark JSON";
    case LandmarkFormat::MeshLabPP: return "MeshLab picked points";
    case LandmarkFormat::Csv: return "CSV label,x,y,z";
  }
  return "?";
}

void validateLandmarks(const std::vector<Landmark>& landmarks, const std::string& what)
{
  if (landmarks.empty())
    throw InputError(what + " holds no landmarks; place at least one");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < landmarks.size(); ++i)
  {
    const Landmark& l = landmarks[i];
    if (l.label.empty())
      throw InputError(what + ": landmark " + std::to_string(i) + " has an empty label");
    if (std::isspace(static_cast<unsigned char>(l.label.front())) ||
      std::isspace(static_cast<unsigned char>(l.label.back())))
      throw InputError(what + ": label '" + l.label +
        "' starts or ends with white space; remove it");
    for (char c : l.label)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        throw InputError(what + ": label '" + l.label +
          "' contains a control character (new line, tab ...); rename the landmark");
    if (!seen.insert(l.label).second)
      throw InputError(what + ": the label '" + l.label +
        "' appears more than once; landmark labels must be unique (rename or remove one)");
    if (!l.position.allFinite())
      throw InputError(what + ": landmark '" + l.label +
        "' has a NaN or infinite coordinate; every landmark needs a finite position");
  }
}

std::vector<Landmark> readLandmarks(const std::string& path)
{
  return readLandmarks(path, landmarkFormatFromPath(path));
}

std::vector<Landmark> readLandmarks(const std::string& path, LandmarkFormat format)
{
  std::vector<Landmark> out;
  switch (format)
  {
    case LandmarkFormat::SlicerJson: out = readSlicerJson(path); break;
    case LandmarkFormat::SlicerFcsv: out = readFcsv(path); break;
    case LandmarkFormat::ScalismoJson: out = readScalismo(path); break;
    case LandmarkFormat::MeshLabPP: out = readPP(path); break;
    case LandmarkFormat::Csv: out = readCsv(path); break;
  }
  validateLandmarks(out, "landmark file " + path + " (" + landmarkFormatName(format) + ")");
  return out;
}

void writeLandmarks(const std::string& path, const std::vector<Landmark>& landmarks)
{
  writeLandmarks(path, landmarks, landmarkFormatFromPath(path));
}

void writeLandmarks(
  const std::string& path, const std::vector<Landmark>& landmarks, LandmarkFormat format)
{
  validateLandmarks(landmarks, "landmarks to write to " + path);
  std::ostringstream out;
  switch (format)
  {
    case LandmarkFormat::ScalismoJson:
    {
      std::vector<ModelLandmark> ml;
      for (const Landmark& l : landmarks)
      {
        ModelLandmark m;
        m.label = l.label;
        m.position = l.position;
        ml.push_back(m);
      }
      writeLandmarksJson(ml, path, /*exactDoubles=*/true);
      return;
    }
    case LandmarkFormat::SlicerJson:
      out << "{\n\"@schema\": \"" << kSlicerSchema << "\",\n\"markups\": [\n {\n"
          << "  \"type\": \"Fiducial\",\n  \"coordinateSystem\": \"LPS\",\n"
          << "  \"coordinateUnits\": \"mm\",\n  \"controlPoints\": [";
      for (std::size_t i = 0; i < landmarks.size(); ++i)
      {
        const Landmark& l = landmarks[i];
        out << (i ? ",\n" : "\n") << "   {\"id\": \"" << i + 1 << "\", \"label\": "
            << jsonString(l.label) << ", \"position\": [" << formatExact(l.position[0]) << ", "
            << formatExact(l.position[1]) << ", " << formatExact(l.position[2])
            << "], \"positionStatus\": \"defined\"}";
      }
      out << "\n  ]\n }\n]\n}\n";
      break;
    case LandmarkFormat::SlicerFcsv:
      out << "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
          << "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
      for (std::size_t i = 0; i < landmarks.size(); ++i)
      {
        const Landmark& l = landmarks[i];
        out << i + 1 << "," << formatExact(l.position[0]) << "," << formatExact(l.position[1])
            << "," << formatExact(l.position[2]) << ",0,0,0,1,1,1,0," << csvField(l.label)
            << ",,\n";
      }
      break;
    case LandmarkFormat::MeshLabPP:
      out << "<!DOCTYPE PickedPoints>\n<PickedPoints>\n <DocumentData>\n"
          << "  <DataFileName name=\"\"/>\n  <templateName name=\"\"/>\n </DocumentData>\n";
      for (const Landmark& l : landmarks)
        out << " <point x=\"" << formatExact(l.position[0]) << "\" y=\""
            << formatExact(l.position[1]) << "\" z=\"" << formatExact(l.position[2])
            << "\" active=\"1\" name=\"" << xmlEscape(l.label) << "\"/>\n";
      out << "</PickedPoints>\n";
      break;
    case LandmarkFormat::Csv:
      out << "label,x,y,z\n";
      for (const Landmark& l : landmarks)
        out << csvField(l.label) << "," << formatExact(l.position[0]) << ","
            << formatExact(l.position[1]) << "," << formatExact(l.position[2]) << "\n";
      break;
  }
  writeTextAtomically(path, "writing landmark file", out.str());
}

bool isLandmarkFile(const std::string& path)
{
  try
  {
    readLandmarks(path);
    return true;
  }
  catch (...)
  {
    return false;
  }
}

} // namespace ligament
