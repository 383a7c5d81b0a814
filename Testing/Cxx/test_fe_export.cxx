// FE export (FEBio .feb, Abaqus .inp): written files parse back to the same mesh, node sets
// and an outward boundary surface; bad meshes and paths are refused; writes are atomic.
#include "Extrusion.h"
#include "FEExport.h"
#include "Tetrahedralize.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

using namespace ligament;
namespace fs = std::filesystem;

namespace
{
std::string slurp(const fs::path& p)
{
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<double> numbers(const std::string& s)
{
  std::vector<double> v;
  std::string tok;
  std::stringstream ss(s);
  while (std::getline(ss, tok, ','))
    v.push_back(std::strtod(tok.c_str(), nullptr));
  return v;
}

struct TempDir
{
  fs::path path;
  TempDir()
  {
    std::string t = (fs::temp_directory_path() / "ligament_fe_XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() { fs::remove_all(path); }
  std::size_t entries() const
  {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

/// Two positive tetrahedra sharing the face 1-2-3.
TetMesh twoTets()
{
  TetMesh m;
  m.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.7, 0.6, 0.45) };
  m.tets = { { 0, 1, 2, 3 }, { 1, 2, 3, 4 } };
  return m;
}

double tetVolume(const TetMesh& m)
{
  double v = 0;
  for (const auto& t : m.tets)
  {
    const Vec3& a = m.points[static_cast<std::size_t>(t[0])];
    v += (m.points[static_cast<std::size_t>(t[1])] - a).cross(m.points[static_cast<std::size_t>(t[2])] - a)
           .dot(m.points[static_cast<std::size_t>(t[3])] - a) / 6;
  }
  return v;
}

/// Volume enclosed by triangles (1-based node ids) by the divergence theorem.
double enclosed(const std::vector<Vec3>& pts, const std::vector<std::array<int, 3>>& tris)
{
  double v = 0;
  for (const auto& t : tris)
    v += pts[static_cast<std::size_t>(t[0] - 1)].dot(
           pts[static_cast<std::size_t>(t[1] - 1)].cross(pts[static_cast<std::size_t>(t[2] - 1)])) / 6;
  return v;
}

std::set<std::array<int, 3>> sortedBoundary(const TetMesh& m)
{
  std::set<std::array<int, 3>> s;
  for (const auto& f : boundaryFaces(m))
  {
    std::array<int, 3> k = { f.nodes[0] + 1, f.nodes[1] + 1, f.nodes[2] + 1 };
    std::sort(k.begin(), k.end());
    s.insert(k);
  }
  return s;
}

struct FEBioFile
{
  std::vector<Vec3> nodes;
  std::vector<std::array<int, 4>> elems;
  std::map<std::string, std::vector<int>> sets;
  std::vector<std::array<int, 3>> tris;
};

FEBioFile parseFEBio(const fs::path& p)
{
  const std::string s = slurp(p);
  EXPECT_NE(s.find("<febio_spec version=\"4.0\">"), std::string::npos);
  EXPECT_NE(s.find("<Elements type=\"tet4\""), std::string::npos);
  FEBioFile f;
  std::smatch m;
  const std::regex node("<node id=\"(\\d+)\">([^<]*)</node>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), node); it != std::sregex_iterator(); ++it)
  {
    EXPECT_EQ(std::stoul((*it)[1]), f.nodes.size() + 1);
    const auto v = numbers((*it)[2]);
    f.nodes.emplace_back(v[0], v[1], v[2]);
  }
  const std::regex elem("<elem id=\"(\\d+)\">([^<]*)</elem>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), elem); it != std::sregex_iterator(); ++it)
  {
    const auto v = numbers((*it)[2]);
    f.elems.push_back({ int(v[0]), int(v[1]), int(v[2]), int(v[3]) });
  }
  const std::regex set("<NodeSet name=\"([^\"]*)\">([^<]*)</NodeSet>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), set); it != std::sregex_iterator(); ++it)
    for (double v : numbers((*it)[2]))
      f.sets[(*it)[1]].push_back(int(v));
  const std::regex tri("<tri3 id=\"(\\d+)\">([^<]*)</tri3>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tri); it != std::sregex_iterator(); ++it)
  {
    const auto v = numbers((*it)[2]);
    f.tris.push_back({ int(v[0]), int(v[1]), int(v[2]) });
  }
  return f;
}

struct AbaqusFile
{
  std::vector<Vec3> nodes;
  std::vector<std::array<int, 4>> elems;
  std::map<std::string, std::vector<int>> nsets, elsets;
  std::vector<std::pair<std::string, int>> surface; // (elset, face number)
};

AbaqusFile parseAbaqus(const fs::path& p)
{
  std::ifstream in(p);
  AbaqusFile a;
  std::string line, mode, name;
  while (std::getline(in, line))
  {
    if (line.rfind("**", 0) == 0)
      continue;
    if (line.rfind("*", 0) == 0)
    {
      std::string up = line;
      for (char& c : up)
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      name.clear();
      if (up.rfind("*NODE", 0) == 0)
        mode = "node";
      else if (up.rfind("*ELEMENT", 0) == 0)
      {
        mode = "elem";
        EXPECT_NE(up.find("TYPE=C3D4"), std::string::npos);
      }
      else if (up.rfind("*NSET", 0) == 0)
      {
        mode = "nset";
        name = line.substr(line.find("NSET=") + 5);
      }
      else if (up.rfind("*ELSET", 0) == 0)
      {
        mode = "elset";
        name = line.substr(line.find("ELSET=") + 6);
      }
      else if (up.rfind("*SURFACE", 0) == 0)
      {
        mode = "surface";
        EXPECT_NE(up.find("TYPE=ELEMENT"), std::string::npos);
      }
      else
        mode = "other";
      continue;
    }
    if (mode == "node")
    {
      const auto v = numbers(line);
      EXPECT_EQ(static_cast<std::size_t>(v[0]), a.nodes.size() + 1);
      a.nodes.emplace_back(v[1], v[2], v[3]);
    }
    else if (mode == "elem")
    {
      const auto v = numbers(line);
      EXPECT_EQ(static_cast<std::size_t>(v[0]), a.elems.size() + 1);
      a.elems.push_back({ int(v[1]), int(v[2]), int(v[3]), int(v[4]) });
    }
    else if (mode == "nset" || mode == "elset")
    {
      const auto v = numbers(line);
      EXPECT_LE(v.size(), 16u);
      auto& dst = mode == "nset" ? a.nsets[name] : a.elsets[name];
      for (double x : v)
        dst.push_back(int(x));
    }
    else if (mode == "surface")
    {
      const auto comma = line.find(',');
      std::string face = line.substr(comma + 1);
      face.erase(0, face.find_first_not_of(' '));
      EXPECT_EQ(face[0], 'S');
      a.surface.emplace_back(line.substr(0, comma), std::stoi(face.substr(1)));
    }
  }
  return a;
}

/// Abaqus C3D4 faces (1-based local node numbers, as in the Abaqus manual).
const int kAbaqusFace[4][3] = { { 1, 2, 3 }, { 1, 4, 2 }, { 2, 4, 3 }, { 3, 4, 1 } };
} // namespace

TEST(FEExport, BoundaryFacesOfTwoTetsAreSixOutwardTriangles)
{
  const TetMesh m = twoTets();
  const auto faces = boundaryFaces(m);
  ASSERT_EQ(faces.size(), 6u);
  std::vector<std::array<int, 3>> tris;
  for (const auto& f : faces)
    tris.push_back({ f.nodes[0] + 1, f.nodes[1] + 1, f.nodes[2] + 1 });
  EXPECT_NEAR(enclosed(m.points, tris), tetVolume(m), 1e-14);
  for (const auto& f : faces) // the shared face 1-2-3 (0-based) is not on the boundary
  {
    std::array<int, 3> k = f.nodes;
    std::sort(k.begin(), k.end());
    EXPECT_NE(k, (std::array<int, 3>{ 1, 2, 3 }));
  }
}

TEST(FEExport, FEBioFileReadsBackExactly)
{
  TempDir dir;
  const TetMesh m = twoTets();
  const auto sets = labelNodeSets({ 1, 0, 2, 2, 0 }, { "BoneA_contact", "BoneB_contact" });
  const fs::path file = dir.path / "two.feb";
  writeFEBio(file.string(), m, sets);
  EXPECT_EQ(dir.entries(), 1u); // no temporary file left
  const FEBioFile f = parseFEBio(file);
  ASSERT_EQ(f.nodes.size(), m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
    EXPECT_EQ(f.nodes[i], m.points[i]) << "node " << i + 1; // exact round trip
  ASSERT_EQ(f.elems.size(), 2u);
  EXPECT_EQ(f.elems[0], (std::array<int, 4>{ 1, 2, 3, 4 }));
  EXPECT_EQ(f.elems[1], (std::array<int, 4>{ 2, 3, 4, 5 }));
  EXPECT_EQ(f.sets.at("BoneA_contact"), (std::vector<int>{ 1 }));
  EXPECT_EQ(f.sets.at("BoneB_contact"), (std::vector<int>{ 3, 4 }));
  ASSERT_EQ(f.tris.size(), 6u);
  EXPECT_NEAR(enclosed(f.nodes, f.tris), tetVolume(m), 1e-14); // outward
}

TEST(FEExport, AbaqusFileReadsBackWithCorrectC3D4FaceNumbers)
{
  TempDir dir;
  const TetMesh m = twoTets();
  const auto sets = labelNodeSets({ 1, 0, 2, 2, 0 }, { "BoneA_contact", "BoneB_contact" });
  const fs::path file = dir.path / "two.inp";
  writeAbaqus(file.string(), m, sets);
  const AbaqusFile a = parseAbaqus(file);
  ASSERT_EQ(a.nodes.size(), 5u);
  for (std::size_t i = 0; i < m.points.size(); ++i)
    EXPECT_EQ(a.nodes[i], m.points[i]);
  ASSERT_EQ(a.elems.size(), 2u);
  EXPECT_EQ(a.elems[1], (std::array<int, 4>{ 2, 3, 4, 5 }));
  EXPECT_EQ(a.nsets.at("BoneA_contact"), (std::vector<int>{ 1 }));
  EXPECT_EQ(a.nsets.at("BoneB_contact"), (std::vector<int>{ 3, 4 }));
  // Rebuild the surface from (element, Sk) with Abaqus' own face table: it must be the
  // boundary, and with the nodes in reverse order outward (positive C3D4 elements).
  std::vector<std::array<int, 3>> tris;
  std::set<std::array<int, 3>> seen;
  for (const auto& [elset, k] : a.surface)
  {
    EXPECT_EQ(elset, "OuterSurface_S" + std::to_string(k));
    for (int e : a.elsets.at(elset))
    {
      const auto& el = a.elems[static_cast<std::size_t>(e - 1)];
      std::array<int, 3> t;
      for (int j = 0; j < 3; ++j)
        t[static_cast<std::size_t>(j)] = el[static_cast<std::size_t>(kAbaqusFace[k - 1][2 - j] - 1)];
      tris.push_back(t);
      std::sort(t.begin(), t.end());
      seen.insert(t);
    }
  }
  EXPECT_EQ(tris.size(), 6u);
  EXPECT_EQ(seen, sortedBoundary(m));
  EXPECT_NEAR(enclosed(a.nodes, tris), tetVolume(m), 1e-14);
}

TEST(FEExport, TetrahedralizedSlabExportsBothFormats)
{
  // 10x12 sheet, extruded by 1.3, bone A along x=0 and bone B along x=9.7.
  TriMesh sheet;
  const int nx = 10, ny = 12;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      sheet.points.emplace_back(9.7 * i / nx, 30.0 * j / ny, 0.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      const int a = j * (nx + 1) + i;
      sheet.triangles.push_back({ a, a + 1, a + nx + 2 });
      sheet.triangles.push_back({ a, a + nx + 2, a + nx + 1 });
    }
  ExtrusionOptions eo;
  eo.thickness = 1.3;
  const ExtrudedSolid solid = extrudeSheet(sheet, eo);
  std::vector<int> labels;
  for (int s : solid.sourceVertex)
    labels.push_back(s % (nx + 1) == 0 ? 1 : (s % (nx + 1) == nx ? 2 : 0));
  const TetrahedralizeResult r = tetrahedralizeSurface(solid.surface, labels, {});
  const auto sets = labelNodeSets(r.labels, { "BoneA_contact", "BoneB_contact" });
  ASSERT_EQ(sets.size(), 2u);
  for (const auto& s : sets)
    for (int v : s.nodes)
      EXPECT_NEAR(r.mesh.points[static_cast<std::size_t>(v)].x(), s.name == "BoneA_contact" ? 0.0 : 9.7, 1e-12);

  TempDir dir;
  writeFEBio((dir.path / "slab.feb").string(), r.mesh, sets);
  writeAbaqus((dir.path / "slab.inp").string(), r.mesh, sets);
  const std::size_t nb = boundaryFaces(r.mesh).size();
  const FEBioFile f = parseFEBio(dir.path / "slab.feb");
  EXPECT_EQ(f.nodes.size(), r.mesh.points.size());
  EXPECT_EQ(f.elems.size(), r.mesh.tets.size());
  EXPECT_EQ(f.tris.size(), nb);
  EXPECT_NEAR(enclosed(f.nodes, f.tris), 9.7 * 30 * 1.3, 1e-9);
  EXPECT_EQ(f.sets.at("BoneB_contact").size(), sets[1].nodes.size());
  const AbaqusFile a = parseAbaqus(dir.path / "slab.inp");
  EXPECT_EQ(a.nodes.size(), r.mesh.points.size());
  EXPECT_EQ(a.elems.size(), r.mesh.tets.size());
  std::size_t surf = 0;
  for (const auto& [elset, k] : a.surface)
    surf += a.elsets.at(elset).size();
  EXPECT_EQ(surf, nb);
  EXPECT_EQ(a.nsets.at("BoneA_contact").size(), sets[0].nodes.size());
}

TEST(FEExport, RefusesEmptyInvertedMeshesAndBadPaths)
{
  TempDir dir;
  const std::string ok = (dir.path / "x.feb").string();
  EXPECT_THROW(writeFEBio(ok, TetMesh{}, {}), InputError);
  EXPECT_THROW(writeAbaqus(ok, TetMesh{}, {}), InputError);
  TetMesh inverted = twoTets();
  std::swap(inverted.tets[1][0], inverted.tets[1][1]);
  EXPECT_THROW(writeFEBio(ok, inverted, {}), InputError);
  TetMesh bad = twoTets();
  bad.tets[0][2] = 17;
  EXPECT_THROW(writeAbaqus(ok, bad, {}), InputError);
  try
  {
    writeFEBio((dir.path / "missing" / "x.feb").string(), twoTets(), {});
    FAIL() << "wrote into a missing folder";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(writeAbaqus(dir.path.string(), twoTets(), {}), InputError); // a folder
  EXPECT_THROW(writeAbaqus("", twoTets(), {}), InputError);
  EXPECT_EQ(dir.entries(), 0u); // nothing written, no temporary files left
  EXPECT_THROW(labelNodeSets({ 1 }, { "" }).size() ? feName("") : feName(""), InputError);
  EXPECT_EQ(feName("2 bone/A"), "S_2_bone_A");
}

TEST(FEExport, ReplacesAnExistingFile)
{
  TempDir dir;
  const fs::path file = dir.path / "m.inp";
  std::ofstream(file) << "old";
  writeAbaqus(file.string(), twoTets(), {});
  EXPECT_EQ(parseAbaqus(file).elems.size(), 2u);
  EXPECT_EQ(dir.entries(), 1u);
}
