// Statismo 0.9 shape-model files: round trip, layout dataset by dataset, error cases.
#include "StatismoIO.h"

#include "TestFiles.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace ligament;
using ligament::testing::bytes;
using ligament::testing::writeBytes;

namespace
{

std::string tempDir() { return ligament::testing::tempFolder("statismo_io"); }

std::string tmp(const std::string& name) { return tempDir() + "/" + name; }

/// An octahedron with two orthonormal modes, noise, landmarks and builder info.
ShapeModel makeModel()
{
  ShapeModel m;
  m.reference.points = { Vec3(10, 0, 0), Vec3(-10, 0, 0), Vec3(0, 10, 0), Vec3(0, -10, 0),
    Vec3(0, 0, 10), Vec3(0, 0, -10) };
  m.reference.triangles = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 },
    { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  const int n = 6;
  m.mean.resize(3 * n);
  for (int i = 0; i < n; ++i)
  {
    m.mean.segment<3>(3 * i) = m.reference.points[i] * 1.1 + Vec3(0.1, 0.2, 0.3);
  }
  Eigen::MatrixXd a(3 * n, 2);
  for (int r = 0; r < 3 * n; ++r)
  {
    a(r, 0) = std::sin(0.7 * r + 0.3);
    a(r, 1) = std::cos(1.3 * r) + 0.1 * r;
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  m.basis = qr.householderQ() * Eigen::MatrixXd::Identity(3 * n, 2);
  m.variance.resize(2);
  m.variance << 4.0, 1.0 / 3.0;
  m.noiseVariance = 0.1;
  m.landmarks = { { "tip", 4, Vec3(0.1, 0.2, 11.3) }, { "free", -1, Vec3(1.0 / 3.0, 2, 3) } };
  m.buildTime = "2026-12-13T01:00:00Z";
  m.builderName = "LigamentModeling PCA";
  m.builderParameters = { { "numberOfSamples", "12" }, { "alignment", "rigid" } };
  return m;
}

double f32(double v) { return static_cast<double>(static_cast<float>(v)); }

/// Rewrites `path` after `edit` on the open file (for broken-file tests).
template <class Edit>
void editFile(const std::string& path, Edit edit)
{
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  edit(f);
  H5Fclose(f);
}

void replaceFloats(hid_t f, const char* path, std::vector<hsize_t> dims, std::vector<float> v)
{
  H5Ldelete(f, path, H5P_DEFAULT);
  hid_t s = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t d = H5Dcreate2(f, path, H5T_IEEE_F32LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Sclose(s);
}

std::string readError(const std::string& path)
{
  try
  {
    readStatismoModel(path);
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "(no error)";
}

// Dataset facts for the layout test.
struct Facts
{
  H5T_class_t cls;
  std::size_t size;
  H5T_sign_t sign;
  std::vector<hsize_t> dims;
};

Facts facts(hid_t f, const char* path)
{
  Facts out {};
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  if (d < 0)
  {
    return out;
  }
  hid_t t = H5Dget_type(d);
  out.cls = H5Tget_class(t);
  out.size = H5Tget_size(t);
  out.sign = out.cls == H5T_INTEGER ? H5Tget_sign(t) : H5T_SGN_ERROR;
  hid_t s = H5Dget_space(d);
  out.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, out.dims.data(), nullptr);
  H5Sclose(s);
  H5Tclose(t);
  H5Dclose(d);
  return out;
}

std::string stringDataset(hid_t f, const char* path)
{
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  hid_t t = H5Dget_type(d);
  std::vector<char> buf(H5Tget_size(t) + 1, '\0');
  H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  H5Tclose(t);
  H5Dclose(d);
  return buf.data();
}

std::string stringAttribute(hid_t f, const char* object, const char* name)
{
  hid_t a = H5Aopen_by_name(f, object, name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << object << " @" << name;
  hid_t t = H5Aget_type(a);
  EXPECT_EQ(H5Tget_class(t), H5T_STRING);
  std::vector<char> buf(H5Tget_size(t) + 1, '\0');
  H5Aread(a, t, buf.data());
  H5Tclose(t);
  H5Aclose(a);
  return buf.data();
}

int intDataset(hid_t f, const char* path)
{
  int v = -1;
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v);
  H5Dclose(d);
  return v;
}

} // namespace

TEST(StatismoIO, RoundTripIsFloat32Exact)
{
  const ShapeModel m = makeModel();
  const std::string p = tmp("roundtrip.h5");
  writeStatismoModel(m, p);
  std::vector<std::string> warnings;
  const ShapeModel r = readStatismoModel(p, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();

  ASSERT_EQ(r.reference.points.size(), m.reference.points.size());
  for (std::size_t i = 0; i < m.reference.points.size(); ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(r.reference.points[i][d], f32(m.reference.points[i][d]));
    }
  }
  EXPECT_EQ(r.reference.triangles, m.reference.triangles);
  ASSERT_EQ(r.mean.size(), m.mean.size());
  for (Eigen::Index i = 0; i < m.mean.size(); ++i)
  {
    EXPECT_EQ(r.mean[i], f32(m.mean[i]));
  }
  ASSERT_EQ(r.basis.rows(), m.basis.rows());
  ASSERT_EQ(r.basis.cols(), m.basis.cols());
  for (Eigen::Index i = 0; i < m.basis.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < m.basis.cols(); ++j)
    {
      EXPECT_EQ(r.basis(i, j), f32(m.basis(i, j)));
    }
  }
  EXPECT_EQ(r.variance[0], f32(4.0));
  EXPECT_EQ(r.variance[1], f32(1.0 / 3.0));
  EXPECT_EQ(r.noiseVariance, f32(0.1));
  EXPECT_EQ(r.buildTime, m.buildTime);
  EXPECT_EQ(r.builderName, m.builderName);
  auto params = m.builderParameters;
  std::sort(params.begin(), params.end()); // HDF5 lists group members by name
  EXPECT_EQ(r.builderParameters, params);
  ASSERT_EQ(r.landmarks.size(), 2u);
  EXPECT_EQ(r.landmarks[0].label, "tip");
  EXPECT_EQ(r.landmarks[0].pointId, 4);
  EXPECT_EQ(r.landmarks[1].label, "free");
  EXPECT_EQ(r.landmarks[1].pointId, -1);
  EXPECT_EQ(r.landmarks[1].position[0], f32(1.0 / 3.0));

  // Writing the read-back model gives the same bytes; so does writing the original again.
  const std::string p2 = tmp("roundtrip2.h5");
  const std::string p3 = tmp("roundtrip3.h5");
  writeStatismoModel(r, p2);
  writeStatismoModel(m, p3);
  const std::string b1 = bytes(p);
  EXPECT_GT(b1.size(), 1000u);
  EXPECT_TRUE(b1 == bytes(p2)) << "re-written model differs";
  EXPECT_TRUE(b1 == bytes(p3)) << "writing twice differs";

  // And a read of the re-written file equals the first read exactly.
  const ShapeModel r2 = readStatismoModel(p2);
  EXPECT_EQ(r2.mean, r.mean);
  EXPECT_EQ(r2.basis, r.basis);
  EXPECT_EQ(r2.variance, r.variance);
}

TEST(StatismoIO, LayoutDatasetByDataset)
{
  const ShapeModel m = makeModel();
  const std::string p = tmp("layout.h5");
  writeStatismoModel(m, p);
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  using D = std::vector<hsize_t>;
  struct Expect
  {
    const char* path;
    H5T_class_t cls;
    std::size_t size;
    H5T_sign_t sign;
    D dims;
  };
  const Expect expected[] = {
    { "/version/majorVersion", H5T_INTEGER, 4, H5T_SGN_2, {} },
    { "/version/minorVersion", H5T_INTEGER, 4, H5T_SGN_2, {} },
    { "/representer/points", H5T_FLOAT, 4, H5T_SGN_ERROR, { 3, 6 } },
    { "/representer/cells", H5T_INTEGER, 4, H5T_SGN_NONE, { 3, 8 } },
    { "/model/mean", H5T_FLOAT, 4, H5T_SGN_ERROR, { 18 } },
    { "/model/pcaBasis", H5T_FLOAT, 4, H5T_SGN_ERROR, { 18, 2 } },
    { "/model/pcaVariance", H5T_FLOAT, 4, H5T_SGN_ERROR, { 2 } },
    { "/model/noiseVariance", H5T_FLOAT, 4, H5T_SGN_ERROR, {} },
    { "/modelinfo/scores", H5T_FLOAT, 4, H5T_SGN_ERROR, { 1, 1 } },
    { "/landmarks/pointIds", H5T_INTEGER, 4, H5T_SGN_2, { 2 } },
    { "/landmarks/positions", H5T_FLOAT, 4, H5T_SGN_ERROR, { 3, 2 } },
  };
  for (const auto& e : expected)
  {
    const Facts got = facts(f, e.path);
    EXPECT_EQ(got.cls, e.cls) << e.path;
    EXPECT_EQ(got.size, e.size) << e.path;
    EXPECT_EQ(got.sign, e.sign) << e.path;
    EXPECT_EQ(got.dims, e.dims) << e.path;
  }
  for (const char* s : { "/modelinfo/build-time", "/modelinfo/modelBuilder-0/builderName",
         "/modelinfo/modelBuilder-0/buildTime",
         "/modelinfo/modelBuilder-0/parameters/numberOfSamples" })
  {
    const Facts got = facts(f, s);
    EXPECT_EQ(got.cls, H5T_STRING) << s;
    EXPECT_TRUE(got.dims.empty()) << s << " is not a scalar";
  }
  EXPECT_EQ(facts(f, "/landmarks/labels").cls, H5T_STRING);
  EXPECT_EQ(facts(f, "/landmarks/labels").dims, D({ 2 }));
  for (const char* g : { "/modelinfo/modelBuilder-0/dataInfo", "/representer/pointData",
         "/representer/cellData" })
  {
    EXPECT_GT(H5Lexists(f, g, H5P_DEFAULT), 0) << g;
  }

  EXPECT_EQ(intDataset(f, "/version/majorVersion"), 0);
  EXPECT_EQ(intDataset(f, "/version/minorVersion"), 9);
  EXPECT_EQ(stringAttribute(f, "/representer", "name"), "vtkStandardMeshRepresenter");
  EXPECT_EQ(stringAttribute(f, "/representer", "datasetType"), "POLYGON_MESH");
  EXPECT_EQ(stringAttribute(f, "/representer", "version"), "1.0");
  EXPECT_EQ(stringDataset(f, "/modelinfo/build-time"), "2026-12-13T01:00:00Z");
  EXPECT_EQ(stringDataset(f, "/modelinfo/modelBuilder-0/builderName"), "LigamentModeling PCA");
  EXPECT_EQ(stringDataset(f, "/modelinfo/modelBuilder-0/parameters/alignment"), "rigid");

  // Values: points row-major [3, N] (all x, then all y, then all z); basis row-major [3N, k].
  std::vector<float> pts(18), basis(36);
  hid_t d = H5Dopen2(f, "/representer/points", H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, pts.data());
  H5Dclose(d);
  EXPECT_EQ(pts[0], 10.0f);  // x of point 0
  EXPECT_EQ(pts[1], -10.0f); // x of point 1
  EXPECT_EQ(pts[6 + 2], 10.0f); // y of point 2
  EXPECT_EQ(pts[12 + 5], -10.0f); // z of point 5
  d = H5Dopen2(f, "/model/pcaBasis", H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, basis.data());
  H5Dclose(d);
  EXPECT_EQ(basis[2 * 5 + 1], static_cast<float>(m.basis(5, 1)));
  H5Fclose(f);
}

TEST(StatismoIO, AtomicWriteLeavesNoTemporaryFiles)
{
  const std::string dir = tempDir() + "/atomic";
  mkdir(dir.c_str(), 0755);
  const std::string p = dir + "/m.h5";
  writeBytes(p, "old contents");
  writeStatismoModel(makeModel(), p);
  EXPECT_NO_THROW(readStatismoModel(p));
  std::vector<std::string> names;
  DIR* dd = opendir(dir.c_str());
  while (dirent* e = readdir(dd))
  {
    if (e->d_name[0] != '.')
    {
      names.push_back(e->d_name);
    }
  }
  closedir(dd);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, std::vector<std::string>({ "m.h5", "m.landmarks.json" }));

  // Invalid model: nothing is written, the old file stays.
  ShapeModel bad = makeModel();
  bad.variance[1] = -1;
  const std::string before = bytes(p);
  EXPECT_THROW(writeStatismoModel(bad, p), InputError);
  EXPECT_EQ(bytes(p), before);

  try
  {
    writeStatismoModel(makeModel(), tempDir() + "/no/such/folder/m.h5");
    FAIL() << "no error for a missing folder";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("temporary file"), std::string::npos) << e.what();
  }
}

TEST(StatismoIO, LandmarkSidecar)
{
  const ShapeModel m = makeModel();
  const std::string p = tmp("sidecar.h5");
  writeStatismoModel(m, p);
  EXPECT_EQ(landmarkSidecarPath(p), tmp("sidecar.landmarks.json"));
  const std::string json = bytes(tmp("sidecar.landmarks.json"));
  EXPECT_NE(json.find("{\"id\": \"tip\", \"coordinates\": [0.100000001, 0.200000003, 11.3000002]}"),
    std::string::npos)
    << json;
  const auto lms = readLandmarksJson(tmp("sidecar.landmarks.json"));
  ASSERT_EQ(lms.size(), 2u);
  EXPECT_EQ(lms[1].label, "free");
  EXPECT_EQ(static_cast<float>(lms[1].position[0]), static_cast<float>(1.0 / 3.0));

  // Without the /landmarks group, the reader takes the sidecar (nearest vertex as point id).
  editFile(p, [](hid_t f) { H5Ldelete(f, "/landmarks", H5P_DEFAULT); });
  std::vector<std::string> warnings;
  const ShapeModel r = readStatismoModel(p, &warnings);
  ASSERT_EQ(r.landmarks.size(), 2u);
  EXPECT_EQ(r.landmarks[0].label, "tip");
  EXPECT_EQ(r.landmarks[0].pointId, 4);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("sidecar"), std::string::npos);
  // A sidecar naming one landmark twice, or one without a name, is refused.
  for (const std::string& bad : { std::string("[{\"id\":\"tip\",\"coordinates\":[1,2,3]},"
                                              "{\"id\":\"tip\",\"coordinates\":[4,5,6]}]"),
         std::string("[{\"id\":\"\",\"coordinates\":[1,2,3]}]") })
  {
    writeBytes(tmp("sidecar.landmarks.json"), bad);
    try
    {
      readStatismoModel(p, nullptr);
      ADD_FAILURE() << "sidecar accepted: " << bad;
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find("every landmark needs a unique name"), std::string::npos)
        << e.what();
    }
  }

  // Scalismo's own files carry extra keys.
  writeBytes(tmp("extra.json"),
    "[{\"id\":\"a\",\"coordinates\":[1,2,3],\"uncertainty\":{\"stddevs\":[1,1,1],"
    "\"pcvectors\":[[1,0,0],[0,1,0],[0,0,1]]}}]");
  const auto extra = readLandmarksJson(tmp("extra.json"));
  ASSERT_EQ(extra.size(), 1u);
  EXPECT_EQ(extra[0].position, Vec3(1, 2, 3));
  writeBytes(tmp("broken.json"), "[{\"id\": \"a\"}]");
  EXPECT_THROW(readLandmarksJson(tmp("broken.json")), InputError);
}

TEST(StatismoIO, ErrorsNameTheProblem)
{
  const std::string good = tmp("good.h5");
  ShapeModel m = makeModel();
  m.landmarks.clear();
  writeStatismoModel(m, good);
  const std::string valid = bytes(good);

  auto expectError = [](const std::string& path, std::vector<std::string> words) {
    const std::string msg = readError(path);
    for (const auto& w : words)
    {
      EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    }
    EXPECT_NE(msg.find(path), std::string::npos) << "file name not in: " << msg;
  };

  expectError(tmp("missing.h5"), { "not found" });

  writeBytes(tmp("garbage.h5"), "this is not an HDF5 file at all, just some text\n");
  expectError(tmp("garbage.h5"), { "not an HDF5 file" });

  writeBytes(tmp("empty.h5"), "");
  expectError(tmp("empty.h5"), { "not an HDF5 file", "empty" });

  writeBytes(tmp("truncated.h5"), valid.substr(0, valid.size() / 2));
  expectError(tmp("truncated.h5"), { "truncated", "copy or save the model again" });

  auto variant = [&](const std::string& name, auto edit) {
    const std::string p = tmp(name);
    writeBytes(p, valid);
    editFile(p, edit);
    return p;
  };

  expectError(variant("nomodel.h5", [](hid_t f) { H5Ldelete(f, "/model", H5P_DEFAULT); }),
    { "group /model is missing" });
  expectError(variant("noversion.h5", [](hid_t f) { H5Ldelete(f, "/version", H5P_DEFAULT); }),
    { "group /version is missing", "0.8" });
  expectError(
    variant("nomean.h5", [](hid_t f) { H5Ldelete(f, "/model/mean", H5P_DEFAULT); }),
    { "dataset /model/mean is missing" });
  expectError(variant("pointsNx3.h5",
                [](hid_t f) {
                  replaceFloats(f, "/representer/points", { 6, 3 }, std::vector<float>(18, 1.0f));
                }),
    { "/representer/points has shape [6, 3], expected [3, N]" });
  expectError(variant("shortmean.h5",
                [](hid_t f) { replaceFloats(f, "/model/mean", { 15 }, std::vector<float>(15)); }),
    { "/model/mean has 15 values", "6 points" });
  expectError(variant("basisk.h5",
                [](hid_t f) {
                  replaceFloats(f, "/model/pcaBasis", { 18, 3 }, std::vector<float>(54));
                }),
    { "/model/pcaBasis has shape [18, 3], expected [18, 2]" });
  expectError(variant("negvar.h5",
                [](hid_t f) { replaceFloats(f, "/model/pcaVariance", { 2 }, { 1.0f, -0.5f }); }),
    { "mode 1 has negative variance" });
  expectError(variant("floatcells.h5",
                [](hid_t f) {
                  replaceFloats(f, "/representer/cells", { 3, 8 }, std::vector<float>(24));
                }),
    { "/representer/cells has dtype float32, expected uint32" });
  expectError(variant("badcell.h5",
                [](hid_t f) {
                  hid_t d = H5Dopen2(f, "/representer/cells", H5P_DEFAULT);
                  std::vector<unsigned> c(24, 0);
                  c[5] = 99;
                  H5Dwrite(d, H5T_NATIVE_UINT, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.data());
                  H5Dclose(d);
                }),
    { "references vertex 99" });
  expectError(variant("version08.h5",
                [](hid_t f) {
                  hid_t d = H5Dopen2(f, "/version/minorVersion", H5P_DEFAULT);
                  const int v = 8;
                  H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v);
                  H5Dclose(d);
                }),
    { "version 0.8", "only version 0.9" });
  // A string dataset holding an array of strings (found by fuzz_statismo_reader: the read
  // filled past a one-string buffer): refused.
  expectError(variant("stringarray.h5",
                [](hid_t f) {
                  H5Ldelete(f, "/modelinfo/build-time", H5P_DEFAULT);
                  hid_t t = H5Tcopy(H5T_C_S1);
                  H5Tset_size(t, 16);
                  const hsize_t n = 4;
                  hid_t space = H5Screate_simple(1, &n, nullptr);
                  hid_t d = H5Dcreate2(f, "/modelinfo/build-time", t, space, H5P_DEFAULT,
                    H5P_DEFAULT, H5P_DEFAULT);
                  const std::vector<char> buf(64, 'x');
                  H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
                  H5Dclose(d);
                  H5Sclose(space);
                  H5Tclose(t);
                }),
    { "/modelinfo/build-time", "holds 4 elements", "one string" });
  // A landmark without a name (found by fuzz_statismo_reader): refused, not returned.
  const std::string labelled = tmp("emptylabel.h5");
  writeStatismoModel(makeModel(), labelled, false);
  editFile(labelled, [](hid_t f) {
                  hid_t d = H5Dopen2(f, "/landmarks/labels", H5P_DEFAULT);
                  hid_t sp = H5Dget_space(d);
                  hsize_t n = 0;
                  H5Sget_simple_extent_dims(sp, &n, nullptr);
                  H5Sclose(sp);
                  H5Dclose(d);
                  H5Ldelete(f, "/landmarks/labels", H5P_DEFAULT);
                  hid_t t = H5Tcopy(H5T_C_S1);
                  H5Tset_size(t, 8);
                  hid_t space = H5Screate_simple(1, &n, nullptr);
                  hid_t nd = H5Dcreate2(f, "/landmarks/labels", t, space, H5P_DEFAULT,
                    H5P_DEFAULT, H5P_DEFAULT);
                  std::vector<char> buf(8 * n, '\0'); // label 0 empty, the others "b", "c", ...
                  for (hsize_t i = 1; i < n; ++i)
                    buf[8 * i] = static_cast<char>('a' + i);
                  H5Dwrite(nd, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
                  H5Dclose(nd);
                  H5Sclose(space);
                  H5Tclose(t);
                });
  expectError(labelled, { "/landmarks/labels", "empty label" });

  // Non-orthonormal basis: read, with a warning.
  const std::string scaled = variant("scaled.h5", [](hid_t f) {
    hid_t d = H5Dopen2(f, "/model/pcaBasis", H5P_DEFAULT);
    std::vector<float> b(36);
    H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
    for (auto& v : b)
    {
      v *= 2.0f;
    }
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
    H5Dclose(d);
  });
  std::vector<std::string> warnings;
  EXPECT_NO_THROW(readStatismoModel(scaled, &warnings));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not orthonormal"), std::string::npos) << warnings[0];

  EXPECT_TRUE(isStatismoModelFile(good));
  EXPECT_FALSE(isStatismoModelFile(tmp("garbage.h5")));
  EXPECT_FALSE(isStatismoModelFile(tmp("truncated.h5")));
  EXPECT_FALSE(isStatismoModelFile(tmp("missing.h5")));
}

TEST(StatismoIO, InvalidModelsAreRefusedBeforeWriting)
{
  auto refuse = [](ShapeModel m, const std::string& word) {
    try
    {
      writeStatismoModel(m, tmp("refused.h5"));
      ADD_FAILURE() << "no error, expected '" << word << "'";
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  ShapeModel m = makeModel();
  m.mean.conservativeResize(10);
  refuse(m, "the mean has 10 values");
  m = makeModel();
  m.basis.conservativeResize(18, 1);
  refuse(m, "the basis is 18 x 1");
  m = makeModel();
  m.reference.triangles[0][1] = 6;
  refuse(m, "references vertex 6");
  m = makeModel();
  m.landmarks[1].label = "tip";
  refuse(m, "appears twice");
  m = makeModel();
  m.mean[3] = 1e40;
  refuse(m, "float32 range");
  m = makeModel();
  m.builderParameters.push_back({ "a/b", "x" });
  refuse(m, "not usable as an HDF5 name");
  m = makeModel();
  m.variance.resize(0);
  m.basis.resize(18, 0);
  refuse(m, "no modes");
  EXPECT_EQ(::access(tmp("refused.h5").c_str(), F_OK), -1);
}

TEST(StatismoIO, ReadsScalismoStyleVariants)
{
  // Scalismo writes noiseVariance as a one-element array and names the representer
  // itkStandardMeshRepresenter; other writers may use float64 or signed cells.
  ShapeModel m = makeModel();
  m.landmarks.clear();
  const std::string p = tmp("scalismo_style.h5");
  writeStatismoModel(m, p);
  editFile(p, [&](hid_t f) {
    replaceFloats(f, "/model/noiseVariance", { 1 }, { 0.25f });
    H5Adelete_by_name(f, "/representer", "name", H5P_DEFAULT);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 27);
    hid_t s = H5Screate(H5S_SCALAR);
    hid_t g = H5Gopen2(f, "/representer", H5P_DEFAULT);
    hid_t a = H5Acreate2(g, "name", t, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, "itkStandardMeshRepresenter");
    H5Aclose(a);
    H5Gclose(g);
    H5Sclose(s);
    H5Tclose(t);
    // float64 mean, int32 cells
    H5Ldelete(f, "/model/mean", H5P_DEFAULT);
    const hsize_t dm[1] = { 18 };
    hid_t sm = H5Screate_simple(1, dm, nullptr);
    hid_t d = H5Dcreate2(f, "/model/mean", H5T_IEEE_F64LE, sm, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.mean.data());
    H5Dclose(d);
    H5Sclose(sm);
    std::vector<int> cells(24);
    for (int t2 = 0; t2 < 8; ++t2)
    {
      for (int c = 0; c < 3; ++c)
      {
        cells[static_cast<std::size_t>(c * 8 + t2)] = m.reference.triangles[static_cast<std::size_t>(t2)][static_cast<std::size_t>(c)];
      }
    }
    H5Ldelete(f, "/representer/cells", H5P_DEFAULT);
    const hsize_t dc[2] = { 3, 8 };
    hid_t sc = H5Screate_simple(2, dc, nullptr);
    d = H5Dcreate2(f, "/representer/cells", H5T_STD_I32LE, sc, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data());
    H5Dclose(d);
    H5Sclose(sc);
  });
  const ShapeModel r = readStatismoModel(p);
  EXPECT_EQ(r.noiseVariance, 0.25);
  EXPECT_EQ(r.mean, m.mean); // float64 in the file: full precision
  EXPECT_EQ(r.reference.triangles, m.reference.triangles);
}
