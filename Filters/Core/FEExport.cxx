#include "FEExport.h"

#include "MeshChecks.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ligament
{
namespace
{
/// Local nodes of the Abaqus C3D4 faces S1..S4 and the node opposite each.
constexpr int kFace[4][3] = { { 0, 1, 2 }, { 0, 3, 1 }, { 1, 3, 2 }, { 2, 3, 0 } };
constexpr int kOpposite[4] = { 3, 2, 0, 1 };

/// Shortest text that reads back as exactly the same double.
struct Num
{
  char buf[32];
  explicit Num(double v)
  {
    const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
    *r.ptr = '\0';
  }
};

void validateMesh(const TetMesh& mesh, const std::string& what)
{
  if (mesh.points.empty() || mesh.tets.empty())
    throw InputError(what + ": the mesh is empty (" + std::to_string(mesh.points.size()) +
      " nodes, " + std::to_string(mesh.tets.size()) +
      " tetrahedra); connect the output of Tetrahedralize Ligament");
  requireFinitePoints(mesh.points, what);
  const int n = static_cast<int>(mesh.points.size());
  std::size_t inverted = 0;
  for (const auto& t : mesh.tets)
  {
    for (int v : t)
      if (v < 0 || v >= n)
        throw InputError(what + ": an element references node " + std::to_string(v) +
          " outside 0.." + std::to_string(n - 1) + "; the mesh is corrupt");
    const Vec3& a = mesh.points[static_cast<std::size_t>(t[0])];
    const double vol = (mesh.points[static_cast<std::size_t>(t[1])] - a)
                         .cross(mesh.points[static_cast<std::size_t>(t[2])] - a)
                         .dot(mesh.points[static_cast<std::size_t>(t[3])] - a);
    if (!(vol > 0))
      ++inverted;
  }
  if (inverted)
    throw InputError(what + ": " + std::to_string(inverted) +
      " tetrahedra have zero or negative volume (FE solvers refuse inverted elements); "
      "re-mesh with Tetrahedralize Ligament");
}

void checkSets(const std::vector<FENodeSet>& sets, std::size_t nodes, const std::string& what)
{
  for (const auto& s : sets)
  {
    for (int v : s.nodes)
      if (v < 0 || static_cast<std::size_t>(v) >= nodes)
        throw InputError(what + ": node set '" + s.name + "' holds node " + std::to_string(v) +
          " outside the mesh");
  }
}

/// Writes through `body` to a temporary file in the folder of `path`, then renames it over
/// `path`, so that readers never see a half-written file.
void writeAtomically(const std::string& path, const std::string& what,
  const std::function<void(std::FILE*)>& body)
{
  namespace fs = std::filesystem;
  if (path.empty())
    throw InputError(what + ": no file name given; set FileName");
  const fs::path target(path);
  fs::path folder = target.parent_path();
  if (folder.empty())
    folder = ".";
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(what + ": cannot write '" + path + "': the folder '" + folder.string() +
      "' does not exist; create it or choose another folder");
  if (fs::is_directory(target, ec))
    throw InputError(what + ": cannot write '" + path + "': it is a folder; give a file name");
  std::string tmp = (folder / ("." + target.filename().string() + ".tmpXXXXXX")).string();
  std::vector<char> name(tmp.begin(), tmp.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw InputError(what + ": cannot write in folder '" + folder.string() + "' (" +
      std::strerror(errno) + "); check its permissions or choose another folder");
  tmp = name.data();
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::FILE* f = ::fdopen(fd, "w");
  if (!f)
  {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(what + ": cannot open a temporary file in '" + folder.string() + "'");
  }
  std::vector<char> buffer(1 << 20);
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  try
  {
    body(f);
  }
  catch (...)
  {
    std::fclose(f);
    ::unlink(tmp.c_str());
    throw;
  }
  const bool failed = std::fflush(f) != 0 || std::ferror(f) || ::fsync(fd) != 0;
  const int err = errno;
  if (std::fclose(f) != 0 || failed)
  {
    ::unlink(tmp.c_str());
    throw InputError(what + ": writing '" + path + "' failed (" + std::strerror(err) +
      "); is the disk full?");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(what + ": cannot replace '" + path + "' (" + std::strerror(e) +
      "); check the permissions of the file and folder");
  }
}

std::string xmlEscape(const std::string& s)
{
  std::string o;
  for (char c : s)
  {
    switch (c)
    {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string commentSafe(const std::string& s)
{
  std::string o = s;
  for (std::size_t p; (p = o.find("--")) != std::string::npos;)
    o.replace(p, 2, "- ");
  return o;
}

/// Writes `ids` (1-based) 16 to a line, comma separated (Abaqus data lines).
void writeIdLines(std::FILE* f, const std::vector<int>& ids)
{
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    std::fprintf(f, "%d", ids[i]);
    std::fputs((i + 1 == ids.size() || (i + 1) % 16 == 0) ? "\n" : ", ", f);
  }
}
} // namespace

std::vector<BoundaryFace> boundaryFaces(const TetMesh& mesh)
{
  struct Entry
  {
    std::array<int, 3> key;
    int tet;
    int face;
  };
  const long long n = static_cast<long long>(mesh.points.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (int v : mesh.tets[t])
      if (v < 0 || v >= n)
        throw InputError("FE export: tetrahedron " + std::to_string(t) + " references node " +
          std::to_string(v) + " outside 0.." + std::to_string(n - 1) + "; the mesh is corrupt");
  std::vector<Entry> all;
  all.reserve(4 * mesh.tets.size());
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (int k = 0; k < 4; ++k)
    {
      std::array<int, 3> key;
      for (int j = 0; j < 3; ++j)
        key[static_cast<std::size_t>(j)] = mesh.tets[t][static_cast<std::size_t>(kFace[k][j])];
      std::sort(key.begin(), key.end());
      all.push_back({ key, static_cast<int>(t), k });
    }
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  std::vector<BoundaryFace> out;
  for (std::size_t i = 0; i < all.size();)
  {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].key == all[i].key)
      ++j;
    if (j > i + 2)
      throw InputError("FE export: the face of nodes " + std::to_string(all[i].key[0]) + ", " +
        std::to_string(all[i].key[1]) + ", " + std::to_string(all[i].key[2]) + " belongs to " +
        std::to_string(j - i) + " tetrahedra (at most 2 in a valid mesh): the mesh has "
        "duplicate or overlapping elements; re-mesh with Tetrahedralize Ligament");
    if (j == i + 1)
    {
      const auto& tet = mesh.tets[static_cast<std::size_t>(all[i].tet)];
      const int k = all[i].face;
      BoundaryFace f;
      f.tet = all[i].tet;
      f.face = k;
      for (int m = 0; m < 3; ++m)
        f.nodes[static_cast<std::size_t>(m)] = tet[static_cast<std::size_t>(kFace[k][m])];
      const Vec3& a = mesh.points[static_cast<std::size_t>(f.nodes[0])];
      const Vec3 n = (mesh.points[static_cast<std::size_t>(f.nodes[1])] - a)
                       .cross(mesh.points[static_cast<std::size_t>(f.nodes[2])] - a);
      const Vec3& opposite = mesh.points[static_cast<std::size_t>(tet[static_cast<std::size_t>(kOpposite[k])])];
      if (n.dot(opposite - a) > 0) // normal points into the tetrahedron: flip
        std::swap(f.nodes[1], f.nodes[2]);
      out.push_back(f);
    }
    i = j;
  }
  std::sort(out.begin(), out.end(), [](const BoundaryFace& a, const BoundaryFace& b) {
    return a.tet != b.tet ? a.tet < b.tet : a.face < b.face;
  });
  return out;
}

std::vector<FENodeSet> labelNodeSets(
  const std::vector<int>& labels, const std::vector<std::string>& names)
{
  std::vector<FENodeSet> sets(names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    sets[k].name = names[k];
  for (std::size_t i = 0; i < labels.size(); ++i)
  {
    const int l = labels[i];
    if (l >= 1 && static_cast<std::size_t>(l) <= names.size())
      sets[static_cast<std::size_t>(l - 1)].nodes.push_back(static_cast<int>(i));
  }
  sets.erase(std::remove_if(sets.begin(), sets.end(),
               [](const FENodeSet& s) { return s.nodes.empty(); }),
    sets.end());
  return sets;
}

std::string feName(const std::string& name)
{
  std::string o;
  for (char c : name)
    o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (o.empty())
    throw InputError("FE export: an empty set or surface name was given; give a name");
  if (!std::isalpha(static_cast<unsigned char>(o[0])))
    o = "S_" + o;
  if (o.size() > 80)
    o.resize(80);
  return o;
}

void writeFEBio(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options)
{
  const std::string what = "FEBio writer";
  validateMesh(mesh, what);
  checkSets(sets, mesh.points.size(), what);
  const std::string part = feName(options.partName);
  const std::string surface = feName(options.surfaceName);
  const std::vector<BoundaryFace> faces = boundaryFaces(mesh);
  writeAtomically(path, what, [&](std::FILE* f) {
    std::fputs("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n", f);
    std::fprintf(f, "<!-- %s -->\n", commentSafe(options.heading).c_str());
    std::fputs("<febio_spec version=\"4.0\">\n  <Mesh>\n", f);
    std::fprintf(f, "    <Nodes name=\"%s\">\n", part.c_str());
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
    {
      const Vec3& p = mesh.points[i];
      std::fprintf(f, "      <node id=\"%zu\">%s,%s,%s</node>\n", i + 1, Num(p.x()).buf,
        Num(p.y()).buf, Num(p.z()).buf);
    }
    std::fputs("    </Nodes>\n", f);
    std::fprintf(f, "    <Elements type=\"tet4\" name=\"%s\">\n", part.c_str());
    for (std::size_t e = 0; e < mesh.tets.size(); ++e)
    {
      const auto& t = mesh.tets[e];
      std::fprintf(f, "      <elem id=\"%zu\">%d,%d,%d,%d</elem>\n", e + 1, t[0] + 1, t[1] + 1,
        t[2] + 1, t[3] + 1);
    }
    std::fputs("    </Elements>\n", f);
    for (const auto& s : sets)
    {
      std::fprintf(f, "    <NodeSet name=\"%s\">", xmlEscape(feName(s.name)).c_str());
      for (std::size_t i = 0; i < s.nodes.size(); ++i)
        std::fprintf(f, i ? ",%d" : "%d", s.nodes[i] + 1);
      std::fputs("</NodeSet>\n", f);
    }
    std::fprintf(f, "    <Surface name=\"%s\">\n", surface.c_str());
    for (std::size_t i = 0; i < faces.size(); ++i)
      std::fprintf(f, "      <tri3 id=\"%zu\">%d,%d,%d</tri3>\n", i + 1, faces[i].nodes[0] + 1,
        faces[i].nodes[1] + 1, faces[i].nodes[2] + 1);
    std::fputs("    </Surface>\n  </Mesh>\n</febio_spec>\n", f);
  });
}

void writeAbaqus(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options)
{
  const std::string what = "Abaqus writer";
  validateMesh(mesh, what);
  checkSets(sets, mesh.points.size(), what);
  const std::string part = feName(options.partName);
  const std::string surface = feName(options.surfaceName);
  const std::vector<BoundaryFace> faces = boundaryFaces(mesh);
  std::vector<int> byFace[4];
  for (const auto& bf : faces)
    byFace[bf.face].push_back(bf.tet + 1);
  writeAtomically(path, what, [&](std::FILE* f) {
    std::string heading = options.heading;
    std::replace(heading.begin(), heading.end(), '\n', ' ');
    std::fprintf(f, "*HEADING\n%s\n", heading.c_str());
    std::fputs("** Units: mm. Written by LigamentModeling.\n*NODE, NSET=ALLNODES\n", f);
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
    {
      const Vec3& p = mesh.points[i];
      std::fprintf(f, "%zu, %s, %s, %s\n", i + 1, Num(p.x()).buf, Num(p.y()).buf, Num(p.z()).buf);
    }
    std::fprintf(f, "*ELEMENT, TYPE=C3D4, ELSET=%s\n", part.c_str());
    for (std::size_t e = 0; e < mesh.tets.size(); ++e)
    {
      const auto& t = mesh.tets[e];
      std::fprintf(f, "%zu, %d, %d, %d, %d\n", e + 1, t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1);
    }
    for (const auto& s : sets)
    {
      std::fprintf(f, "*NSET, NSET=%s\n", feName(s.name).c_str());
      std::vector<int> ids(s.nodes.size());
      std::transform(s.nodes.begin(), s.nodes.end(), ids.begin(), [](int v) { return v + 1; });
      writeIdLines(f, ids);
    }
    for (int k = 0; k < 4; ++k)
      if (!byFace[k].empty())
      {
        std::fprintf(f, "*ELSET, ELSET=%s_S%d\n", surface.c_str(), k + 1);
        writeIdLines(f, byFace[k]);
      }
    std::fprintf(f, "*SURFACE, NAME=%s, TYPE=ELEMENT\n", surface.c_str());
    for (int k = 0; k < 4; ++k)
      if (!byFace[k].empty())
        std::fprintf(f, "%s_S%d, S%d\n", surface.c_str(), k + 1, k + 1);
  });
}

} // namespace ligament
