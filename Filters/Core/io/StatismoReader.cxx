// Reading Statismo shape-model files (isStatismoModelFile, readStatismoModel).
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
// Reading

class Reader
{
public:
  Reader(const std::string& file, hid_t fid)
    : File(file)
    , Fid(fid)
  {
  }

  [[noreturn]] void fail(const std::string& what) const
  {
    throw InputError("shape model " + File + ": " + what);
  }

  bool exists(const std::string& path) const
  {
    // Check every component: H5Lexists fails on a path whose parent is missing.
    std::size_t pos = 0;
    while (true)
    {
      pos = path.find('/', pos + 1);
      const std::string prefix = path.substr(0, pos);
      if (H5Lexists(Fid, prefix.c_str(), H5P_DEFAULT) <= 0)
      {
        return false;
      }
      if (pos == std::string::npos)
      {
        return true;
      }
    }
  }

  void requireGroup(const std::string& path, const std::string& advice) const
  {
    if (!exists(path))
    {
      fail("group " + path + " is missing; " + advice);
    }
    H5O_info_t info;
    if (H5Oget_info_by_name2(Fid, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 ||
      info.type != H5O_TYPE_GROUP)
    {
      fail(path + " is not a group; " + advice);
    }
  }

  Handle open(const std::string& path, const std::string& advice) const
  {
    if (!exists(path))
    {
      fail("dataset " + path + " is missing; " + advice);
    }
    Handle d = dataset(H5Dopen2(Fid, path.c_str(), H5P_DEFAULT));
    if (!d)
    {
      fail(path + " is not a dataset (" + hdf5Detail() + "); " + advice);
    }
    return d;
  }

  std::vector<hsize_t> dims(hid_t d) const
  {
    Handle s = space(H5Dget_space(d));
    const int rank = H5Sget_simple_extent_ndims(s.get());
    std::vector<hsize_t> out(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank > 0)
    {
      H5Sget_simple_extent_dims(s.get(), out.data(), nullptr);
    }
    return out;
  }

  static std::string shapeText(const std::vector<hsize_t>& d)
  {
    if (d.empty())
    {
      return "a scalar";
    }
    std::string s = "[";
    for (std::size_t i = 0; i < d.size(); ++i)
    {
      s += (i ? ", " : "") + std::to_string(d[i]);
    }
    return s + "]";
  }

  static std::string typeText(hid_t d)
  {
    Handle t = type(H5Dget_type(d));
    const H5T_class_t c = H5Tget_class(t.get());
    const std::size_t size = H5Tget_size(t.get());
    switch (c)
    {
      case H5T_FLOAT:
        return "float" + std::to_string(8 * size);
      case H5T_INTEGER:
        return (H5Tget_sign(t.get()) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
      case H5T_STRING:
        return "string";
      default:
        return "a non-numeric type";
    }
  }

  void requireClass(hid_t d, const std::string& path, H5T_class_t expected,
    const std::string& expectedText) const
  {
    Handle t = type(H5Dget_type(d));
    if (H5Tget_class(t.get()) != expected)
    {
      fail(path + " has dtype " + typeText(d) + ", expected " + expectedText +
        "; the file was not written in the Statismo 0.9 layout");
    }
  }

  /// Before allocating for a dataset: its declared shape must be backed by data in the file
  /// (a hostile or truncated file may declare [3, 2^40] with no data, and a dataset that was
  /// never written would read as fill values, a silently wrong model). Contiguous and
  /// compact datasets store exactly elements x type size bytes; chunked ones may be
  /// compressed, by at most deflate's ratio (about 1032:1).
  void requireStoredData(hid_t d, const std::string& path, hsize_t elements) const
  {
    if (elements == 0)
    {
      return;
    }
    Handle t = type(H5Dget_type(d));
    // variable-length strings: at least one byte each (the heap ids are stored elsewhere)
    const double size = H5Tis_variable_str(t.get()) > 0 ? 1.0 : static_cast<double>(H5Tget_size(t.get()));
    const double bytes = static_cast<double>(elements) * size;
    const double stored = static_cast<double>(H5Dget_storage_size(d));
    Handle dcpl = plist(H5Dget_create_plist(d));
    const H5D_layout_t layout = dcpl ? H5Pget_layout(dcpl.get()) : H5D_LAYOUT_ERROR;
    const bool chunked = layout == H5D_CHUNKED;
    if ((!chunked && stored < bytes) || (chunked && bytes > 1100.0 * stored + 1048576.0))
    {
      fail(path + " declares " + std::to_string(elements) + " values but the file holds " +
        (stored == 0 ? std::string("no data for it") : std::to_string(static_cast<long long>(stored)) + " bytes of them") +
        "; the file is truncated or corrupt");
    }
  }

  /// A float dataset read as double (float32 on disk converts exactly). `shape` entries of 0
  /// are free; the actual dims are returned.
  std::vector<double> readFloats(const std::string& path, std::vector<hsize_t> shape,
    std::vector<hsize_t>* actual, const std::string& shapeDescription)
  {
    Handle d = open(path, "it is part of every Statismo model");
    requireClass(d.get(), path, H5T_FLOAT, "float32");
    const std::vector<hsize_t> got = dims(d.get());
    bool ok = got.size() == shape.size();
    for (std::size_t i = 0; ok && i < shape.size(); ++i)
    {
      ok = shape[i] == 0 || shape[i] == got[i];
    }
    if (!ok)
    {
      fail(path + " has shape " + shapeText(got) + ", expected " + shapeDescription);
    }
    hsize_t n = 1;
    for (hsize_t v : got)
    {
      n *= v;
    }
    requireStoredData(d.get(), path, n);
    std::vector<double> out(static_cast<std::size_t>(n));
    if (n > 0 && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    {
      fail("cannot read " + path + " (" + hdf5Detail() +
        "); the file is probably truncated or corrupt");
    }
    for (std::size_t i = 0; i < out.size(); ++i)
    {
      if (!std::isfinite(out[i]))
      {
        fail(path + " holds a non-finite value at index " + std::to_string(i));
      }
    }
    if (actual)
    {
      *actual = got;
    }
    return out;
  }

  int readScalarInt(const std::string& path, const std::string& advice)
  {
    Handle d = open(path, advice);
    requireClass(d.get(), path, H5T_INTEGER, "int32");
    const std::vector<hsize_t> got = dims(d.get());
    if (!(got.empty() || (got.size() == 1 && got[0] == 1)))
    {
      fail(path + " has shape " + shapeText(got) + ", expected a scalar");
    }
    int v = 0;
    if (H5Dread(d.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0)
    {
      fail("cannot read " + path + " (" + hdf5Detail() + ")");
    }
    return v;
  }

  /// One string from a dataset or attribute type + raw buffer reader.
  static std::string stringFrom(hid_t t, const std::function<herr_t(hid_t, void*)>& read)
  {
    if (H5Tis_variable_str(t) > 0)
    {
      char* s = nullptr;
      Handle mem = type(H5Tcopy(H5T_C_S1));
      H5Tset_size(mem.get(), H5T_VARIABLE);
      if (read(mem.get(), &s) < 0 || !s)
      {
        return std::string();
      }
      std::string out(s);
      H5free_memory(s);
      return out;
    }
    const std::size_t size = H5Tget_size(t);
    std::vector<char> buf(size + 1, '\0');
    Handle mem = type(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), size);
    if (read(mem.get(), buf.data()) < 0)
    {
      return std::string();
    }
    return std::string(buf.data(), strnlen(buf.data(), size));
  }

  /// One string, not an array of them: H5Dread/H5Aread fill as many as the space holds.
  void requireOneElement(hid_t spaceId, const std::string& what)
  {
    Handle sp = space(spaceId);
    const hssize_t n = sp ? H5Sget_simple_extent_npoints(sp.get()) : -1;
    if (n != 1)
    {
      fail(what + " holds " + std::to_string(static_cast<long long>(n)) +
        " elements; expected one string");
    }
  }

  std::string readString(const std::string& path)
  {
    Handle d = open(path, "Statismo writes it with every model");
    requireClass(d.get(), path, H5T_STRING, "string");
    requireOneElement(H5Dget_space(d.get()), path);
    Handle t = type(H5Dget_type(d.get()));
    return stringFrom(t.get(), [&](hid_t mem, void* buf) {
      return H5Dread(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    });
  }

  /// Empty when the attribute is missing.
  std::string readStringAttribute(const std::string& object, const char* name, bool* found)
  {
    *found = H5Aexists_by_name(Fid, object.c_str(), name, H5P_DEFAULT) > 0;
    if (!*found)
    {
      return std::string();
    }
    Handle a = attribute(H5Aopen_by_name(Fid, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT));
    Handle t = type(H5Aget_type(a.get()));
    if (H5Tget_class(t.get()) != H5T_STRING)
    {
      fail(std::string("attribute ") + name + " of " + object + " is not a string");
    }
    requireOneElement(H5Aget_space(a.get()), std::string("attribute ") + name + " of " + object);
    return stringFrom(t.get(), [&](hid_t mem, void* buf) { return H5Aread(a.get(), mem, buf); });
  }

  /// Names of the members of a group (HDF5's name order).
  std::vector<std::string> members(const std::string& path)
  {
    std::vector<std::string> names;
    Handle g = group(H5Gopen2(Fid, path.c_str(), H5P_DEFAULT));
    if (!g)
    {
      return names;
    }
    H5Literate(
      g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
    return names;
  }

  std::string File;
  hid_t Fid;
};

} // namespace

bool isStatismoModelFile(const std::string& path)
{
  QuietHDF5 quiet;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || H5Fis_hdf5(path.c_str()) <= 0)
  {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const bool ok = f && H5Lexists(f.get(), "/representer", H5P_DEFAULT) > 0 &&
    H5Lexists(f.get(), "/model", H5P_DEFAULT) > 0;
  H5Eclear2(H5E_DEFAULT);
  return ok;
}

ShapeModel readStatismoModel(const std::string& path, std::vector<std::string>* warnings)
{
  QuietHDF5 quiet;
  const std::string file = "shape model " + path;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
  {
    throw InputError(file + " not found (" + std::strerror(errno) + "): check the file name");
  }
  if (!S_ISREG(st.st_mode))
  {
    throw InputError(file + " is not a regular file: choose a Statismo .h5 model file");
  }
  if (::access(path.c_str(), R_OK) != 0)
  {
    throw InputError(file + " is not readable (" + std::strerror(errno) + "): check its permissions");
  }
  const htri_t isH5 = H5Fis_hdf5(path.c_str());
  if (isH5 <= 0)
  {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(file + " is not an HDF5 file (no HDF5 signature" +
      std::string(st.st_size == 0 ? ", the file is empty" : "") +
      "): choose a Statismo or Scalismo shape model (.h5)");
  }
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f)
  {
    const std::string detail = hdf5Detail();
    const bool truncated = detail.find("truncated") != std::string::npos;
    throw InputError(file + (truncated ? " is truncated" : " cannot be opened") +
      " (HDF5: " + detail + ", file size " + std::to_string(st.st_size) +
      " bytes): the file is incomplete or corrupt, for example from an interrupted copy or "
      "download; copy or save the model again");
  }
  Reader r(path, f.get());

  // Version: 0.9 only (0.8 stored the basis scaled and the reference as an embedded VTK file).
  const std::string versionAdvice =
    "Statismo 0.9 files have /version/majorVersion and /version/minorVersion; older (0.8) files "
    "must be converted with Statismo or Scalismo first";
  r.requireGroup("/version", versionAdvice);
  const int major = r.readScalarInt("/version/majorVersion", versionAdvice);
  const int minor = r.readScalarInt("/version/minorVersion", versionAdvice);
  if (!(major == 0 && minor == 9))
  {
    r.fail("has Statismo format version " + std::to_string(major) + "." +
      std::to_string(minor) + "; only version 0.9 is supported");
  }

  // Representer.
  r.requireGroup("/representer", "it holds the reference mesh of every Statismo model");
  bool found = false;
  const std::string name = r.readStringAttribute("/representer", "name", &found);
  if (name == "vtkPolyDataRepresenter" || name == "itkMeshRepresenter")
  {
    r.fail("uses the legacy representer '" + name +
      "' (reference stored as an embedded VTK file), which is not supported; convert it to "
      "the standard mesh representer with Statismo or Scalismo");
  }
  const std::string datasetType = r.readStringAttribute("/representer", "datasetType", &found);
  if (found && datasetType != "POLYGON_MESH")
  {
    r.fail("/representer has datasetType '" + datasetType +
      "'; only triangle-surface models (POLYGON_MESH) are supported");
  }
  std::vector<hsize_t> pdims;
  const std::vector<double> points =
    r.readFloats("/representer/points", { 3, 0 }, &pdims, "[3, N] (one column per vertex)");
  const std::size_t n = static_cast<std::size_t>(pdims[1]);
  if (n == 0)
  {
    r.fail("/representer/points is empty: the model has no vertices");
  }
  ShapeModel m;
  m.reference.points.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    m.reference.points[i] = Vec3(points[i], points[n + i], points[2 * n + i]);
  }
  {
    const std::string cpath = "/representer/cells";
    Handle d = r.open(cpath, "triangle-mesh models store their triangles there");
    r.requireClass(d.get(), cpath, H5T_INTEGER, "uint32");
    const std::vector<hsize_t> cd = r.dims(d.get());
    if (cd.size() != 2 || cd[0] != 3)
    {
      r.fail(cpath + " has shape " + Reader::shapeText(cd) +
        ", expected [3, M] (triangles; lines or tetrahedra are not supported)");
    }
    const std::size_t nt = static_cast<std::size_t>(cd[1]);
    if (nt == 0)
    {
      r.fail(cpath + " is empty: the model has no triangles");
    }
    r.requireStoredData(d.get(), cpath, 3 * static_cast<hsize_t>(nt));
    std::vector<long long> cells(3 * nt);
    if (H5Dread(d.get(), H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data()) < 0)
    {
      r.fail("cannot read " + cpath + " (" + hdf5Detail() + "); the file is probably corrupt");
    }
    m.reference.triangles.resize(nt);
    for (std::size_t t = 0; t < nt; ++t)
    {
      for (std::size_t c = 0; c < 3; ++c)
      {
        const long long v = cells[c * nt + t];
        if (v < 0 || v >= static_cast<long long>(n))
        {
          r.fail(cpath + ": triangle " + std::to_string(t) + " references vertex " +
            std::to_string(v) + ", outside 0.." + std::to_string(n - 1) +
            " (the number of points in /representer/points)");
        }
        m.reference.triangles[t][c] = static_cast<int>(v);
      }
    }
  }

  // Model.
  r.requireGroup("/model", "it holds the mean, basis and variances of every Statismo model");
  std::vector<hsize_t> vd, md, bd;
  const std::vector<double> variance =
    r.readFloats("/model/pcaVariance", { 0 }, &vd, "[k] (one variance per mode)");
  const std::size_t k = static_cast<std::size_t>(vd[0]);
  if (k == 0)
  {
    r.fail("/model/pcaVariance is empty: the model has no modes");
  }
  const std::vector<double> mean = r.readFloats("/model/mean", { 0 }, &md, "[3N]");
  if (md[0] != 3 * n)
  {
    r.fail("/model/mean has " + std::to_string(md[0]) + " values but /representer/points has " +
      std::to_string(n) + " points (expected 3 x " + std::to_string(n) + " = " +
      std::to_string(3 * n) + ")");
  }
  const std::vector<double> basis = r.readFloats("/model/pcaBasis", { 0, 0 }, &bd, "[3N, k]");
  if (bd[0] != 3 * n || bd[1] != k)
  {
    r.fail("/model/pcaBasis has shape " + Reader::shapeText(bd) + ", expected [" +
      std::to_string(3 * n) + ", " + std::to_string(k) + "] (3 x points of /representer/points, "
      "modes of /model/pcaVariance)");
  }
  std::vector<double> noise;
  {
    // Statismo writes a scalar, Scalismo a one-element array: both are accepted.
    Handle d = r.open("/model/noiseVariance", "it is part of every Statismo model");
    const std::vector<hsize_t> nd = r.dims(d.get());
    const bool one = nd.empty() || (nd.size() == 1 && nd[0] == 1);
    d.reset();
    noise = r.readFloats("/model/noiseVariance", one && !nd.empty() ? std::vector<hsize_t>{ 1 }
                                                                    : std::vector<hsize_t>{},
      nullptr, "a scalar");
  }
  m.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(3 * n));
  m.basis = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
    basis.data(), static_cast<Eigen::Index>(3 * n), static_cast<Eigen::Index>(k));
  m.variance = Eigen::Map<const Eigen::VectorXd>(variance.data(), static_cast<Eigen::Index>(k));
  m.noiseVariance = noise[0];
  for (std::size_t j = 0; j < k; ++j)
  {
    if (variance[j] < 0)
    {
      r.fail("/model/pcaVariance: mode " + std::to_string(j) + " has negative variance " +
        std::to_string(variance[j]) + "; variances must be >= 0 (the file is corrupt)");
    }
  }
  if (m.noiseVariance < 0)
  {
    r.fail("/model/noiseVariance is negative (" + std::to_string(m.noiseVariance) + ")");
  }
  const Eigen::MatrixXd gram = m.basis.transpose() * m.basis;
  const double offI = (gram - Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(k),
                                static_cast<Eigen::Index>(k)))
                        .cwiseAbs()
                        .maxCoeff();
  if (offI > 1e-3 && warnings)
  {
    warnings->push_back(file + ": the columns of /model/pcaBasis are not orthonormal (max |B^T B - "
      "I| = " + std::to_string(offI) + "); instances scale with the basis as stored");
  }

  // Model info (optional: files from other writers may lack parts of it).
  if (r.exists("/modelinfo/build-time"))
  {
    m.buildTime = r.readString("/modelinfo/build-time");
  }
  if (r.exists("/modelinfo/modelBuilder-0/builderName"))
  {
    m.builderName = r.readString("/modelinfo/modelBuilder-0/builderName");
  }
  if (r.exists("/modelinfo/modelBuilder-0/buildTime"))
  {
    m.buildTime = r.readString("/modelinfo/modelBuilder-0/buildTime");
  }
  if (r.exists("/modelinfo/modelBuilder-0/parameters"))
  {
    for (const std::string& key : r.members("/modelinfo/modelBuilder-0/parameters"))
    {
      const std::string p = "/modelinfo/modelBuilder-0/parameters/" + key;
      m.builderParameters.emplace_back(key, r.readString(p));
    }
  }

  // Landmarks: the /landmarks group, else the sidecar.
  if (r.exists("/landmarks"))
  {
    Handle d = r.open("/landmarks/labels", "LigamentModeling writes labels, pointIds and positions");
    r.requireClass(d.get(), "/landmarks/labels", H5T_STRING, "string");
    const std::vector<hsize_t> ld = r.dims(d.get());
    if (ld.size() != 1)
    {
      r.fail("/landmarks/labels has shape " + Reader::shapeText(ld) + ", expected [L]");
    }
    const std::size_t nl = static_cast<std::size_t>(ld[0]);
    Handle t = type(H5Dget_type(d.get()));
    r.requireStoredData(d.get(), "/landmarks/labels", nl);
    std::vector<std::string> labels(nl);
    if (H5Tis_variable_str(t.get()) > 0)
    {
      std::vector<char*> buf(nl, nullptr);
      Handle mem = type(H5Tcopy(H5T_C_S1));
      H5Tset_size(mem.get(), H5T_VARIABLE);
      if (nl && H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      {
        r.fail("cannot read /landmarks/labels");
      }
      for (std::size_t i = 0; i < nl; ++i)
      {
        labels[i] = buf[i] ? buf[i] : "";
        H5free_memory(buf[i]);
      }
    }
    else
    {
      const std::size_t width = H5Tget_size(t.get());
      std::vector<char> buf(width * nl + 1, '\0');
      Handle mem = type(H5Tcopy(H5T_C_S1));
      H5Tset_size(mem.get(), width);
      if (nl && H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      {
        r.fail("cannot read /landmarks/labels");
      }
      for (std::size_t i = 0; i < nl; ++i)
      {
        labels[i] = std::string(buf.data() + i * width, strnlen(buf.data() + i * width, width));
      }
    }
    Handle di = r.open("/landmarks/pointIds", "LigamentModeling writes labels, pointIds and positions");
    r.requireClass(di.get(), "/landmarks/pointIds", H5T_INTEGER, "int32");
    const std::vector<hsize_t> idd = r.dims(di.get());
    if (idd.size() != 1 || idd[0] != nl)
    {
      r.fail("/landmarks/pointIds has shape " + Reader::shapeText(idd) + ", expected [" +
        std::to_string(nl) + "] (one per label)");
    }
    r.requireStoredData(di.get(), "/landmarks/pointIds", nl);
    std::vector<int> ids(nl);
    if (nl && H5Dread(di.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data()) < 0)
    {
      r.fail("cannot read /landmarks/pointIds");
    }
    const std::vector<double> pos = r.readFloats("/landmarks/positions", { 3, nl }, nullptr,
      "[3, " + std::to_string(nl) + "] (one column per label)");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < nl; ++i)
    {
      ModelLandmark l;
      l.label = labels[i];
      l.pointId = ids[i];
      l.position = Vec3(pos[i], pos[nl + i], pos[2 * nl + i]);
      if (l.pointId < -1 || l.pointId >= static_cast<int>(n))
      {
        r.fail("/landmarks/pointIds: landmark '" + l.label + "' has point id " +
          std::to_string(l.pointId) + ", outside -1.." + std::to_string(n - 1));
      }
      if (l.label.empty())
      {
        r.fail("/landmarks/labels: landmark " + std::to_string(i) +
          " has an empty label (every landmark needs a name)");
      }
      if (!seen.insert(l.label).second)
      {
        r.fail("/landmarks/labels: label '" + l.label + "' appears twice");
      }
      m.landmarks.push_back(l);
    }
  }
  else
  {
    const std::string sidecar = landmarkSidecarPath(path);
    if (::access(sidecar.c_str(), R_OK) == 0)
    {
      m.landmarks = readLandmarksJson(sidecar);
      std::set<std::string> names;
      for (auto& l : m.landmarks)
      {
        if (l.label.empty() || !names.insert(l.label).second)
        {
          throw InputError(file + ": the landmark file " + sidecar + (l.label.empty()
              ? std::string(" has a landmark with an empty id")
              : " has the id '" + l.label + "' twice") +
            "; every landmark needs a unique name");
        }
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < n; ++i)
        {
          const double d2 = (m.reference.points[i] - l.position).squaredNorm();
          if (d2 < best)
          {
            best = d2;
            l.pointId = static_cast<int>(i);
          }
        }
      }
      if (warnings)
      {
        warnings->push_back(file + ": landmarks read from " + sidecar +
          " (no /landmarks group); point ids are the nearest reference vertices");
      }
    }
  }
  H5Eclear2(H5E_DEFAULT);
  return m;
}

} // namespace ligament
