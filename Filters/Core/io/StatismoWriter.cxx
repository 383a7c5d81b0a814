// Writing Statismo shape-model files (writeStatismoModel): the HDF5 layout of Statismo's
// standard mesh representer, written atomically.
#include "StatismoIO.h"
#include "Hdf5Handles.h"

#include "AtomicFile.h"

#include "JsonText.h"
#include "TextFormat.h"

#include <hdf5.h>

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
using namespace hdf5;

// ---------------------------------------------------------------------------------------
// Writing

class Writer
{
public:
  explicit Writer(const std::string& file)
    : File(file)
  {
    Gcpl = plist(H5Pcreate(H5P_GROUP_CREATE));
    Dcpl = plist(H5Pcreate(H5P_DATASET_CREATE));
    if (!Gcpl || !Dcpl || H5Pset_obj_track_times(Gcpl.get(), 0) < 0 ||
      H5Pset_obj_track_times(Dcpl.get(), 0) < 0)
    {
      fail("could not set up the HDF5 property lists");
    }
    Handle fcpl = plist(H5Pcreate(H5P_FILE_CREATE));
    if (!fcpl || H5Pset_obj_track_times(fcpl.get(), 0) < 0)
    {
      fail("could not set up the HDF5 file creation properties");
    }
    Fid = Handle(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose);
    if (!Fid)
    {
      fail("could not create the file");
    }
  }

  [[noreturn]] void fail(const std::string& what) const
  {
    const std::string detail = hdf5Detail();
    throw InputError("writing shape model " + File + ": " + what +
      (detail.empty() ? std::string() : " (HDF5: " + detail + ")") +
      "; check that the folder exists, is writable and has free space");
  }

  hid_t root() const { return Fid.get(); }

  Handle makeGroup(hid_t parent, const char* name)
  {
    Handle g = group(H5Gcreate2(parent, name, H5P_DEFAULT, Gcpl.get(), H5P_DEFAULT));
    if (!g)
    {
      fail(std::string("could not create group ") + name);
    }
    return g;
  }

  void writeArray(hid_t parent, const char* name, hid_t fileType, hid_t memType,
    const std::vector<hsize_t>& dims, const void* data)
  {
    Handle s = dims.empty() ? space(H5Screate(H5S_SCALAR))
                            : space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    Handle d = dataset(
      H5Dcreate2(parent, name, fileType, s.get(), H5P_DEFAULT, Dcpl.get(), H5P_DEFAULT));
    if (!s || !d || H5Dwrite(d.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    {
      fail(std::string("could not write dataset ") + name);
    }
  }

  void writeFloats(hid_t parent, const char* name, const std::vector<hsize_t>& dims,
    const std::vector<float>& v)
  {
    writeArray(parent, name, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, dims, v.data());
  }

  void writeInt(hid_t parent, const char* name, int value)
  {
    writeArray(parent, name, H5T_STD_I32LE, H5T_NATIVE_INT, {}, &value);
  }

  /// Fixed-length, null-terminated string type of the string's length + 1 (as Statismo).
  static Handle stringType(std::size_t length)
  {
    Handle t = type(H5Tcopy(H5T_C_S1));
    H5Tset_size(t.get(), std::max<std::size_t>(length, 1));
    H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
    return t;
  }

  void writeString(hid_t parent, const char* name, const std::string& s)
  {
    Handle t = stringType(s.size() + 1);
    Handle sp = space(H5Screate(H5S_SCALAR));
    Handle d =
      dataset(H5Dcreate2(parent, name, t.get(), sp.get(), H5P_DEFAULT, Dcpl.get(), H5P_DEFAULT));
    if (!d || H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.c_str()) < 0)
    {
      fail(std::string("could not write string ") + name);
    }
  }

  void writeStringAttribute(hid_t object, const char* name, const std::string& s)
  {
    Handle t = stringType(s.size() + 1);
    Handle sp = space(H5Screate(H5S_SCALAR));
    Handle a = attribute(H5Acreate2(object, name, t.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT));
    if (!a || H5Awrite(a.get(), t.get(), s.c_str()) < 0)
    {
      fail(std::string("could not write attribute ") + name);
    }
  }

  void writeStrings(hid_t parent, const char* name, const std::vector<std::string>& v)
  {
    std::size_t width = 1;
    for (const auto& s : v)
    {
      width = std::max(width, s.size() + 1);
    }
    std::vector<char> buffer(width * v.size(), '\0');
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      std::memcpy(buffer.data() + i * width, v[i].data(), v[i].size());
    }
    Handle t = stringType(width);
    const hsize_t dims[1] = { v.size() };
    Handle sp = space(H5Screate_simple(1, dims, nullptr));
    Handle d =
      dataset(H5Dcreate2(parent, name, t.get(), sp.get(), H5P_DEFAULT, Dcpl.get(), H5P_DEFAULT));
    if (!d || H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
    {
      fail(std::string("could not write strings ") + name);
    }
  }

  void close()
  {
    if (Fid && H5Fclose(Fid.get()) < 0)
    {
      fail("could not finish the file");
    }
    Fid = Handle();
  }

private:
  std::string File;
  Handle Gcpl, Dcpl, Fid;
};

template <class Vec>
std::vector<float> toFloats(const Vec& v, const std::string& what)
{
  std::vector<float> out(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
  {
    out[static_cast<std::size_t>(i)] = static_cast<float>(v[i]);
    if (!std::isfinite(out[static_cast<std::size_t>(i)]))
    {
      throw InputError(what + ": value " + std::to_string(i) +
        " is not finite or exceeds the float32 range of the file format");
    }
  }
  return out;
}

} // namespace

void writeStatismoModel(const ShapeModel& m, const std::string& path, bool landmarkSidecar)
{
  validateShapeModel(m, "shape model to write to " + path);
  const std::size_t n = m.reference.points.size();
  const std::size_t k = static_cast<std::size_t>(m.variance.size());
  const std::string what = "shape model to write to " + path;

  // Everything converted (and range-checked) before the file is touched.
  std::vector<float> points(3 * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t d = 0; d < 3; ++d)
    {
      points[d * n + i] = static_cast<float>(m.reference.points[i][static_cast<int>(d)]);
      if (!std::isfinite(points[d * n + i]))
      {
        throw InputError(what + ": reference point " + std::to_string(i) +
          " is not finite or exceeds the float32 range");
      }
    }
  }
  const std::size_t nt = m.reference.triangles.size();
  std::vector<unsigned> cells(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    for (std::size_t d = 0; d < 3; ++d)
    {
      cells[d * nt + t] = static_cast<unsigned>(m.reference.triangles[t][d]);
    }
  }
  const std::vector<float> mean = toFloats(m.mean, what + " (mean)");
  // Row-major [3N, k], as HDF5 stores it.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basisRowMajor = m.basis;
  const std::vector<float> basis =
    toFloats(Eigen::Map<const Eigen::VectorXd>(basisRowMajor.data(), basisRowMajor.size()),
      what + " (basis)");
  const std::vector<float> variance = toFloats(m.variance, what + " (variance)");
  const std::vector<float> noise = { static_cast<float>(m.noiseVariance) };
  const std::string buildTime = m.buildTime.empty() ? isoTimeNow() : m.buildTime;

  QuietHDF5 quiet;
  AtomicFile tmp(path, "writing shape-model file");
  {
    Writer w(tmp.temporaryPath());
    {
      Handle g = w.makeGroup(w.root(), "version");
      w.writeInt(g.get(), "majorVersion", 0);
      w.writeInt(g.get(), "minorVersion", 9);
    }
    {
      Handle g = w.makeGroup(w.root(), "representer");
      w.writeStringAttribute(g.get(), "name", "vtkStandardMeshRepresenter");
      w.writeStringAttribute(g.get(), "version", "1.0");
      w.writeStringAttribute(g.get(), "datasetType", "POLYGON_MESH");
      w.writeFloats(g.get(), "points", { 3, n }, points);
      w.writeArray(g.get(), "cells", H5T_STD_U32LE, H5T_NATIVE_UINT, { 3, nt }, cells.data());
      w.makeGroup(g.get(), "pointData");
      w.makeGroup(g.get(), "cellData");
    }
    {
      Handle g = w.makeGroup(w.root(), "model");
      w.writeFloats(g.get(), "mean", { 3 * n }, mean);
      w.writeFloats(g.get(), "pcaBasis", { 3 * n, k }, basis);
      w.writeFloats(g.get(), "pcaVariance", { k }, variance);
      w.writeFloats(g.get(), "noiseVariance", {}, noise);
    }
    {
      Handle g = w.makeGroup(w.root(), "modelinfo");
      w.writeString(g.get(), "build-time", buildTime);
      w.writeFloats(g.get(), "scores", { 1, 1 }, { 0.0f }); // Statismo's "no scores" marker
      Handle b = w.makeGroup(g.get(), "modelBuilder-0");
      w.writeString(b.get(), "builderName", m.builderName);
      w.writeString(b.get(), "buildTime", buildTime);
      Handle p = w.makeGroup(b.get(), "parameters");
      // By name, the order in which HDF5 lists them: the same model gives the same bytes.
      auto params = m.builderParameters;
      std::sort(params.begin(), params.end());
      for (const auto& kv : params)
      {
        w.writeString(p.get(), kv.first.c_str(), kv.second);
      }
      w.makeGroup(b.get(), "dataInfo");
    }
    if (!m.landmarks.empty())
    {
      Handle g = w.makeGroup(w.root(), "landmarks");
      const std::size_t nl = m.landmarks.size();
      std::vector<std::string> labels;
      std::vector<int> ids;
      std::vector<float> pos(3 * nl);
      for (std::size_t i = 0; i < nl; ++i)
      {
        labels.push_back(m.landmarks[i].label);
        ids.push_back(m.landmarks[i].pointId);
        for (std::size_t d = 0; d < 3; ++d)
        {
          pos[d * nl + i] = static_cast<float>(m.landmarks[i].position[static_cast<int>(d)]);
        }
      }
      w.writeStrings(g.get(), "labels", labels);
      w.writeArray(g.get(), "pointIds", H5T_STD_I32LE, H5T_NATIVE_INT, { nl }, ids.data());
      w.writeFloats(g.get(), "positions", { 3, nl }, pos);
    }
    w.close();
  }
  tmp.commit();
  if (landmarkSidecar && !m.landmarks.empty())
  {
    writeLandmarksJson(m.landmarks, landmarkSidecarPath(path));
  }
}

} // namespace ligament
