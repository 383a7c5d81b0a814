// libFuzzer target for the FE writers (FEExport: writeFEBio, writeAbaqus, boundaryFaces,
// labelNodeSets, feName) on a TetMesh, node labels, set and part names built from the fuzz
// bytes (coordinates on a small grid or special values NaN/Inf/1e300, indices around the
// valid range). Properties checked:
//   - bad meshes end in InputError only (no crash, no sanitizer report, no other exception);
//   - a refused write leaves no file (and no temporary file) behind;
//   - a written file exists, and the boundary faces are consistent: each is a face of its
//     tetrahedron, and 4 x tetrahedra - boundary faces is even (interior faces pair up);
//   - static models (makeStaticModel: the fibre field of the labels, fuzzed material values,
//     bulk modulus included, and strain) end in InputError or give unit fibres, finite
//     displacements and a finite positive FEBio bulk modulus, and their files are written
//     under the same rules.
#include "FEExport.h"
#include "fuzz_common.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <exception>
#include <limits>

using namespace ligament;

namespace
{
double coordinate(FuzzedDataProvider& fdp)
{
  switch (fdp.ConsumeIntegralInRange<int>(0, 15))
  {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -1e300;
    case 3: return fdp.ConsumeFloatingPoint<double>();
    case 4: return 1e-300;
    default: return 0.5 * fdp.ConsumeIntegralInRange<int>(-6, 6);
  }
}

template <typename Write>
void tryWrite(Write write, const std::string& path, const std::string& what)
{
  try
  {
    write(path);
  }
  catch (const InputError&)
  {
    if (fuzz::filesInWorkDir() != 0)
      fuzz::finding(what + ": a refused write left a file behind");
    return;
  }
  catch (const std::exception& e)
  {
    fuzz::finding(what + " threw a non-InputError exception: " + e.what());
  }
  if (!std::filesystem::exists(path) || fuzz::filesInWorkDir() != 1)
    fuzz::finding(what + ": a successful write did not leave exactly the file");
  std::filesystem::remove(path);
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  FuzzedDataProvider fdp(data, size);
  TetMesh mesh;
  const int n = fdp.ConsumeIntegralInRange<int>(0, 24);
  for (int i = 0; i < n; ++i)
    mesh.points.emplace_back(coordinate(fdp), coordinate(fdp), coordinate(fdp));
  const int nt = fdp.ConsumeIntegralInRange<int>(0, 16);
  for (int t = 0; t < nt; ++t)
  {
    std::array<int, 4> tet;
    for (int& v : tet)
      v = fdp.ConsumeIntegralInRange<int>(-1, n);
    mesh.tets.push_back(tet);
  }
  std::vector<int> labels;
  if (fdp.ConsumeBool())
    for (int i = 0; i < n; ++i)
      labels.push_back(fdp.ConsumeIntegralInRange<int>(-1, 3));
  std::vector<std::string> names;
  const int nn = fdp.ConsumeIntegralInRange<int>(0, 3);
  for (int k = 0; k < nn; ++k)
    names.push_back(fdp.ConsumeRandomLengthString(12));
  FEExportOptions options;
  if (fdp.ConsumeBool())
    options.partName = fdp.ConsumeRandomLengthString(12);
  if (fdp.ConsumeBool())
    options.surfaceName = fdp.ConsumeRandomLengthString(12);
  if (fdp.ConsumeBool())
    options.heading = fdp.ConsumeRandomLengthString(40);

  std::vector<FENodeSet> sets = labelNodeSets(labels, names);
  if (fdp.ConsumeBool() && !sets.empty()) // a hand-made set, possibly out of range
    sets[0].nodes.push_back(fdp.ConsumeIntegralInRange<int>(-1, n));

  try
  {
    const std::vector<BoundaryFace> faces = boundaryFaces(mesh);
    if ((4 * mesh.tets.size() - faces.size()) % 2 != 0)
      fuzz::finding("boundaryFaces: 4 x tets - boundary faces is odd");
    for (const BoundaryFace& f : faces)
    {
      if (f.tet < 0 || f.tet >= static_cast<int>(mesh.tets.size()) || f.face < 0 || f.face > 3)
        fuzz::finding("boundaryFaces: face out of range");
      for (int v : f.nodes)
        if (std::find(mesh.tets[f.tet].begin(), mesh.tets[f.tet].end(), v) == mesh.tets[f.tet].end())
          fuzz::finding("boundaryFaces: a face node is not a node of its tetrahedron");
    }
  }
  catch (const InputError&)
  {
  }
  catch (const std::exception& e)
  {
    fuzz::finding(std::string("boundaryFaces threw a non-InputError exception: ") + e.what());
  }

  FEStaticModel model;
  if (fdp.ConsumeBool())
  {
    FEMaterial mat;
    auto value = [&](double typical) {
      return fdp.ConsumeBool() ? typical : coordinate(fdp) * typical;
    };
    mat.fiberModulus = value(166.0);
    mat.transverseModulus = value(11.0);
    mat.axialPoissonRatio = value(0.4);
    mat.transversePoissonRatio = value(0.4);
    mat.axialShearModulus = value(3.9);
    mat.bulkModulus = fdp.ConsumeBool() ? 0.0 : coordinate(fdp) * 200.0;
    const double strain = fdp.ConsumeBool() ? 0.02 : coordinate(fdp) * 0.02;
    try
    {
      model = makeStaticModel(mesh, labels, mat, strain, {}, "fuzz");
      for (const Vec3& f : model.fiber)
        if (!(std::abs(f.norm() - 1.0) < 1e-9))
          fuzz::finding("makeStaticModel: a fibre direction is not a unit vector");
      for (const Vec3& u : model.displacement)
        if (!u.allFinite())
          fuzz::finding("makeStaticModel: a displacement is not finite");
      const double k = model.material.febioBulkModulus();
      if (!(std::isfinite(k) && k > 0))
        fuzz::finding("makeStaticModel: FEBio's bulk modulus is not finite and positive");
      options.model = &model;
      sets = labelNodeSets(labels, { "A_contact", "B_contact" });
    }
    catch (const InputError&)
    {
    }
    catch (const std::exception& e)
    {
      fuzz::finding(std::string("makeStaticModel threw a non-InputError exception: ") + e.what());
    }
  }

  const std::string dir = fuzz::workDir().string();
  tryWrite([&](const std::string& p) { writeFEBio(p, mesh, sets, options); }, dir + "/m.feb",
    "writeFEBio");
  tryWrite([&](const std::string& p) { writeAbaqus(p, mesh, sets, options); }, dir + "/m.inp",
    "writeAbaqus");
  return 0;
}
