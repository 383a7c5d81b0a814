// FE export (FEBio .feb, Abaqus .inp): written files parse back to the same mesh, node sets
// and an outward boundary surface; bad meshes and paths are refused; writes are atomic.
#include "Extrusion.h"
#include "FEExport.h"
#include "FiberField.h"
#include "Tetrahedralize.h"
#include "TestMeshes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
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
      if (up == "*NODE" || up.rfind("*NODE,", 0) == 0) // not *NODE FILE / *NODE PRINT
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

// ---------------------------------------------------------------------------------------
// Numbers that solvers read, and complete static models.

namespace
{
/// Comma-separated fields of a data line, blanks removed.
std::vector<std::string> fields(const std::string& line)
{
  std::vector<std::string> out;
  std::string tok;
  std::stringstream ss(line);
  while (std::getline(ss, tok, ','))
  {
    tok.erase(std::remove(tok.begin(), tok.end(), ' '), tok.end());
    out.push_back(tok);
  }
  return out;
}

/// A 30 x 9.7 x 1.3 mm slab (bone A at x = 0, bone B at x = 30) moved to awkward coordinates
/// (the CB: shortest round-trip texts of up to 24 characters).
struct Slab
{
  TetMesh mesh;
  std::vector<int> labels;
};

Slab awkwardSlab()
{
  const TriMesh sheet = ligament::testing::gridSheet(20, 7, 30.0, 9.7);
  ExtrusionOptions eo;
  eo.thickness = 1.3;
  const ExtrudedSolid solid = extrudeSheet(sheet, eo);
  std::vector<int> labels;
  for (int src : solid.sourceVertex)
  {
    const int i = src % 21;
    labels.push_back(i == 0 ? 1 : (i == 20 ? 2 : 0));
  }
  const TetrahedralizeResult r = tetrahedralizeSurface(solid.surface, labels, {});
  Slab s{ r.mesh, r.labels };
  for (Vec3& p : s.mesh.points)
    p = Vec3(5.449869155883789 + p.x() / 3.0 * 3.0000000000000004, 1.0050056507084114e-15 + p.y(),
      146.92982482910156 + p.z() * (1 + 1e-15));
  return s;
}

/// Checks the rules CalculiX 2.20 reads by: at most 16 fields per data line, every number in
/// at most 20 characters, data lines at most 132 characters. Returns the number of lines.
std::size_t checkCalculiXRules(const fs::path& p)
{
  std::ifstream in(p);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line))
  {
    ++n;
    if (line.rfind("*", 0) == 0 || line.empty())
      continue;
    EXPECT_LE(line.size(), 132u) << "line " << n << ": " << line;
    const auto f = fields(line);
    EXPECT_LE(f.size(), 16u) << "line " << n << ": " << line;
    for (const auto& x : f) // numbers (the heading and set names are text)
      if (!x.empty() && (std::isdigit(static_cast<unsigned char>(x[0])) || x[0] == '-' || x[0] == '.'))
        EXPECT_LE(x.size(), 20u) << "line " << n << ": '" << x << "'";
  }
  return n;
}
} // namespace

TEST(FEExport, NumbersFitTwentyCharactersAndStayExact)
{
  // The coordinates, long shortest texts, extremes and denormals.
  const double values[] = { 5.449869155883789, 1.0050056507084114e-15, 146.92982482910156,
    -0.12345678901234567, 0.1 + 0.2, -1.2345678901234567e-100, 1e-300, 4.9e-324,
    1.7976931348623157e308, -2.2250738585072014e-308, 123456789.12345679, 0.0, -0.0, 1.0,
    -3.9285714285714284, 2.0 / 3.0 };
  for (double v : values)
    for (int maxChars : { 20, 19 })
    {
      const std::string t = feNumber(v, maxChars);
      EXPECT_LE(t.size(), static_cast<std::size_t>(maxChars)) << t;
      const double back = std::strtod(t.c_str(), nullptr);
      // 13 significant digits in 20 characters; 19 characters (the orientation lines, whose
      // direction components are at least 1e-15) lose one digit at 3-digit exponents only.
      const double rel = maxChars == 20 || std::abs(v) > 1e-99 ? 1e-12 : 1e-11;
      if (std::abs(v) >= 1e-300)
        EXPECT_LE(std::abs(back - v), rel * std::abs(v)) << v << " -> " << t;
      else
        EXPECT_LE(std::abs(back - v), 1e-310) << v << " -> " << t;
    }
  // Short texts stay the exact shortest ones.
  EXPECT_EQ(feNumber(5.449869155883789), "5.449869155883789");
  EXPECT_EQ(feNumber(0.3), "0.3");
  EXPECT_EQ(feNumber(1.0050056507084114e-15), "1.005005650708e-15");
}

TEST(FEExport, AbaqusDataLinesFollowCalculiXRules)
{
  TempDir dir;
  const Slab s = awkwardSlab();
  const auto sets = labelNodeSets(s.labels, { "Radius_contact", "Ulna_contact" });
  const FEStaticModel model = makeStaticModel(s.mesh, s.labels, {}, 0.02, {}, "test");
  FEExportOptions opt;
  opt.partName = "CB";
  for (const FEStaticModel* m : { static_cast<const FEStaticModel*>(nullptr), &model })
  {
    opt.model = m;
    const fs::path file = dir.path / (m ? "static.inp" : "mesh.inp");
    writeAbaqus(file.string(), s.mesh, sets, opt);
    EXPECT_GT(checkCalculiXRules(file), s.mesh.points.size() + s.mesh.tets.size());
    // The coordinates read back to about 1e-12 relative (exactly where 20 characters allow).
    const AbaqusFile a = parseAbaqus(file);
    ASSERT_EQ(a.nodes.size(), s.mesh.points.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.nodes.size(); ++i)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(a.nodes[i][k] - s.mesh.points[i][k]) /
            std::max(std::abs(s.mesh.points[i][k]), 1e-300));
    EXPECT_LE(worst, 1e-12);
  }
  // The same for the FEBio file: every number of every element text within 20 characters.
  opt.model = &model;
  const fs::path feb = dir.path / "static.feb";
  writeFEBio(feb.string(), s.mesh, sets, opt);
  const std::string text = slurp(feb);
  const std::regex value(">([^<>]+)</");
  std::size_t numbersSeen = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), value); it != std::sregex_iterator(); ++it)
    for (const auto& x : fields((*it)[1]))
      if (!x.empty() && (std::isdigit(static_cast<unsigned char>(x[0])) || x[0] == '-'))
      {
        EXPECT_LE(x.size(), 20u) << x;
        ++numbersSeen;
      }
  EXPECT_GT(numbersSeen, 3 * s.mesh.points.size());
}

TEST(FEExport, StaticAbaqusModelIsComplete)
{
  TempDir dir;
  const Slab s = awkwardSlab();
  const auto sets = labelNodeSets(s.labels, { "Radius_contact", "Ulna_contact" });
  FEMaterial mat;
  mat.fiberModulus = 200;
  const FEStaticModel model = makeStaticModel(s.mesh, s.labels, mat, 0.03, {}, "test");
  EXPECT_NEAR(model.fiberLength, 30.0, 1e-9);
  FEExportOptions opt;
  opt.partName = "CB";
  opt.model = &model;
  const fs::path file = dir.path / "cb.inp";
  writeAbaqus(file.string(), s.mesh, sets, opt);
  // Keywords in the order CalculiX needs them (material and orientation before the step).
  std::ifstream in(file);
  std::vector<std::string> keys;
  std::map<std::string, std::vector<std::string>> data; // keyword line -> its data lines
  std::string line, key;
  while (std::getline(in, line))
  {
    if (line.rfind("**", 0) == 0)
      continue;
    if (line.rfind("*", 0) == 0)
    {
      key = line;
      keys.push_back(line);
      continue;
    }
    data[key].push_back(line);
  }
  const std::vector<std::string> expected = { "*MATERIAL, NAME=CB_MATERIAL",
    "*ELASTIC, TYPE=ENGINEERING CONSTANTS", "*DISTRIBUTION, NAME=CB_FIBRES",
    "*ORIENTATION, NAME=CB_ORIENTATION",
    "*SOLID SECTION, ELSET=CB, MATERIAL=CB_MATERIAL, ORIENTATION=CB_ORIENTATION", "*BOUNDARY",
    "*STEP", "*STATIC", "*BOUNDARY", "*NODE FILE", "*EL FILE",
    "*NODE PRINT, NSET=Radius_contact, TOTALS=ONLY", "*NODE PRINT, NSET=Ulna_contact, TOTALS=ONLY",
    "*END STEP" };
  auto at = std::find(keys.begin(), keys.end(), expected[0]);
  ASSERT_NE(at, keys.end());
  EXPECT_EQ(std::vector<std::string>(at, keys.end()), expected);
  // Engineering constants: E1 E2 E3 nu12 nu13 nu23 G12 G13 / G23 T.
  const auto& el = data["*ELASTIC, TYPE=ENGINEERING CONSTANTS"];
  ASSERT_EQ(el.size(), 2u);
  const auto c = numbers(el[0]);
  ASSERT_EQ(c.size(), 8u);
  EXPECT_EQ(c[0], 200);
  EXPECT_EQ(c[1], 11);
  EXPECT_EQ(c[2], 11);
  EXPECT_EQ(c[3], 0.4);
  EXPECT_EQ(c[5], 0.4);
  EXPECT_NEAR(c[6], 11.0 / 2.8, 1e-15);
  EXPECT_NEAR(numbers(el[1])[0], 11.0 / 2.8, 1e-15); // G23 = E2 / (2 (1 + nu23))
  // One distribution line per element after the default line: a = the fibre (x), b across.
  const auto& dist = data["*DISTRIBUTION, NAME=CB_FIBRES"];
  ASSERT_EQ(dist.size(), s.mesh.tets.size() + 1);
  EXPECT_EQ(dist[0], ",1,0,0,0,1,0");
  for (std::size_t e = 0; e < s.mesh.tets.size(); ++e)
  {
    const auto v = numbers(dist[e + 1]);
    ASSERT_EQ(v.size(), 7u);
    EXPECT_EQ(v[0], double(e + 1));
    const Vec3 a(v[1], v[2], v[3]), b(v[4], v[5], v[6]);
    EXPECT_LT((a - Vec3::UnitX()).norm(), 1e-12);
    EXPECT_NEAR(b.norm(), 1.0, 1e-12);
    EXPECT_NEAR(a.dot(b), 0.0, 1e-12);
  }
  EXPECT_EQ(data["*ORIENTATION, NAME=CB_ORIENTATION"], std::vector<std::string>{ "CB_FIBRES" });
  // Before the step: bone A fixed in x, y, z. In the step: every bone-B node moved by
  // strain x fibre length along x: 0.03 x 30 = 0.9 mm.
  const auto bNodes = sets[1].nodes;
  std::vector<std::string> fixed, moved;
  {
    std::ifstream in2(file);
    bool step = false;
    std::string* into = nullptr;
    std::vector<std::string>* dst = nullptr;
    (void)into;
    while (std::getline(in2, line))
    {
      if (line == "*STEP")
        step = true;
      if (line.rfind("*", 0) == 0)
      {
        dst = line == "*BOUNDARY" ? (step ? &moved : &fixed) : nullptr;
        continue;
      }
      if (dst)
        dst->push_back(line);
    }
  }
  EXPECT_EQ(fixed, std::vector<std::string>{ "Radius_contact, 1, 3" });
  ASSERT_EQ(moved.size(), 3 * bNodes.size());
  for (std::size_t i = 0; i < bNodes.size(); ++i)
    for (int d = 0; d < 3; ++d)
    {
      const auto v = numbers(moved[3 * i + static_cast<std::size_t>(d)]);
      ASSERT_EQ(v.size(), 4u);
      EXPECT_EQ(v[0], bNodes[i] + 1);
      EXPECT_EQ(v[1], d + 1);
      EXPECT_EQ(v[2], d + 1);
      EXPECT_NEAR(v[3], d == 0 ? 0.9 : 0.0, 1e-12);
    }
  EXPECT_EQ(data["*NODE FILE"], std::vector<std::string>{ "U, RF" });
  EXPECT_EQ(data["*EL FILE"], std::vector<std::string>{ "S, E" });
}

TEST(FEExport, StaticFEBioModelReferencesWhatItDefines)
{
  TempDir dir;
  const Slab s = awkwardSlab();
  const auto sets = labelNodeSets(s.labels, { "Radius_contact", "Ulna_contact" });
  const FEStaticModel model = makeStaticModel(s.mesh, s.labels, {}, 0.02, {}, "test");
  FEExportOptions opt;
  opt.partName = "CB";
  opt.model = &model;
  const fs::path file = dir.path / "cb.feb";
  writeFEBio(file.string(), s.mesh, sets, opt);
  const std::string t = slurp(file);
  // The Module section first (FEBio: "First tag must be the Module section").
  const auto spec = t.find("<febio_spec version=\"4.0\">");
  ASSERT_NE(spec, std::string::npos);
  const auto firstTag = t.find('<', t.find('>', spec) + 1);
  const auto firstSection = t.find("<Module", firstTag);
  EXPECT_EQ(t.substr(firstTag, 4), "<!--"); // the model comment, then
  EXPECT_EQ(t.find('<', t.find("-->", firstTag) + 3), firstSection);
  for (const char* needle : { "<material id=\"1\" name=\"CB_material\" type=\"trans iso Mooney-Rivlin\">",
         "<fiber type=\"user\"/>", "<SolidDomain name=\"CB\" mat=\"CB_material\"/>",
         "<ElementData type=\"fiber\" elem_set=\"CB\">", "<Elements type=\"tet4\" name=\"CB\">",
         "<NodeSet name=\"Radius_contact\">", "<NodeSet name=\"Ulna_contact\">",
         "<NodeData name=\"Ulna_contact_ux\" node_set=\"Ulna_contact\">",
         "<value lc=\"1\" type=\"map\">Ulna_contact_ux</value>", "<load_controller id=\"1\"",
         "<step id=\"1\" name=\"pull\">", "<analysis>STATIC</analysis>", "<solver type=\"solid\"/>",
         "<node_data data=\"Rx;Ry;Rz\" node_set=\"Radius_contact\"" })
    EXPECT_NE(t.find(needle), std::string::npos) << needle;
  // Material: c1 = mu / 2 with mu = E2 / (2 (1 + nu23)), c5 = E1 - E2, k = 50 mu.
  auto value = [&](const std::string& tag) {
    const auto a = t.find("<" + tag + ">");
    return std::strtod(t.c_str() + a + tag.size() + 2, nullptr);
  };
  EXPECT_NEAR(value("c1"), 11.0 / 2.8 / 2.0, 1e-14);
  EXPECT_EQ(value("c5"), 155.0);
  EXPECT_NEAR(value("k"), 50 * 11.0 / 2.8, 1e-12);
  EXPECT_EQ(value("lam_max"), 1.03);
  EXPECT_EQ(value("c4"), 61.44);
  // One fibre row per element, lid 1..n in order; one displacement row per bone-B node.
  const std::regex row("<e lid=\"(\\d+)\">([^<]*)</e>");
  std::size_t n = 0;
  for (auto it = std::sregex_iterator(t.begin(), t.end(), row); it != std::sregex_iterator(); ++it)
  {
    EXPECT_EQ(std::stoul((*it)[1]), ++n);
    const auto v = numbers((*it)[2]);
    EXPECT_LT((Vec3(v[0], v[1], v[2]) - Vec3::UnitX()).norm(), 1e-12);
  }
  EXPECT_EQ(n, s.mesh.tets.size());
  const std::regex disp("<n lid=\"(\\d+)\">([^<]*)</n>");
  std::vector<double> u;
  for (auto it = std::sregex_iterator(t.begin(), t.end(), disp); it != std::sregex_iterator(); ++it)
    u.push_back(std::strtod((*it)[2].str().c_str(), nullptr));
  ASSERT_EQ(u.size(), 3 * sets[1].nodes.size());
  for (std::size_t i = 0; i < u.size(); ++i) // x rows first (0.02 x 30 mm), then y and z
    EXPECT_NEAR(u[i], i < sets[1].nodes.size() ? 0.6 : 0.0, 1e-12);
}

TEST(FEExport, StaticModelRefusesWhatCannotBeAModel)
{
  const Slab s = awkwardSlab();
  using ligament::testing::contains;
  using ligament::testing::messageOf;
  std::vector<int> noB = s.labels;
  for (int& l : noB)
    if (l == 2)
      l = 0;
  std::string m = messageOf([&] { makeStaticModel(s.mesh, noB, {}, 0.02, {}, "Abaqus writer (CB)"); });
  EXPECT_TRUE(contains(m, "Abaqus writer (CB)") && contains(m, "bone B") &&
    contains(m, "export the mesh only")) << m;
  // A mesh-only export of the same mesh still works.
  TempDir dir;
  writeAbaqus((dir.path / "mesh.inp").string(), s.mesh, labelNodeSets(noB, { "A", "B" }));
  EXPECT_TRUE(fs::exists(dir.path / "mesh.inp"));
  FEMaterial bad;
  bad.fiberModulus = 5; // below E2 = 11
  m = messageOf([&] { makeStaticModel(s.mesh, s.labels, bad, 0.02, {}, "w"); });
  EXPECT_TRUE(contains(m, "must exceed TransverseModulus")) << m;
  bad = {};
  bad.transversePoissonRatio = 1.0;
  EXPECT_TRUE(contains(messageOf([&] { makeStaticModel(s.mesh, s.labels, bad, 0.02, {}, "w"); }),
    "TransversePoissonRatio"));
  bad = {};
  bad.bulkModulus = -1;
  EXPECT_TRUE(contains(messageOf([&] { makeStaticModel(s.mesh, s.labels, bad, 0.02, {}, "w"); }),
    "BulkModulus"));
  bad = {};
  bad.axialPoissonRatio = 3.0; // nu12^2 > (1 - nu23) E1 / (2 E2) = 4.5
  EXPECT_TRUE(contains(messageOf([&] { makeStaticModel(s.mesh, s.labels, bad, 0.02, {}, "w"); }),
    "not positive definite"));
  bad = {};
  bad.axialShearModulus = std::nan("");
  EXPECT_TRUE(contains(messageOf([&] { makeStaticModel(s.mesh, s.labels, bad, 0.02, {}, "w"); }),
    "not a number"));
  for (double strain : { 0.0, -0.01, 0.5, std::nan("") })
    EXPECT_TRUE(contains(messageOf([&] { makeStaticModel(s.mesh, s.labels, {}, strain, {}, "w"); }),
      "Strain"));
  // Given fibres: one per element, non-zero.
  EXPECT_TRUE(contains(messageOf([&] {
    makeStaticModel(s.mesh, s.labels, {}, 0.02, std::vector<Vec3>(3, Vec3::UnitX()), "w");
  }), "one per element"));
  std::vector<Vec3> fib(s.mesh.tets.size(), Vec3::UnitY());
  fib[5] = Vec3::Zero();
  EXPECT_TRUE(contains(messageOf([&] { makeStaticModel(s.mesh, s.labels, {}, 0.02, fib, "w"); }),
    "element 6"));
  // Given fibres are used (normalised); the displacement stays along the geometric fibre.
  fib[5] = Vec3(0, 3, 0);
  const FEStaticModel given = makeStaticModel(s.mesh, s.labels, {}, 0.02, fib, "w");
  EXPECT_EQ(given.fiber[5], Vec3::UnitY());
  for (std::size_t i = 0; i < s.labels.size(); ++i)
    if (s.labels[i] == 2)
      EXPECT_LT((given.displacement[i] - Vec3(0.6, 0, 0)).norm(), 1e-12);
}

namespace
{
/// The text between <tag> and </tag> of the first such element of a .feb, as a number.
double febValue(const std::string& t, const std::string& tag)
{
  const auto a = t.find("<" + tag + ">");
  EXPECT_NE(a, std::string::npos) << tag;
  return a == std::string::npos ? std::nan("") : std::strtod(t.c_str() + a + tag.size() + 2, nullptr);
}

std::string febText(const Slab& s, const FEMaterial& mat, const fs::path& file)
{
  const FEStaticModel model = makeStaticModel(s.mesh, s.labels, mat, 0.02, {}, "test");
  FEExportOptions opt;
  opt.partName = "CB";
  opt.model = &model;
  writeFEBio(file.string(), s.mesh, labelNodeSets(s.labels, { "Radius_contact", "Ulna_contact" }), opt);
  return slurp(file);
}
} // namespace

TEST(FEExport, BulkModulusIsWrittenAndDefaultsToFiftyShearModuli)
{
  TempDir dir;
  const Slab s = awkwardSlab();
  // A given bulk modulus goes into <k> as it is; the matrix (c1) does not change.
  FEMaterial mat;
  mat.bulkModulus = 512.25;
  std::string t = febText(s, mat, dir.path / "k.feb");
  EXPECT_EQ(febValue(t, "k"), 512.25);
  EXPECT_NEAR(febValue(t, "c1"), 11.0 / 2.8 / 2.0, 1e-14);
  EXPECT_EQ(mat.febioBulkModulus(), 512.25);
  // 0 (the default): 50 x the matrix shear modulus mu = E2 / (2 (1 + nu23)), here with a
  // nu23 above 0.5 (legal for a transversely isotropic matrix) and another E2.
  mat = {};
  mat.transverseModulus = 8.0;
  mat.transversePoissonRatio = 0.7;
  mat.axialShearModulus = 3.0;
  t = febText(s, mat, dir.path / "default.feb");
  const double mu = 8.0 / (2.0 * 1.7);
  EXPECT_NEAR(febValue(t, "c1"), mu / 2.0, 1e-14);
  EXPECT_NEAR(febValue(t, "k"), 50.0 * mu, 1e-12);
  EXPECT_NEAR(febValue(t, "c5"), 166.0 - 8.0, 1e-12);
  // A negative nu23 is accepted as well: mu = 11 / (2 x 0.5) = 11, k = 550.
  mat = {};
  mat.transversePoissonRatio = -0.5;
  mat.axialShearModulus = 11.0;
  t = febText(s, mat, dir.path / "auxetic.feb");
  EXPECT_NEAR(febValue(t, "k"), 550.0, 1e-12);
}

TEST(FEExport, TransversePoissonRatioInsideMinusOneToOneIsWritten)
{
  TempDir dir;
  const Slab s = awkwardSlab();
  for (double nu23 : { -0.9, 0.0, 0.45, 0.6, 0.9 })
  {
    FEMaterial mat;
    mat.transversePoissonRatio = nu23;
    const FEStaticModel model = makeStaticModel(s.mesh, s.labels, mat, 0.02, {}, "test");
    FEExportOptions opt;
    opt.partName = "CB";
    opt.model = &model;
    const fs::path file = dir.path / "cb.inp";
    writeAbaqus(file.string(), s.mesh, labelNodeSets(s.labels, { "Radius_contact", "Ulna_contact" }), opt);
    // The constants after *ELASTIC: E1 E2 E3 nu12 nu13 nu23 G12 G13 / G23 T.
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line) && line != "*ELASTIC, TYPE=ENGINEERING CONSTANTS")
      ;
    std::string first, second;
    ASSERT_TRUE(std::getline(in, first) && std::getline(in, second)) << nu23;
    const auto c = numbers(first);
    ASSERT_EQ(c.size(), 8u);
    EXPECT_EQ(c[5], nu23);
    EXPECT_NEAR(numbers(second)[0], 11.0 / (2.0 * (1.0 + nu23)), 1e-14) << nu23; // G23
  }
}

TEST(FEExport, RefusedBulkModulusAndTransversePoissonRatioSayWhy)
{
  const Slab s = awkwardSlab();
  using ligament::testing::contains;
  using ligament::testing::messageOf;
  auto refusal = [&](const FEMaterial& m) {
    return messageOf([&] { makeStaticModel(s.mesh, s.labels, m, 0.02, {}, "FEBio writer (CB)"); });
  };
  FEMaterial bad;
  bad.bulkModulus = -2.5;
  std::string m = refusal(bad);
  EXPECT_TRUE(contains(m, "FEBio writer (CB)") &&
    contains(m, "BulkModulus is -2.5 MPa; give 0 (50 x the matrix shear modulus) or a positive value"))
    << m;
  for (double k : { std::nan(""), HUGE_VAL, -HUGE_VAL })
  {
    bad.bulkModulus = k;
    m = refusal(bad);
    EXPECT_TRUE(contains(m, "BulkModulus is not a number; set a finite value")) << m;
  }
  bad = {};
  for (double nu23 : { -1.0, 1.0, 1.5, -3.0 })
  {
    bad.transversePoissonRatio = nu23;
    m = refusal(bad);
    EXPECT_TRUE(contains(m, "TransversePoissonRatio is " + feNumber(nu23) + "; it must lie in (-1, 1)"))
      << m;
  }
  // Inside (-1, 1) but with nu12 = 0.4 no longer positive definite:
  // nu12^2 = 0.16 > (1 - 0.99) x 166 / 22 = 0.075.
  bad.transversePoissonRatio = 0.99;
  m = refusal(bad);
  EXPECT_TRUE(contains(m, "not positive definite") && contains(m, "AxialPoissonRatio")) << m;
}
