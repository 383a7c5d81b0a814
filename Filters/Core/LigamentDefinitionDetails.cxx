#include "LigamentDefinitionDetails.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

namespace ligament
{

namespace
{
using json = nlohmann::json;

/// A string entry of an object, or "" when it is absent or not a string (the validated
/// parse has checked the entries it needs).
std::string text(const json& obj, const char* key)
{
  const auto it = obj.find(key);
  return it != obj.end() && it->is_string() ? it->get<std::string>() : std::string();
}

const json& member(const json& obj, const char* key)
{
  static const json empty = json::object();
  const auto it = obj.find(key);
  return it != obj.end() && it->is_object() ? *it : empty;
}

std::string fileName(const std::string& path)
{
  const auto slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
} // namespace

LigamentDefinitionDetails parseLigamentDefinitionDetails(const std::string& fileText, const std::string& path)
{
  LigamentDefinitionDetails d;
  d.definition = parseLigamentDefinition(fileText, path); // validates; throws on any problem
  const json data = json::parse(fileText);
  d.formatVersion = data.value("format_version", 1);
  d.units = text(data, "units");
  d.percentOfLength = text(data, "percent_of_length");
  d.boneASuffix = text(member(member(data, "bones"), "BoneA"), "suffix");
  d.boneBSuffix = text(member(member(data, "bones"), "BoneB"), "suffix");
  for (const auto& [key, s] : member(data, "sources").items())
  {
    d.sources.push_back({ key, s.is_object() ? text(s, "citation") : std::string(),
      s.is_object() ? text(s, "doi") : std::string() });
  }
  const json& defaults = member(data, "defaults");
  d.defaultIntraBoneSamples = defaults.value("intra_bone_samples", 10);
  d.defaultInterBoneSamples = defaults.value("inter_bone_samples", 12);
  d.defaultThickness = defaults.value("thickness_mm", std::numeric_limits<double>::quiet_NaN());

  // Source keys must name an entry of sources (when the file has any), as in definition.py.
  auto source = [&](const json& obj, const char* key, const std::string& where) {
    const std::string s = text(obj, key);
    bool known = d.sources.empty() || s.empty();
    std::string list;
    for (const auto& src : d.sources)
    {
      known = known || src.key == s;
      list += (list.empty() ? "" : ", ") + src.key;
    }
    if (!known)
    {
      throw InputError(fileName(path) + ": " + where + "." + key + ": unknown source '" + s +
        "' (sources: " + list + ")");
    }
    return s;
  };
  const json& ligaments = data.at("ligaments");
  for (std::size_t i = 0; i < ligaments.size(); ++i)
  {
    const json& lr = ligaments[i];
    const std::string w = "ligaments[" + std::to_string(i) + "]";
    LigamentSpecDetails l;
    l.mode = text(lr, "end_point_mode");
    const json& lms = lr.at("landmarks");
    for (std::size_t k = 0; k < lms.size(); ++k)
    {
      const json& m = lms[k];
      l.landmarks.push_back({ text(m, "role"), text(m, "label"), text(m, "bone"),
        m.value("percent_of_length", 0.0),
        source(m, "source", w + ".landmarks[" + std::to_string(k) + "]"), text(m, "note") });
    }
    l.widthSource = source(lr, "width_source", w);
    l.thicknessSource = source(lr, "thickness_source", w);
    l.samplesSource = source(lr, "samples_source", w);
    l.widthNote = text(lr, "width_note");
    l.thicknessNote = text(lr, "thickness_note");
    l.samplesNote = text(lr, "samples_note");
    d.ligaments.push_back(l);
  }
  return d;
}

LigamentDefinitionDetails readLigamentDefinitionDetails(const std::string& path)
{
  readLigamentDefinition(path); // the file's and the format's errors, with its messages
  std::ifstream in(path, std::ios::binary);
  return parseLigamentDefinitionDetails(
    std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()), path);
}

} // namespace ligament
