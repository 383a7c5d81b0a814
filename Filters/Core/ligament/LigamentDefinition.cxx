#include "LigamentDefinition.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

namespace ligament
{

namespace
{
using json = nlohmann::json;

struct Checker
{
  std::string source; // file name for messages

  [[noreturn]] void fail(const std::string& where, const std::string& message) const
  {
    throw InputError(source + ": " + where + ": " + message);
  }

  static std::string join(const std::string& where, const std::string& key)
  {
    return where.empty() ? key : where + "." + key;
  }

  const json* find(const json& obj, const std::string& key, const std::string& where, bool required) const
  {
    if (!obj.is_object())
      fail(where.empty() ? "(top level)" : where, "must be an object");
    const auto it = obj.find(key);
    if (it == obj.end())
    {
      if (required)
        fail(join(where, key), "missing");
      return nullptr;
    }
    return &*it;
  }

  std::string str(const json& obj, const std::string& key, const std::string& where,
    bool required = true, const std::string& fallback = "") const
  {
    const json* v = find(obj, key, where, required);
    if (!v)
      return fallback;
    if (!v->is_string() || v->get<std::string>().find_first_not_of(" \t\r\n") == std::string::npos)
      fail(join(where, key), "must be a non-empty string, got " + v->dump());
    return v->get<std::string>();
  }

  double number(const json& obj, const std::string& key, const std::string& where, bool required,
    double fallback) const
  {
    const json* v = find(obj, key, where, required);
    if (!v)
      return fallback;
    if (!v->is_number())
      fail(join(where, key), "must be a number, got " + v->dump());
    return v->get<double>();
  }

  int integer(const json& obj, const std::string& key, const std::string& where, bool required,
    int fallback) const
  {
    const json* v = find(obj, key, where, required);
    if (!v)
      return fallback;
    if (!v->is_number_integer())
      fail(join(where, key), "must be an integer, got " + v->dump());
    return v->get<int>();
  }
};

std::string baseName(const std::string& path)
{
  const auto slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
} // namespace

const std::string& LigamentSpec::label(const std::string& role) const
{
  const auto it = labels.find(role);
  if (it == labels.end())
    throw InputError("ligament " + name + " has no landmark with role " + role);
  return it->second;
}

std::vector<std::string> LigamentDefinition::names() const
{
  std::vector<std::string> out;
  for (const auto& l : ligaments)
    out.push_back(l.name);
  return out;
}

const LigamentSpec& LigamentDefinition::ligament(const std::string& wanted) const
{
  for (const auto& l : ligaments)
    if (l.name == wanted)
      return l;
  std::string have;
  for (const auto& l : ligaments)
    have += (have.empty() ? "" : ", ") + l.name;
  throw InputError(path + ": no ligament '" + wanted + "' in this definition (it has " + have + ")");
}

LigamentDefinition parseLigamentDefinition(const std::string& text, const std::string& path)
{
  const Checker c{ baseName(path) };
  json data;
  try
  {
    data = json::parse(text);
  }
  catch (const json::parse_error& e)
  {
    // "not valid JSON (line L, column C: what)", the position as nlohmann-json gives it
    const std::string what = e.what();
    static const std::regex at(R"(at line (\d+), column (\d+): (.*))");
    std::smatch m;
    if (std::regex_search(what, m, at))
      throw InputError(c.source + ": not valid JSON (line " + m[1].str() + ", column " + m[2].str() +
        ": " + m[3].str() + ")");
    throw InputError(c.source + ": not valid JSON (" + what + ")");
  }
  if (!data.is_object())
    c.fail("(top level)", "must be a JSON object");
  const int version = c.integer(data, "format_version", "", true, 0);
  if (version != 1)
    c.fail("format_version", "unsupported version " + std::to_string(version) + " (this reader knows 1)");

  LigamentDefinition d;
  d.path = path;
  d.name = c.str(data, "name", "");
  const json& bones = *c.find(data, "bones", "", true);
  d.boneA = c.str(*c.find(bones, "BoneA", "bones", true), "name", "bones.BoneA");
  d.boneB = c.str(*c.find(bones, "BoneB", "bones", true), "name", "bones.BoneB");
  if (d.boneA == d.boneB)
    c.fail("bones", "BoneA and BoneB must be different bones");

  static const json empty = json::object();
  const json* defaults = c.find(data, "defaults", "", false);
  if (!defaults)
    defaults = &empty;
  const int dIntra = c.integer(*defaults, "intra_bone_samples", "defaults", false, 10);
  const int dInter = c.integer(*defaults, "inter_bone_samples", "defaults", false, 12);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double dThick = c.number(*defaults, "thickness_mm", "defaults", false, nan);

  const json& ligs = *c.find(data, "ligaments", "", true);
  if (!ligs.is_array())
    c.fail("ligaments", "must be a list");
  if (ligs.empty())
    c.fail("ligaments", "must list at least one ligament");
  const std::map<std::string, std::vector<std::string>> roles = {
    { "four_landmarks", { "BoneA1", "BoneA2", "BoneB1", "BoneB2" } },
    { "mid_point_width", { "BoneAMid", "BoneBMid" } }
  };
  std::set<std::string> names, seenLabels;
  for (std::size_t i = 0; i < ligs.size(); ++i)
  {
    const std::string w = "ligaments[" + std::to_string(i) + "]";
    const json& lr = ligs[i];
    LigamentSpec s;
    s.name = c.str(lr, "name", w);
    if (!names.insert(s.name).second)
      c.fail(w + ".name", "duplicate ligament name '" + s.name + "'");
    s.fullName = c.str(lr, "full_name", w, false, s.name);
    const std::string mode = c.str(lr, "end_point_mode", w);
    const auto rolesIt = roles.find(mode);
    if (rolesIt == roles.end())
      c.fail(w + ".end_point_mode", "must be one of four_landmarks, mid_point_width, got '" + mode + "'");
    s.endPointMode = mode == "four_landmarks" ? 0 : 1;
    const json& lms = *c.find(lr, "landmarks", w, true);
    if (!lms.is_array())
      c.fail(w + ".landmarks", "must be a list");
    for (std::size_t k = 0; k < lms.size(); ++k)
    {
      const std::string wk = w + ".landmarks[" + std::to_string(k) + "]";
      const std::string role = c.str(lms[k], "role", wk);
      const std::string label = c.str(lms[k], "label", wk);
      const std::string bone = c.str(lms[k], "bone", wk);
      if (bone != "BoneA" && bone != "BoneB")
        c.fail(wk + ".bone", "must be BoneA or BoneB, got '" + bone + "'");
      const double pct = c.number(lms[k], "percent_of_length", wk, true, 0);
      if (!(pct >= 0 && pct <= 100))
        c.fail(wk + ".percent_of_length", "must be in 0..100");
      const auto& allowed = rolesIt->second;
      if (std::find(allowed.begin(), allowed.end(), role) == allowed.end())
        c.fail(wk + ".role", "role '" + role + "' is not one of the roles of " + mode);
      if (role.compare(0, 5, bone) != 0)
        c.fail(wk + ".bone", "role " + role + " is on " + role.substr(0, 5) + ", not " + bone);
      if (!seenLabels.insert(label).second)
        c.fail(wk + ".label", "duplicate landmark label '" + label + "'");
      if (!s.labels.emplace(role, label).second)
        c.fail(wk + ".role", "role " + role + " given twice");
    }
    if (s.labels.size() != rolesIt->second.size())
    {
      std::string need;
      for (const auto& r : rolesIt->second)
        need += (need.empty() ? "" : ", ") + r;
      c.fail(w + ".landmarks", mode + " needs exactly the roles " + need);
    }
    const double width = c.number(lr, "width_mm", w, s.endPointMode == 1, nan);
    s.widthA = c.number(lr, "bone_a_width_mm", w, false, width);
    s.widthB = c.number(lr, "bone_b_width_mm", w, false, width);
    for (const double v : { width, s.widthA, s.widthB })
      if (!std::isnan(v) && !(v > 0 && v <= 100))
        c.fail(w + ".width_mm", "widths must be in (0, 100] mm");
    s.thickness = c.number(lr, "thickness_mm", w, std::isnan(dThick), dThick);
    if (!(s.thickness > 0 && s.thickness <= 10))
      c.fail(w + ".thickness_mm", "must be in (0, 10] mm");
    s.intraBoneSamples = c.integer(lr, "intra_bone_samples", w, false, dIntra);
    s.interBoneSamples = c.integer(lr, "inter_bone_samples", w, false, dInter);
    for (const int v : { s.intraBoneSamples, s.interBoneSamples })
      if (v < 2 || v > 1000)
        c.fail(w + ".intra_bone_samples/inter_bone_samples", "must be an integer in 2..1000");
    d.ligaments.push_back(std::move(s));
  }
  return d;
}

LigamentDefinition readLigamentDefinition(const std::string& path)
{
  if (path.empty())
    throw InputError("no ligament definition file given; choose a definition (.json) such as "
                     "Data/iom_definition.json");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path + ": cannot read the ligament definition file (missing or not readable)");
  std::ostringstream os;
  os << in.rdbuf();
  return parseLigamentDefinition(os.str(), path);
}

} // namespace ligament
