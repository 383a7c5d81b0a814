// Step 4 of the method: export the tetrahedral ligament mesh to finite-element solvers, with
// node sets of the bone-contact nodes (for boundary conditions) and the outer surface.
#pragma once

#include "Mesh.h"

#include <array>
#include <string>
#include <vector>

namespace ligament
{

/// A named set of nodes (0-based node indices, ascending).
struct FENodeSet
{
  std::string name;
  std::vector<int> nodes;
};

/// A boundary triangle of a tetrahedral mesh: face `face` (0..3 = Abaqus C3D4 faces S1..S4:
/// S1 = nodes 1-2-3, S2 = 1-4-2, S3 = 2-4-3, S4 = 3-4-1) of tetrahedron `tet`, with its nodes
/// ordered so that the right-hand-rule normal points out of the mesh.
struct BoundaryFace
{
  int tet = -1;
  int face = -1;
  std::array<int, 3> nodes{ { -1, -1, -1 } };
};

/// The ligament material of a complete FE model (MPa). One description serves both solvers
/// (docs/FEExport.md, "Material"; defaults and their sources there):
/// - CalculiX / Abaqus: small-strain transversely isotropic linear elasticity about the fibre
///   (local axis 1): E1 = fiberModulus, E2 = E3 = transverseModulus, nu12 = nu13 =
///   axialPoissonRatio, nu23 = transversePoissonRatio, G12 = G13 = axialShearModulus,
///   G23 = E2 / (2 (1 + nu23));
/// - FEBio: "trans iso Mooney-Rivlin" whose isotropic matrix has the transverse properties
///   (mu = E2 / (2 (1 + nu23)), c1 = mu / 2, c2 = 0; bulk modulus k = bulkModulus, by default
///   50 mu = 100 c1: nearly incompressible, as the uncoupled formulation intends) and whose
///   fibre, beyond the toe region (stretch > fiberToeStretch), adds c5 = E1 - E2, so that the
///   tangent along the fibres is about E1 there; toe exponent c4 = fiberToeExponent, c3 = 0
///   (FEBio derives it for a continuous slope).
struct FEMaterial
{
  double fiberModulus = 166.0;          ///< E1
  double transverseModulus = 11.0;      ///< E2 = E3
  double axialPoissonRatio = 0.4;       ///< nu12 = nu13
  double transversePoissonRatio = 0.4;  ///< nu23
  double axialShearModulus = 11.0 / 2.8; ///< G12 = G13 (default E2 / (2 (1 + nu23)))
  double fiberToeStretch = 1.03;        ///< FEBio lam_max
  double fiberToeExponent = 61.44;      ///< FEBio c4
  double bulkModulus = 0;               ///< FEBio k; 0: 50 x the matrix shear modulus (100 c1)

  double matrixShearModulus() const { return transverseModulus / (2.0 * (1.0 + transversePoissonRatio)); }
  double febioBulkModulus() const { return bulkModulus > 0 ? bulkModulus : 50.0 * matrixShearModulus(); }
};

/// What makes a mesh a ready-to-run static model: the material, the fibre direction per
/// element, the bone-A contact nodes fixed and the bone-B contact nodes displaced.
struct FEStaticModel
{
  FEMaterial material;
  double strain = 0.02;               ///< fibre strain applied by the displacement
  std::vector<Vec3> fiber;            ///< per element: unit fibre direction (local axis 1)
  std::vector<Vec3> displacement;     ///< per node; used on the moving set's nodes
  std::size_t fixedSet = 0;           ///< index of the fixed node set (bone A)
  std::size_t movingSet = 1;          ///< index of the displaced node set (bone B)
  double fiberLength = 0;             ///< mean fibre length (mm), reported in the files
  int timeSteps = 10;                 ///< FEBio: load steps of the ramp
};

struct FEExportOptions
{
  std::string partName = "Ligament";        ///< FEBio Nodes/Elements name, Abaqus element set
  std::string surfaceName = "OuterSurface"; ///< the boundary surface
  std::string heading = "LigamentModeling tetrahedral ligament mesh (mm)";
  /// null: the mesh only; else a complete static model (see FEStaticModel).
  const FEStaticModel* model = nullptr;
};

/// Throws InputError naming `what` when a material value is not finite, not positive where it
/// must be, or the elastic constants are not positive definite (or not fibre-reinforced:
/// E1 > E2).
void validateMaterial(const FEMaterial& material, const std::string& what);

/// The static model of a tetrahedral ligament mesh with contact labels (1 bone A, 2 bone B):
/// fibres per element (`fibers` if given, one per element, else fiberField), the bone-B
/// contact nodes displaced by strain x their fibre vector (FiberField::nodeRuling), sets 0
/// (bone A, fixed) and 1 (bone B). Throws InputError (naming `what`) for empty contact sets, an
/// undefined fibre direction, a bad material or strain, or bad given fibres.
FEStaticModel makeStaticModel(const TetMesh& mesh, const std::vector<int>& labels,
  const FEMaterial& material, double strain, const std::vector<Vec3>& fibers,
  const std::string& what);

/// Text of a number for FE input files: the shortest text that reads back as the same double
/// when it has at most `maxChars` characters, else 13 significant digits (%.12e, relative
/// error below 5e-14, at most 20 characters). CalculiX reads at most 20 characters of a real.
std::string feNumber(double v, int maxChars = 20);

/// Faces of the tetrahedra that belong to one tetrahedron only, sorted by (tet, face).
/// Throws InputError when a tetrahedron references a node outside the mesh or a face belongs
/// to more than two tetrahedra (duplicate or overlapping elements).
std::vector<BoundaryFace> boundaryFaces(const TetMesh& mesh);

/// One node set per label value 1..names.size(): nodes whose label is k go into the set named
/// names[k-1] (empty sets are left out). `labels` has one value per node (may be empty).
std::vector<FENodeSet> labelNodeSets(const std::vector<int>& labels,
  const std::vector<std::string>& names);

/// A name usable in both formats: letters, digits and '_' (others become '_'), starting with
/// a letter, at most 80 characters. Throws InputError for an empty name.
std::string feName(const std::string& name);

/// Writes an FEBio model (febio_spec 4.0 <Mesh>: Nodes, tet4 Elements, NodeSets, tri3 Surface;
/// ids 1-based). Without options.model that is all (materials, domains and boundary
/// conditions are left to the user); with it a complete static model (Module, Control,
/// Material, MeshDomains, MeshData fibres and displacements, Boundary, LoadData, Step, Output).
/// The file is written to a temporary file in the same folder and renamed over `path`.
/// Throws InputError for an empty mesh, inverted or bad elements, or an unwritable path.
void writeFEBio(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options = {});

/// Writes an Abaqus input file (*NODE, *ELEMENT TYPE=C3D4, *NSET per node set, one *ELSET per
/// face number and an element-based *SURFACE); with options.model also *MATERIAL, per-element
/// *DISTRIBUTION / *ORIENTATION, *SOLID SECTION, *BOUNDARY and a *STEP with output requests
/// (CalculiX 2.20 reads it). Same atomic write and errors as writeFEBio.
void writeAbaqus(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options = {});

} // namespace ligament
