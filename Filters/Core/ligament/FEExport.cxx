#include "FEExport.h"

#include "AtomicFile.h"
#include "TextFormat.h"

#include "FiberField.h"
#include "MeshChecks.h"

#include <Eigen/Eigenvalues>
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

/// The text of a number for the files (feNumber): at most `maxChars` characters.
struct Num
{
  char buf[40];
  explicit Num(double v, int maxChars = 20)
  {
    const std::string s = feNumber(v, maxChars);
    std::snprintf(buf, sizeof buf, "%s", s.c_str());
  }
};

/// A unit vector perpendicular to the unit vector a (the local 2-axis of the orientations).
Vec3 across(const Vec3& a)
{
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(a[i]) < std::abs(a[k]))
      k = i;
  Vec3 e = Vec3::Zero();
  e[k] = 1.0;
  return a.cross(e).normalized();
}

/// Components below 1e-15 in magnitude written as 0 (keeps orientation data lines short).
double tidy(double v)
{
  return std::abs(v) < 1e-15 ? 0.0 : v;
}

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

std::string feNumber(double v, int maxChars)
{
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
  *r.ptr = '\0';
  if (r.ptr - buf <= maxChars)
    return buf;
  for (int digits = 12; digits >= 1; --digits)
  {
    const int n = std::snprintf(buf, sizeof buf, "%.*e", digits, v);
    if (n <= maxChars)
      return buf;
  }
  return buf;
}

void validateMaterial(const FEMaterial& m, const std::string& what)
{
  auto bad = [&](const std::string& msg) { throw InputError(what + ": " + msg); };
  const std::pair<const char*, double> values[] = { { "FiberModulus", m.fiberModulus },
    { "TransverseModulus", m.transverseModulus }, { "AxialPoissonRatio", m.axialPoissonRatio },
    { "TransversePoissonRatio", m.transversePoissonRatio },
    { "AxialShearModulus", m.axialShearModulus }, { "FiberToeStretch", m.fiberToeStretch },
    { "FiberToeExponent", m.fiberToeExponent }, { "BulkModulus", m.bulkModulus } };
  for (const auto& [name, v] : values)
    if (!std::isfinite(v))
      bad(std::string(name) + " is not a number; set a finite value");
  for (const auto& [name, v] :
    { std::pair<const char*, double>{ "FiberModulus", m.fiberModulus },
      { "TransverseModulus", m.transverseModulus }, { "AxialShearModulus", m.axialShearModulus } })
    if (!(v > 0))
      bad(std::string(name) + " is " + feNumber(v) + " MPa; a modulus must be positive");
  if (!(m.fiberModulus > m.transverseModulus))
    bad("FiberModulus (" + feNumber(m.fiberModulus) + " MPa) must exceed TransverseModulus (" +
      feNumber(m.transverseModulus) + " MPa): the material is stiff along its fibres and soft "
      "across them");
  if (!(m.transversePoissonRatio > -1 && m.transversePoissonRatio < 1))
    bad("TransversePoissonRatio is " + feNumber(m.transversePoissonRatio) + "; it must lie in "
      "(-1, 1) (transverse isotropy: G23 = E2 / (2 (1 + nu23)) > 0 and a positive definite "
      "compliance)");
  if (m.bulkModulus < 0)
    bad("BulkModulus is " + feNumber(m.bulkModulus) + " MPa; give 0 (50 x the matrix shear "
      "modulus) or a positive value");
  // Positive definite normal compliance of the transversely isotropic material.
  const double e1 = m.fiberModulus, e2 = m.transverseModulus;
  const double n12 = m.axialPoissonRatio, n23 = m.transversePoissonRatio;
  Eigen::Matrix3d S;
  S << 1 / e1, -n12 / e1, -n12 / e1, -n12 / e1, 1 / e2, -n23 / e2, -n12 / e1, -n23 / e2, 1 / e2;
  if (!(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff() > 0))
    bad("the elastic constants are not positive definite (AxialPoissonRatio " + feNumber(n12) +
      " is too large for E1 " + feNumber(e1) + " and E2 " + feNumber(e2) + " MPa: it must satisfy "
      "nu12^2 < (1 - nu23) E1 / (2 E2)); use a smaller AxialPoissonRatio");
  if (!(m.fiberToeStretch > 1.0 && m.fiberToeStretch <= 1.5))
    bad("FiberToeStretch is " + feNumber(m.fiberToeStretch) + "; it must lie in (1, 1.5] (the "
      "fibre stretch where the toe region ends, e.g. 1.03)");
  if (!(m.fiberToeExponent > 0 && m.fiberToeExponent <= 1000))
    bad("FiberToeExponent is " + feNumber(m.fiberToeExponent) + "; it must lie in (0, 1000]");
}

FEStaticModel makeStaticModel(const TetMesh& mesh, const std::vector<int>& labels,
  const FEMaterial& material, double strain, const std::vector<Vec3>& fibers,
  const std::string& what)
{
  validateMaterial(material, what);
  if (!std::isfinite(strain) || !(strain > 0) || strain > 0.2)
    throw InputError(what + ": Strain is " + feNumber(strain) + "; give a fibre strain in "
      "(0, 0.2] (the material is small-strain linear in CalculiX), e.g. 0.02");
  const FiberField field = fiberField(mesh, labels, what);
  FEStaticModel m;
  m.material = material;
  m.strain = strain;
  m.fiberLength = field.meanLength;
  if (fibers.empty())
    m.fiber = field.direction;
  else
  {
    if (fibers.size() != mesh.tets.size())
      throw InputError(what + ": the cell array FiberDirection has " +
        std::to_string(fibers.size()) + " vectors for " + std::to_string(mesh.tets.size()) +
        " tetrahedra; give one per element or remove it (then it is computed)");
    m.fiber.resize(fibers.size());
    for (std::size_t e = 0; e < fibers.size(); ++e)
    {
      const double n = fibers[e].norm();
      if (!std::isfinite(n) || !(n > 1e-12))
        throw InputError(what + ": FiberDirection of element " + std::to_string(e + 1) +
          " is zero or not finite; give a direction per element or remove the array");
      m.fiber[e] = fibers[e] / n;
    }
  }
  m.displacement.resize(mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    m.displacement[i] = strain * field.nodeRuling[i];
  return m;
}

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

namespace
{
void checkModel(const FEStaticModel& m, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const std::string& what)
{
  validateMaterial(m.material, what);
  if (m.fixedSet >= sets.size() || m.movingSet >= sets.size() || m.fixedSet == m.movingSet ||
    sets[m.fixedSet].nodes.empty() || sets[m.movingSet].nodes.empty())
    throw InputError(what + ": a complete model needs two non-empty contact node sets (bone A "
      "fixed, bone B displaced); the mesh has " + std::to_string(sets.size()) +
      " non-empty sets; export the mesh only or label the contact nodes (BoneContact 1 and 2)");
  if (m.fiber.size() != mesh.tets.size() || m.displacement.size() != mesh.points.size())
    throw InputError(what + ": the model's fibres / displacements do not match the mesh");
  if (!(m.timeSteps >= 1))
    throw InputError(what + ": the number of time steps must be at least 1");
}

/// FEBio uncoupled trans-iso Mooney-Rivlin parameters of the material (see FEMaterial).
struct MooneyRivlin
{
  double c1, c2, c3, c4, c5, lamMax, k;
};

MooneyRivlin mooneyRivlin(const FEMaterial& m)
{
  return { 0.5 * m.matrixShearModulus(), 0.0, 0.0, m.fiberToeExponent,
    m.fiberModulus - m.transverseModulus, m.fiberToeStretch, m.febioBulkModulus() };
}

void writeIds(std::FILE* f, const std::vector<int>& nodes)
{
  for (std::size_t i = 0; i < nodes.size(); ++i)
    std::fprintf(f, i ? ",%d" : "%d", nodes[i] + 1);
}
} // namespace

namespace
{
/// What both writers check and derive first: the mesh, node sets and model checked, the part
/// and surface names, the boundary faces.
struct Checked
{
  const FEStaticModel* model = nullptr;
  std::string part, surface;
  std::vector<BoundaryFace> faces;
};

Checked checkedInput(const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options, const std::string& what)
{
  validateMesh(mesh, what);
  checkSets(sets, mesh.points.size(), what);
  Checked c;
  c.model = options.model;
  if (c.model)
    checkModel(*c.model, mesh, sets, what);
  c.part = feName(options.partName);
  c.surface = feName(options.surfaceName);
  c.faces = boundaryFaces(mesh);
  return c;
}
} // namespace

void writeFEBio(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options)
{
  const std::string what = "FEBio writer";
  const Checked in = checkedInput(mesh, sets, options, what);
  const FEStaticModel* model = in.model;
  const std::string& part = in.part;
  const std::string& surface = in.surface;
  const std::vector<BoundaryFace>& faces = in.faces;
  writeFileAtomically(path, what, [&](std::FILE* f) {
    std::fputs("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n", f);
    std::fprintf(f, "<!-- %s -->\n", commentSafe(options.heading).c_str());
    std::fputs("<febio_spec version=\"4.0\">\n", f);
    std::string fixed, moving, mat;
    if (model)
    {
      fixed = feName(sets[model->fixedSet].name);
      moving = feName(sets[model->movingSet].name);
      mat = feName(part + "_material");
      const MooneyRivlin mr = mooneyRivlin(model->material);
      std::fprintf(f,
        "  <!-- Static model written by LigamentModeling (units mm, N, MPa, s): %s fixed, %s\n"
        "       displaced along the fibres by a fibre strain of %s (mean fibre length %s mm),\n"
        "       ramped over %d time steps. Run: febio4 -i <this file> -->\n",
        fixed.c_str(), moving.c_str(), Num(model->strain).buf, Num(model->fiberLength).buf,
        model->timeSteps);
      std::fputs("  <Module type=\"solid\"/>\n", f);
      std::fputs("  <Material>\n", f);
      std::fprintf(f, "    <material id=\"1\" name=\"%s\" type=\"trans iso Mooney-Rivlin\">\n",
        mat.c_str());
      std::fprintf(f,
        "      <c1>%s</c1>\n      <c2>%s</c2>\n      <c3>%s</c3>\n      <c4>%s</c4>\n"
        "      <c5>%s</c5>\n      <lam_max>%s</lam_max>\n      <k>%s</k>\n",
        Num(mr.c1).buf, Num(mr.c2).buf, Num(mr.c3).buf, Num(mr.c4).buf, Num(mr.c5).buf,
        Num(mr.lamMax).buf, Num(mr.k).buf);
      std::fputs("      <fiber type=\"user\"/>\n    </material>\n  </Material>\n", f);
    }
    std::fputs("  <Mesh>\n", f);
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
      writeIds(f, s.nodes);
      std::fputs("</NodeSet>\n", f);
    }
    std::fprintf(f, "    <Surface name=\"%s\">\n", surface.c_str());
    for (std::size_t i = 0; i < faces.size(); ++i)
      std::fprintf(f, "      <tri3 id=\"%zu\">%d,%d,%d</tri3>\n", i + 1, faces[i].nodes[0] + 1,
        faces[i].nodes[1] + 1, faces[i].nodes[2] + 1);
    std::fputs("    </Surface>\n  </Mesh>\n", f);
    if (model)
    {
      const std::vector<int>& mv = sets[model->movingSet].nodes;
      static const char* axis[3] = { "x", "y", "z" };
      std::fprintf(f, "  <MeshDomains>\n    <SolidDomain name=\"%s\" mat=\"%s\"/>\n  </MeshDomains>\n",
        part.c_str(), mat.c_str());
      std::fputs("  <MeshData>\n", f);
      std::fprintf(f, "    <ElementData type=\"fiber\" elem_set=\"%s\">\n", part.c_str());
      for (std::size_t e = 0; e < model->fiber.size(); ++e)
      {
        const Vec3& a = model->fiber[e];
        std::fprintf(f, "      <e lid=\"%zu\">%s,%s,%s</e>\n", e + 1, Num(tidy(a.x())).buf,
          Num(tidy(a.y())).buf, Num(tidy(a.z())).buf);
      }
      std::fputs("    </ElementData>\n", f);
      for (int d = 0; d < 3; ++d)
      {
        std::fprintf(f, "    <NodeData name=\"%s_u%s\" node_set=\"%s\">\n", moving.c_str(),
          axis[d], moving.c_str());
        for (std::size_t i = 0; i < mv.size(); ++i)
          std::fprintf(f, "      <n lid=\"%zu\">%s</n>\n", i + 1,
            Num(model->displacement[static_cast<std::size_t>(mv[i])][d]).buf);
        std::fputs("    </NodeData>\n", f);
      }
      std::fputs("  </MeshData>\n", f);
      // Bone A held by prescribed zero displacements: FEBio reports reaction forces on
      // prescribed degrees of freedom only (a "zero displacement" bc would log 0).
      std::fputs("  <Boundary>\n", f);
      for (int d = 0; d < 3; ++d)
        std::fprintf(f,
          "    <bc name=\"%s_fixed_%s\" node_set=\"%s\" type=\"prescribed displacement\">\n"
          "      <dof>%s</dof>\n      <value>0</value>\n      <relative>0</relative>\n    </bc>\n",
          fixed.c_str(), axis[d], fixed.c_str(), axis[d]);
      std::fputs("  </Boundary>\n", f);
      std::fputs("  <LoadData>\n    <load_controller id=\"1\" name=\"ramp\" type=\"loadcurve\">\n"
                 "      <interpolate>LINEAR</interpolate>\n      <extend>CONSTANT</extend>\n"
                 "      <points>\n        <pt>0,0</pt>\n        <pt>1,1</pt>\n      </points>\n"
                 "    </load_controller>\n  </LoadData>\n", f);
      std::fputs("  <Step>\n    <step id=\"1\" name=\"pull\">\n      <Control>\n"
                 "        <analysis>STATIC</analysis>\n        <solver type=\"solid\"/>\n", f);
      std::fprintf(f, "        <time_steps>%d</time_steps>\n        <step_size>%s</step_size>\n",
        model->timeSteps, Num(1.0 / model->timeSteps).buf);
      std::fprintf(f,
        "        <time_stepper type=\"default\">\n          <max_retries>5</max_retries>\n"
        "          <opt_iter>10</opt_iter>\n          <dtmin>%s</dtmin>\n"
        "          <dtmax>%s</dtmax>\n        </time_stepper>\n      </Control>\n",
        Num(0.01 / model->timeSteps).buf, Num(1.0 / model->timeSteps).buf);
      std::fputs("      <Boundary>\n", f);
      for (int d = 0; d < 3; ++d)
        std::fprintf(f,
          "        <bc name=\"%s_pulled_%s\" node_set=\"%s\" type=\"prescribed displacement\">\n"
          "          <dof>%s</dof>\n          <value lc=\"1\" type=\"map\">%s_u%s</value>\n"
          "          <relative>0</relative>\n        </bc>\n",
          moving.c_str(), axis[d], moving.c_str(), axis[d], moving.c_str(), axis[d]);
      std::fputs("      </Boundary>\n    </step>\n  </Step>\n", f);
      std::fputs("  <Output>\n    <plotfile type=\"febio\">\n"
                 "      <var type=\"displacement\"/>\n      <var type=\"stress\"/>\n"
                 "      <var type=\"Lagrange strain\"/>\n      <var type=\"reaction forces\"/>\n"
                 "      <var type=\"fiber vector\"/>\n    </plotfile>\n    <logfile>\n", f);
      for (const std::string* set : { &fixed, &moving })
        std::fprintf(f, "      <node_data data=\"Rx;Ry;Rz\" node_set=\"%s\" delim=\",\"/>\n",
          set->c_str());
      std::fputs("    </logfile>\n  </Output>\n", f);
    }
    std::fputs("</febio_spec>\n", f);
  });
}

void writeAbaqus(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options)
{
  const std::string what = "Abaqus writer";
  const Checked in = checkedInput(mesh, sets, options, what);
  const FEStaticModel* model = in.model;
  const std::string& part = in.part;
  const std::string& surface = in.surface;
  const std::vector<BoundaryFace>& faces = in.faces;
  std::vector<int> byFace[4];
  for (const auto& bf : faces)
    byFace[bf.face].push_back(bf.tet + 1);
  writeFileAtomically(path, what, [&](std::FILE* f) {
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
    if (!model)
      return;
    const FEMaterial& m = model->material;
    const std::string fixed = feName(sets[model->fixedSet].name);
    const std::string moving = feName(sets[model->movingSet].name);
    const std::string mat = feName(part + "_MATERIAL");
    const std::string dist = feName(part + "_FIBRES");
    const std::string ori = feName(part + "_ORIENTATION");
    const double g23 = m.matrixShearModulus();
    std::fprintf(f,
      "** Static model (units mm, N, MPa): %s fixed, %s displaced along the fibres by a\n"
      "** fibre strain of %s (mean fibre length %s mm). Run: ccx <jobname>\n",
      fixed.c_str(), moving.c_str(), Num(model->strain).buf, Num(model->fiberLength).buf);
    std::fputs("** Transversely isotropic linear elastic (small strain), local axis 1 = fibre:\n"
               "** E1, E2, E3, nu12, nu13, nu23, G12, G13 / G23\n", f);
    std::fprintf(f, "*MATERIAL, NAME=%s\n*ELASTIC, TYPE=ENGINEERING CONSTANTS\n", mat.c_str());
    std::fprintf(f, "%s, %s, %s, %s, %s, %s, %s, %s\n%s, 0\n", Num(m.fiberModulus).buf,
      Num(m.transverseModulus).buf, Num(m.transverseModulus).buf, Num(m.axialPoissonRatio).buf,
      Num(m.axialPoissonRatio).buf, Num(m.transversePoissonRatio).buf,
      Num(m.axialShearModulus).buf, Num(m.axialShearModulus).buf, Num(g23).buf);
    std::fputs("** Fibre direction per element: a = fibre (local 1), b = a direction across it\n", f);
    std::fprintf(f, "*DISTRIBUTION, NAME=%s\n,1,0,0,0,1,0\n", dist.c_str());
    for (std::size_t e = 0; e < model->fiber.size(); ++e)
    {
      const Vec3& a = model->fiber[e];
      const Vec3 b = across(a);
      std::fprintf(f, "%zu,%s,%s,%s,%s,%s,%s\n", e + 1, Num(tidy(a.x()), 19).buf,
        Num(tidy(a.y()), 19).buf, Num(tidy(a.z()), 19).buf, Num(tidy(b.x()), 19).buf,
        Num(tidy(b.y()), 19).buf, Num(tidy(b.z()), 19).buf);
    }
    std::fprintf(f, "*ORIENTATION, NAME=%s\n%s\n", ori.c_str(), dist.c_str());
    std::fprintf(f, "*SOLID SECTION, ELSET=%s, MATERIAL=%s, ORIENTATION=%s\n", part.c_str(),
      mat.c_str(), ori.c_str());
    std::fprintf(f, "** %s: fixed\n*BOUNDARY\n%s, 1, 3\n", fixed.c_str(),
      fixed.c_str());
    std::fputs("*STEP\n*STATIC\n", f);
    std::fprintf(f, "** %s: displaced by strain x their fibre vector\n*BOUNDARY\n",
      moving.c_str());
    for (int v : sets[model->movingSet].nodes)
    {
      const Vec3& u = model->displacement[static_cast<std::size_t>(v)];
      for (int d = 0; d < 3; ++d)
        std::fprintf(f, "%d, %d, %d, %s\n", v + 1, d + 1, d + 1, Num(u[d]).buf);
    }
    std::fputs("*NODE FILE\nU, RF\n*EL FILE\nS, E\n", f);
    for (const std::string* set : { &fixed, &moving })
      std::fprintf(f, "*NODE PRINT, NSET=%s, TOTALS=ONLY\nRF\n", set->c_str());
    std::fputs("*END STEP\n", f);
  });
}

} // namespace ligament
