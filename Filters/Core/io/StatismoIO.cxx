// Statismo shape models beside the HDF5 files: validation and the landmark sidecar
// (Scalismo landmark JSON). The HDF5 files: StatismoReader.cxx, StatismoWriter.cxx.
#include "StatismoIO.h"

#include "AtomicFile.h"

#include "JsonText.h"
#include "TextFormat.h"

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ligament
{
namespace
{

std::string readWholeFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError("cannot open " + path + ": " + std::strerror(errno));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

// =========================================================================================

std::string landmarkSidecarPath(const std::string& modelPath)
{
  const std::string ext = ".h5";
  if (modelPath.size() > ext.size() &&
    modelPath.compare(modelPath.size() - ext.size(), ext.size(), ext) == 0)
  {
    return modelPath.substr(0, modelPath.size() - ext.size()) + ".landmarks.json";
  }
  return modelPath + ".landmarks.json";
}

void validateShapeModel(const ShapeModel& m, const std::string& what)
{
  const std::size_t n = m.reference.points.size();
  if (n == 0)
  {
    throw InputError(what + " has no points: build the model from a non-empty reference mesh");
  }
  if (m.reference.triangles.empty())
  {
    throw InputError(what + " has no triangles: Statismo mesh models need the reference "
                            "triangles (POLYGON_MESH)");
  }
  for (std::size_t t = 0; t < m.reference.triangles.size(); ++t)
  {
    for (int v : m.reference.triangles[t])
    {
      if (v < 0 || static_cast<std::size_t>(v) >= n)
      {
        throw InputError(what + ": triangle " + std::to_string(t) + " references vertex " +
          std::to_string(v) + ", outside 0.." + std::to_string(n - 1));
      }
    }
  }
  if (static_cast<std::size_t>(m.mean.size()) != 3 * n)
  {
    throw InputError(what + ": the mean has " + std::to_string(m.mean.size()) +
      " values, expected 3 x " + std::to_string(n) + " points = " + std::to_string(3 * n));
  }
  if (m.variance.size() == 0)
  {
    throw InputError(what + " has no modes (rank 0): Statismo files need at least one "
                            "principal component");
  }
  if (static_cast<std::size_t>(m.basis.rows()) != 3 * n || m.basis.cols() != m.variance.size())
  {
    throw InputError(what + ": the basis is " + std::to_string(m.basis.rows()) + " x " +
      std::to_string(m.basis.cols()) + ", expected " + std::to_string(3 * n) + " x " +
      std::to_string(m.variance.size()) + " (3 x points, one column per variance)");
  }
  for (Eigen::Index j = 0; j < m.variance.size(); ++j)
  {
    if (!std::isfinite(m.variance[j]) || m.variance[j] < 0)
    {
      throw InputError(what + ": variance of mode " + std::to_string(j) + " is " +
        std::to_string(m.variance[j]) + "; variances must be finite and >= 0");
    }
  }
  if (!std::isfinite(m.noiseVariance) || m.noiseVariance < 0)
  {
    throw InputError(what + ": noise variance " + std::to_string(m.noiseVariance) +
      " must be finite and >= 0");
  }
  if (!m.mean.allFinite() || !m.basis.allFinite())
  {
    throw InputError(what + ": the mean or the basis holds NaN or infinite values");
  }
  std::set<std::string> labels;
  for (const auto& l : m.landmarks)
  {
    if (l.label.empty())
    {
      throw InputError(what + ": a landmark has an empty label");
    }
    if (!labels.insert(l.label).second)
    {
      throw InputError(what + ": landmark label '" + l.label + "' appears twice");
    }
    if (l.pointId < -1 || l.pointId >= static_cast<int>(n))
    {
      throw InputError(what + ": landmark '" + l.label + "' has point id " +
        std::to_string(l.pointId) + ", outside -1.." + std::to_string(n - 1));
    }
    if (!l.position.allFinite())
    {
      throw InputError(what + ": landmark '" + l.label + "' has a non-finite position");
    }
  }
  std::set<std::string> keys;
  for (const auto& kv : m.builderParameters)
  {
    if (kv.first.empty() || kv.first == "." || kv.first.find('/') != std::string::npos)
    {
      throw InputError(what + ": builder parameter name '" + kv.first +
        "' is not usable as an HDF5 name (empty, '.' or containing '/')");
    }
    if (!keys.insert(kv.first).second)
    {
      throw InputError(what + ": builder parameter '" + kv.first + "' appears twice");
    }
  }
}

void writeLandmarksJson(
  const std::vector<ModelLandmark>& landmarks, const std::string& path, bool exactDoubles)
{
  std::ostringstream out;
  out << "[";
  char buf[64];
  for (std::size_t i = 0; i < landmarks.size(); ++i)
  {
    std::string id;
    for (char c : landmarks[i].label)
    {
      if (c == '"' || c == '\\')
      {
        id += '\\';
      }
      id += c;
    }
    out << (i ? ",\n " : "\n ") << "{\"id\": \"" << id << "\", \"coordinates\": [";
    for (int d = 0; d < 3; ++d)
    {
      // float32 precision, as the model file: the sidecar and /landmarks agree exactly.
      const double v = landmarks[i].position[d];
      std::string text;
      if (exactDoubles)
      {
        text = jsontext::exactNumber(v);
      }
      else
      {
        // float32 precision, as the model file: the sidecar and /landmarks agree exactly.
        std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
        text = std::string(buf) == "-0" ? "-0.0" : buf;
      }
      out << (d ? ", " : "") << text;
    }
    out << "]}";
  }
  out << "\n]\n";
  writeTextAtomically(path, "writing landmark file", out.str());
}

std::vector<ModelLandmark> readLandmarksJson(const std::string& path)
{
  std::string text = readWholeFile(path);
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0)
  {
    text.erase(0, 3); // UTF-8 byte order mark (Windows editors)
  }
  const std::string file = "landmark file " + path;
  const std::string expected = "; expected Scalismo landmark JSON: [{\"id\": \"label\", "
                               "\"coordinates\": [x, y, z]}, ...]";
  const nlohmann::json doc = jsontext::parse(text, path, expected);
  if (!doc.is_array())
  {
    throw InputError(file + ": the top level is a JSON " + jsontext::typeName(doc) +
      ", not an array" + expected);
  }
  std::vector<ModelLandmark> out;
  for (std::size_t i = 0; i < doc.size(); ++i)
  {
    const nlohmann::json& e = doc[i];
    const std::string where = file + " [" + std::to_string(i) + "]";
    if (!e.is_object())
    {
      throw InputError(where + " is a JSON " + jsontext::typeName(e) + ", not an object" + expected);
    }
    const auto id = e.find("id");
    const auto coords = e.find("coordinates");
    if (id == e.end() || coords == e.end())
    {
      throw InputError(where + ": a landmark lacks \"id\" or \"coordinates\"" + expected);
    }
    if (!id->is_string())
    {
      throw InputError(where + ".id is a JSON " + jsontext::typeName(*id) +
        ", not a string; the id is the landmark's label" + expected);
    }
    ModelLandmark l;
    l.label = id->get<std::string>();
    if (!coords->is_array() || coords->size() != 3)
    {
      throw InputError(where + ".coordinates ('" + l.label + "') is not an array of 3 numbers" +
        expected);
    }
    for (std::size_t d = 0; d < 3; ++d)
    {
      const nlohmann::json& c = (*coords)[d];
      if (!c.is_number())
      {
        throw InputError(where + ".coordinates[" + std::to_string(d) + "] ('" + l.label +
          "') is a JSON " + jsontext::typeName(c) + ", not a number" + expected);
      }
      l.position[static_cast<int>(d)] = c.get<double>();
    }
    out.push_back(l);
  }
  return out;
}

} // namespace ligament
