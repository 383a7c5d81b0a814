// The C++ half of the bad-input catalogue (docs/Robustness.md; the Python half is
// Testing/Python/test_bad_input_catalogue.py): inputs that used to crash or be accepted
// silently, each refused now with a message saying what and what to do.
#include "FEExport.h"
#include "LigamentSheet.h"
#include "MeshChecks.h"
#include "StatismoIO.h"

#include "TestMeshes.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <limits>

using namespace ligament;
using namespace ligament::testing;

namespace
{
TriMesh transformed(TriMesh m, double scale, const Vec3& shift)
{
  for (Vec3& p : m.points)
    p = p * scale + shift;
  return m;
}

/// A small valid model (a closed cylinder, one mode) written to a temporary file.
struct ModelFile
{
  std::filesystem::path dir;
  std::string path;
  int n = 0;
  ModelFile()
  {
    std::string t = (std::filesystem::temp_directory_path() / "ligament_bad_XXXXXX").string();
    dir = ::mkdtemp(t.data());
    path = (dir / "m.h5").string();
    ShapeModel m;
    m.reference = cylinder(0, 5, 40, 8, 4);
    n = static_cast<int>(m.reference.points.size());
    m.mean.resize(3 * n);
    for (int i = 0; i < n; ++i)
      m.mean.segment<3>(3 * i) = m.reference.points[static_cast<std::size_t>(i)];
    m.basis = Eigen::MatrixXd::Zero(3 * n, 1);
    m.basis(0, 0) = 1;
    m.variance = Eigen::VectorXd::Constant(1, 2.0);
    m.buildTime = "2026-12-15T00:00:00Z";
    writeStatismoModel(m, path, false);
  }
  ~ModelFile() { std::filesystem::remove_all(dir); }

  /// Replaces `name` by a float32 dataset of shape `dims` that is declared but never written.
  void declareUnwritten(const char* name, std::vector<hsize_t> dims)
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Ldelete(f, name, H5P_DEFAULT);
    hid_t s = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
    hid_t d = H5Dcreate2(f, name, H5T_IEEE_F32LE, s, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(s);
    H5Fclose(f);
  }
};
} // namespace

TEST(BadInput, BoneCoordinatesFarFromTheOriginAreRefused)
{
  const TriMesh far = transformed(cylinder(0, 5, 60, 24, 12), 1.0, Vec3(1e30, 0, 0));
  const std::string msg = messageOf([&] { requireBoneSurface(far, "BoneA", nullptr); });
  EXPECT_TRUE(contains(msg, "BoneA")) << msg;
  EXPECT_TRUE(contains(msg, "1 km")) << msg; // not the metre advice (the extent rounds to 0)
  EXPECT_FALSE(contains(msg, "metres (scale by 1000)")) << msg;
  // 1e5 mm from the origin is still a valid frame
  EXPECT_NO_THROW(requireBoneSurface(
    transformed(cylinder(0, 5, 60, 24, 12), 1.0, Vec3(1e5, 0, 0)), "BoneA", nullptr));
}

TEST(BadInput, BonesInMetresAndMicrometresAreRefused)
{
  const TriMesh bone = cylinder(0, 5, 60, 24, 12); // 60 mm long
  EXPECT_TRUE(contains(messageOf([&] {
    requireBoneSurface(transformed(bone, 1e-3, Vec3::Zero()), "BoneA", nullptr);
  }), "scale by 1000"));
  const std::string um = messageOf([&] {
    requireBoneSurface(transformed(bone, 1e3, Vec3::Zero()), "BoneA", nullptr);
  });
  EXPECT_TRUE(contains(um, "micrometres")) << um;
  EXPECT_TRUE(contains(um, "not a bone in millimetres")) << um;
  EXPECT_NO_THROW(requireBoneSurface(transformed(bone, 40.0, Vec3::Zero()), "BoneA", nullptr));
  // the factor to apply: below 1 unit only metres, below 10 centimetres or metres
  const std::string m = messageOf([&] {
    requireBoneSurface(transformed(bone, 1e-3, Vec3::Zero()), "BoneA", nullptr);
  });
  EXPECT_TRUE(contains(m, "Scale the mesh x1000 (metres) (for example")) << m;
  const std::string cm = messageOf([&] {
    requireBoneSurface(transformed(bone, 0.1, Vec3::Zero()), "BoneA", nullptr);
  });
  EXPECT_TRUE(contains(cm, "Scale the mesh x10 (centimetres) or x1000 (metres)")) << cm;
}

TEST(BadInput, BoundaryFacesRefusesNodesOutsideTheMesh)
{
  TetMesh m;
  m.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1) };
  m.tets = { { 0, 1, 2, 17 } }; // read past the points before the check
  EXPECT_TRUE(contains(messageOf([&] { boundaryFaces(m); }), "node 17"));
  m.tets = { { 0, 1, -1, 3 } };
  EXPECT_THROW(boundaryFaces(m), InputError);
  m.tets = { { 0, 1, 2, 3 } };
  EXPECT_EQ(boundaryFaces(m).size(), 4u);
  // the same tetrahedron three times: every face in 3 elements (found by fuzz_fe_export)
  m.tets = { { 0, 1, 2, 3 }, { 0, 1, 2, 3 }, { 1, 0, 2, 3 } };
  EXPECT_TRUE(contains(messageOf([&] { boundaryFaces(m); }), "belongs to 3 tetrahedra"));
}

TEST(BadInput, CrossedLandmarksAreRefusedWithTheSwapToMake)
{
  Bone a{ cylinder(0, 8, 100, 96, 200), "bone A" };
  Bone b{ cylinder(30, 7, 100, 96, 200, M_PI), "bone B" };
  SheetOptions opt;
  opt.name = "CB";
  opt.cornerLabels = { "A1", "A2", "B1", "B2" };
  // B1 and B2 swapped: A1 (z 55) with B1 (z 45)
  const SheetCorners crossed{ Vec3(8, 0, 55), Vec3(8, 0, 45), Vec3(23, 0, 45), Vec3(23, 0, 55) };
  const std::string msg = messageOf([&] { buildLigamentSheet(a, b, crossed, opt); });
  EXPECT_TRUE(contains(msg, "cross")) << msg;
  EXPECT_TRUE(contains(msg, "swap B1 and B2")) << msg;
  // oblique but not crossed (A1 at z 55 to B1 at z 50): accepted
  const SheetCorners oblique{ Vec3(8, 0, 55), Vec3(8, 0, 45), Vec3(23, 0, 50), Vec3(23, 0, 40) };
  EXPECT_NO_THROW(buildLigamentSheet(a, b, oblique, opt));
}

TEST(BadInput, ShapeModelWithHugeDeclaredShapeAndNoDataIsRefused)
{
  ModelFile f;
  // [3N, 2^31]: 3N * 2^31 * 8 bytes if the reader allocated before checking
  f.declareUnwritten("/model/pcaBasis", { hsize_t(3 * f.n), hsize_t(1) << 31 });
  const std::string msg = messageOf([&] { readStatismoModel(f.path); });
  EXPECT_TRUE(contains(msg, "/model/pcaBasis")) << msg;
}

TEST(BadInput, ShapeModelWithUnwrittenDatasetIsRefused)
{
  ModelFile f;
  // the right shape, but never written: would read as zeros (a silently wrong mean)
  f.declareUnwritten("/model/mean", { hsize_t(3 * f.n) });
  const std::string msg = messageOf([&] { readStatismoModel(f.path); });
  EXPECT_TRUE(contains(msg, "/model/mean")) << msg;
  EXPECT_TRUE(contains(msg, "no data")) << msg;
  EXPECT_TRUE(contains(msg, "truncated or corrupt")) << msg;
}
