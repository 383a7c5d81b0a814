// libFuzzer target for the shape-model reader (StatismoIO: readStatismoModel, the checks of
// the Statismo 0.9 layout). The fuzz bytes do not become the HDF5 file's bytes: they drive a
// generator that writes, with the HDF5 library, a small model in the Statismo layout whose
// every dataset, group and attribute may be left out, given another dtype (float64, int32,
// uint32, int64, string), another rank or shape (also huge declared shapes with no data),
// special values (NaN, Inf, negative variances, out-of-range indices, duplicate labels) or be
// replaced by a group. So the fuzzing exercises this project's reader, not HDF5's own binary
// parser (a third-party library, fuzzed upstream); truncated and garbage files are in the
// bad-input catalogue (Testing/Python/test_bad_input_catalogue.py). Properties checked:
//   - every malformed model ends in InputError (no crash, no sanitizer report, no other
//     exception, no huge allocation);
//   - a model that reads passes validateShapeModel and can be written back and read again
//     with the same sizes.
#include "StatismoIO.h"
#include "fuzz_common.h"

#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <exception>
#include <limits>

using namespace ligament;

namespace
{
enum class Kind { Float, Int, UInt, String };

/// How one slot of the layout is written.
struct Choice
{
  int action = 0; // 0 as the layout says, 1 omitted, 2 other dtype, 3 other shape, 4 special
                  // values, 5 a group instead, 6 random values
  hid_t fileType = -1;
  std::vector<hsize_t> dims;
};

class Generator
{
public:
  explicit Generator(FuzzedDataProvider& fdp) : F(fdp) {}

  Choice choose(Kind kind, std::vector<hsize_t> dims)
  {
    Choice c;
    const int a = F.ConsumeIntegralInRange<int>(0, 31);
    c.action = a < 18 ? 0 : (a - 18) / 2 + 1; // mostly as the layout says
    if (c.action > 6)
      c.action = 6;
    c.fileType = kind == Kind::Float ? H5T_IEEE_F32LE
      : kind == Kind::Int            ? H5T_STD_I32LE
      : kind == Kind::UInt           ? H5T_STD_U32LE
                                     : -2;
    c.dims = std::move(dims);
    if (c.action == 2)
    {
      const hid_t types[] = { H5T_IEEE_F64LE, H5T_STD_I32LE, H5T_STD_U32LE, H5T_STD_I64LE,
        H5T_IEEE_F32LE, -2 };
      c.fileType = types[F.ConsumeIntegralInRange<int>(0, 5)];
    }
    if (c.action == 3)
    {
      const int rank = F.ConsumeIntegralInRange<int>(0, 3);
      c.dims.assign(static_cast<std::size_t>(rank), 0);
      for (hsize_t& d : c.dims)
        d = F.ConsumeBool() ? F.ConsumeIntegralInRange<hsize_t>(0, 7)
                            : (hsize_t(1) << F.ConsumeIntegralInRange<int>(20, 40));
    }
    return c;
  }

  /// Values of a numeric slot: `valid` unless the choice says special or random.
  std::vector<double> values(const Choice& c, const std::vector<double>& valid)
  {
    hsize_t n = 1;
    for (hsize_t d : c.dims)
      n *= d;
    std::vector<double> v(static_cast<std::size_t>(std::min<hsize_t>(n, 64)));
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = i < valid.size() ? valid[i] : 0.0;
    if (c.action == 4 && !v.empty())
    {
      const double special[] = { std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(), -1.0, 1e30, -1e300, 4294967295.0, 1e12, 7.0 };
      const int count = F.ConsumeIntegralInRange<int>(1, 3);
      for (int k = 0; k < count; ++k)
        v[F.ConsumeIntegralInRange<std::size_t>(0, v.size() - 1)] =
          special[F.ConsumeIntegralInRange<int>(0, 7)];
    }
    if (c.action == 6)
      for (double& x : v)
        x = F.ConsumeIntegralInRange<int>(-4, 12) * 0.5;
    return v;
  }

  std::string text(const std::string& valid, const Choice& c)
  {
    return c.action == 4 || c.action == 6 ? F.ConsumeRandomLengthString(8) : valid;
  }

  /// Writes a slot (dataset at `path` in `parent`): numbers or strings, following `c`.
  void write(hid_t parent, const std::string& name, const Choice& c,
    const std::vector<double>& valid, const std::vector<std::string>& validText = {})
  {
    if (c.action == 1)
      return;
    if (c.action == 5)
    {
      H5Gclose(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      return;
    }
    hsize_t n = 1;
    for (hsize_t d : c.dims)
      n *= d;
    const hid_t space = c.dims.empty()
      ? H5Screate(H5S_SCALAR)
      : H5Screate_simple(static_cast<int>(c.dims.size()), c.dims.data(), nullptr);
    const bool text = c.fileType == -2;
    hid_t ftype = -1;
    if (text)
    {
      ftype = H5Tcopy(H5T_C_S1);
      H5Tset_size(ftype, 16);
    }
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
    const hid_t d = H5Dcreate2(parent, name.c_str(), text ? ftype : c.fileType, space,
      H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (d >= 0 && n <= 64 && n > 0) // huge declared shapes are left without data
    {
      if (text)
      {
        std::vector<char> buf(16 * n, '\0');
        for (hsize_t i = 0; i < n; ++i)
        {
          std::string s = i < validText.size() ? validText[i] : std::to_string(i);
          if (c.action == 4 || c.action == 6)
            s = F.ConsumeRandomLengthString(15);
          std::copy_n(s.begin(), std::min<std::size_t>(s.size(), 15), buf.begin() + 16 * i);
        }
        H5Dwrite(d, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
      }
      else
      {
        std::vector<double> v = values(c, valid);
        v.resize(static_cast<std::size_t>(n), 0.0);
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      }
    }
    if (d >= 0)
      H5Dclose(d);
    H5Pclose(dcpl);
    if (ftype >= 0)
      H5Tclose(ftype);
    H5Sclose(space);
  }

  void stringAttribute(hid_t object, const char* name, const std::string& valid)
  {
    const int a = F.ConsumeIntegralInRange<int>(0, 7);
    if (a == 1)
      return;
    const std::string value = a == 2 ? F.ConsumeRandomLengthString(24) : valid;
    const hid_t space = H5Screate(H5S_SCALAR);
    hid_t t = a == 3 ? H5Tcopy(H5T_STD_I32LE) : H5Tcopy(H5T_C_S1);
    if (a != 3)
      H5Tset_size(t, value.size() + 1);
    const hid_t attr = H5Acreate2(object, name, t, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a == 3)
    {
      const int v = 7;
      H5Awrite(attr, H5T_NATIVE_INT, &v);
    }
    else
      H5Awrite(attr, t, value.c_str());
    H5Aclose(attr);
    H5Tclose(t);
    H5Sclose(space);
  }

  FuzzedDataProvider& F;
};

hid_t makeGroup(hid_t parent, const char* name)
{
  return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // the generator's own HDF5 errors are expected
  FuzzedDataProvider fdp(data, size);
  Generator g(fdp);
  // A small consistent model: N points on a fan, M triangles, k modes, L landmarks.
  const hsize_t n = fdp.ConsumeIntegralInRange<hsize_t>(3, 6);
  const hsize_t m = n - 2;
  const hsize_t k = fdp.ConsumeIntegralInRange<hsize_t>(1, 3);
  const hsize_t l = fdp.ConsumeIntegralInRange<hsize_t>(0, 3);
  std::vector<double> points(3 * n), mean(3 * n), basis(3 * n * k, 0.0), variance(k), cells(3 * m);
  for (hsize_t i = 0; i < n; ++i)
  {
    const double a = 0.7 * static_cast<double>(i);
    const double xyz[3] = { 20 * std::cos(a), 20 * std::sin(a), 3.0 * static_cast<double>(i) };
    for (hsize_t c = 0; c < 3; ++c)
    {
      points[c * n + i] = xyz[c];
      mean[3 * i + c] = xyz[c];
    }
  }
  for (hsize_t j = 0; j < k; ++j)
  {
    basis[j * k + j] = 1.0; // row-major [3N, k]: column j has a 1 in row j
    variance[j] = 4.0 / static_cast<double>(j + 1);
  }
  for (hsize_t t = 0; t < m; ++t)
  {
    cells[0 * m + t] = 0;
    cells[1 * m + t] = static_cast<double>(t + 1);
    cells[2 * m + t] = static_cast<double>(t + 2);
  }
  std::vector<std::string> labels;
  std::vector<double> ids, positions(3 * l);
  for (hsize_t i = 0; i < l; ++i)
  {
    labels.push_back("L" + std::to_string(i));
    ids.push_back(static_cast<double>(i));
    for (hsize_t c = 0; c < 3; ++c)
      positions[c * l + i] = points[c * n + i];
  }

  const std::string path = (fuzz::workDir() / "model.h5").string();
  {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0)
      fuzz::finding("cannot create the model file in " + fuzz::workDir().string());
    const hid_t version = makeGroup(f, "version");
    g.write(version, "majorVersion", g.choose(Kind::Int, {}), { 0 });
    g.write(version, "minorVersion", g.choose(Kind::Int, {}), { 9 });
    H5Gclose(version);
    if (fdp.ConsumeIntegralInRange<int>(0, 15) != 0)
    {
      const hid_t rep = makeGroup(f, "representer");
      g.stringAttribute(rep, "name", "vtkStandardMeshRepresenter");
      g.stringAttribute(rep, "datasetType", "POLYGON_MESH");
      g.write(rep, "points", g.choose(Kind::Float, { 3, n }), points);
      g.write(rep, "cells", g.choose(Kind::UInt, { 3, m }), cells);
      H5Gclose(rep);
    }
    const hid_t model = makeGroup(f, "model");
    g.write(model, "mean", g.choose(Kind::Float, { 3 * n }), mean);
    g.write(model, "pcaBasis", g.choose(Kind::Float, { 3 * n, k }), basis);
    g.write(model, "pcaVariance", g.choose(Kind::Float, { k }), variance);
    g.write(model, "noiseVariance", g.choose(Kind::Float, {}), { 0.1 });
    H5Gclose(model);
    if (fdp.ConsumeBool())
    {
      const hid_t info = makeGroup(f, "modelinfo");
      g.write(info, "build-time", g.choose(Kind::String, {}), {}, { "2026-01-01T00:00:00Z" });
      H5Gclose(info);
    }
    if (l > 0 || fdp.ConsumeBool())
    {
      const hid_t lm = makeGroup(f, "landmarks");
      const Choice lc = g.choose(Kind::String, { l });
      std::vector<std::string> text = labels;
      if (lc.action == 0 && l > 1 && fdp.ConsumeBool())
        text[1] = text[0]; // duplicate label
      g.write(lm, "labels", lc, {}, text);
      g.write(lm, "pointIds", g.choose(Kind::Int, { l }), ids);
      g.write(lm, "positions", g.choose(Kind::Float, { 3, l }), positions);
      H5Gclose(lm);
    }
    H5Fclose(f);
  }

  ShapeModel model;
  try
  {
    std::vector<std::string> warnings;
    model = readStatismoModel(path, &warnings);
  }
  catch (const InputError&)
  {
    std::filesystem::remove(path);
    return 0; // refused with a message
  }
  catch (const std::exception& e)
  {
    fuzz::finding(std::string("readStatismoModel threw a non-InputError exception: ") + e.what());
  }
  std::filesystem::remove(path);
  try
  {
    validateShapeModel(model, "a model read from a file");
  }
  catch (const InputError& e)
  {
    fuzz::finding(std::string("readStatismoModel returned a model that does not validate: ") +
      e.what());
  }
  const std::string again = (fuzz::workDir() / "again.h5").string();
  try
  {
    writeStatismoModel(model, again, /*landmarkSidecar=*/false);
    const ShapeModel back = readStatismoModel(again);
    if (back.numberOfPoints() != model.numberOfPoints() || back.rank() != model.rank() ||
      back.reference.triangles.size() != model.reference.triangles.size() ||
      back.landmarks.size() != model.landmarks.size())
      fuzz::finding("a model written back reads with other sizes");
  }
  catch (const std::exception& e)
  {
    fuzz::finding(std::string("a model that read cannot be written back and read: ") + e.what());
  }
  std::filesystem::remove(again);
  return 0;
}
