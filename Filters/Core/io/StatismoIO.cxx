#include "StatismoIO.h"

#include "JsonText.h"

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

// ---------------------------------------------------------------------------------------
// Small RAII layer over the HDF5 C API.

class Handle
{
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer)
    : Id(id)
    , Close(closer)
  {
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept
    : Id(o.Id)
    , Close(o.Close)
  {
    o.Id = -1;
  }
  Handle& operator=(Handle&& o) noexcept
  {
    if (this != &o)
    {
      reset();
      Id = o.Id;
      Close = o.Close;
      o.Id = -1;
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset()
  {
    if (Id >= 0 && Close)
    {
      Close(Id);
    }
    Id = -1;
  }
  hid_t get() const { return Id; }
  explicit operator bool() const { return Id >= 0; }

private:
  hid_t Id = -1;
  Closer Close = nullptr;
};

/// Silences HDF5's automatic error printing for the scope (and restores what was set: the
/// library is shared with VTK's own HDF5 readers in the same process).
class QuietHDF5
{
public:
  QuietHDF5()
  {
    H5Eget_auto2(H5E_DEFAULT, &Func, &Data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHDF5() { H5Eset_auto2(H5E_DEFAULT, Func, Data); }
  QuietHDF5(const QuietHDF5&) = delete;
  QuietHDF5& operator=(const QuietHDF5&) = delete;

private:
  H5E_auto2_t Func = nullptr;
  void* Data = nullptr;
};

/// The most specific message of HDF5's current error stack (then cleared).
std::string hdf5Detail()
{
  std::vector<std::string> messages;
  H5Ewalk2(
    H5E_DEFAULT, H5E_WALK_DOWNWARD,
    [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
      if (e && e->desc)
      {
        static_cast<std::vector<std::string>*>(data)->push_back(e->desc);
      }
      return 0;
    },
    &messages);
  H5Eclear2(H5E_DEFAULT);
  return messages.empty() ? std::string() : messages.back();
}

Handle group(hid_t g) { return Handle(g, H5Gclose); }
Handle dataset(hid_t d) { return Handle(d, H5Dclose); }
Handle space(hid_t s) { return Handle(s, H5Sclose); }
Handle type(hid_t t) { return Handle(t, H5Tclose); }
Handle attribute(hid_t a) { return Handle(a, H5Aclose); }
Handle plist(hid_t p) { return Handle(p, H5Pclose); }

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

std::string nowIso8601()
{
  const std::time_t t = std::time(nullptr);
  std::tm tm {};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string folderOf(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash == 0 ? 1 : slash);
}

/// A temporary file next to `path`; removed on destruction unless committed by rename.
class TempFile
{
public:
  explicit TempFile(const std::string& path)
    : Target(path)
  {
    std::string tmpl = path + ".tmp-XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    const int fd = mkstemp(buf.data());
    if (fd < 0)
    {
      throw InputError("writing " + path + ": cannot create a temporary file in " +
        folderOf(path) + " (" + std::strerror(errno) +
        "); check that the folder exists and is writable");
    }
    ::close(fd);
    Name = buf.data();
  }
  ~TempFile()
  {
    if (!Name.empty())
    {
      std::remove(Name.c_str());
    }
  }
  const std::string& name() const { return Name; }
  void commit()
  {
    // Flush the data to disk before the rename makes them visible under the final name.
    const int fd = ::open(Name.c_str(), O_RDONLY);
    if (fd >= 0)
    {
      ::fsync(fd);
      ::close(fd);
    }
    ::chmod(Name.c_str(), 0644); // mkstemp makes 0600 files
    if (std::rename(Name.c_str(), Target.c_str()) != 0)
    {
      throw InputError("writing " + Target + ": cannot rename the temporary file " + Name +
        " over it (" + std::strerror(errno) + ")");
    }
    Name.clear();
  }

private:
  std::string Target, Name;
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
  TempFile tmp(path);
  {
    std::ofstream f(tmp.name(), std::ios::binary | std::ios::trunc);
    f << out.str();
    f.flush();
    if (!f)
    {
      throw InputError("writing landmark file " + path + " failed (disk full?)");
    }
  }
  tmp.commit();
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
  const std::string buildTime = m.buildTime.empty() ? nowIso8601() : m.buildTime;

  QuietHDF5 quiet;
  TempFile tmp(path);
  {
    Writer w(tmp.name());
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
