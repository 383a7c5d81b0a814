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

struct FEExportOptions
{
  std::string partName = "Ligament";        ///< FEBio Nodes/Elements name, Abaqus element set
  std::string surfaceName = "OuterSurface"; ///< the boundary surface
  std::string heading = "LigamentModeling tetrahedral ligament mesh (mm)";
};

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
/// ids 1-based). Materials, domains and boundary conditions are left to the FE model.
/// The file is written to a temporary file in the same folder and renamed over `path`.
/// Throws InputError for an empty mesh, inverted or bad elements, or an unwritable path.
void writeFEBio(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options = {});

/// Writes an Abaqus input file (*NODE, *ELEMENT TYPE=C3D4, *NSET per node set, one *ELSET per
/// face number and an element-based *SURFACE). Same atomic write and errors as writeFEBio.
void writeAbaqus(const std::string& path, const TetMesh& mesh, const std::vector<FENodeSet>& sets,
  const FEExportOptions& options = {});

} // namespace ligament
