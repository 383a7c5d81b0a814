// Step 2c of the method: close a ligament sheet into a solid of a given thickness.
#pragma once

#include "BoneRefinement.h"
#include "Mesh.h"

#include <vector>

namespace ligament
{

class Bone;

struct ExtrusionOptions
{
  /// mm, > 0. Default 1.3 mm: the mean thickness of the interosseous membrane's central band
  /// (Noda et al. 2009); the ExtrudeLigament filter takes its default from here.
  double thickness = 1.3;
  /// false: the sheet is the bottom face (its bone-contact vertices stay exactly on the bone
  /// vertices) and the top face is offset by +thickness along the normals;
  /// true: the sheet is the mid-surface (offsets -t/2 and +t/2).
  bool centered = false;
  /// Smoothing iterations of the extrusion directions (one-ring averages of vertex normals).
  int normalSmoothing = 2;
  /// The bones the ligament inserts into (optional, both or none). With them the solid does
  /// not enter a bone: it lies on the side of the sheet away from each bone's interior (the
  /// sheet is its bottom face at one bone and may be its top face at the other, the side
  /// changing smoothly along the sheet); at every bone-contact vertex of the sheet
  /// (`contact`, per sheet vertex 0 none, 1 bone A, 2 bone B) the other layer's vertex is
  /// laid onto the bone's surface, the thickness along the bone (the insertion footprint:
  /// the solid's end faces lie on the bone), and inserted into the bone as a vertex
  /// (refinedA/B); any other solid vertex that would lie inside a bone is pulled back towards
  /// the sheet until it is outside.
  const Bone* boneA = nullptr;
  const Bone* boneB = nullptr;
  std::vector<int> contact;
};

struct ExtrudedSolid
{
  TriMesh surface;            ///< closed, manifold, outward-oriented
  std::vector<int> sourceVertex; ///< for every solid vertex: the sheet vertex it comes from
  std::vector<int> layer;        ///< 0 bottom, 1 top
  /// With bones: per solid vertex, its vertex of refinedA / refinedB for the footprint
  /// vertices (the other layer's contact vertices laid onto the bone), else -1.
  std::vector<int> footprintVertexId;
  /// With bones: 1 for the contact vertices that lie on their bone (the sheet's own contact
  /// vertices and the footprints), 0 for every other vertex.
  std::vector<char> contactOnBone;
  int movedOntoBone = 0;         ///< solid vertices moved out of a bone onto its surface
  /// With bones: the footprints were laid onto the bones (false: they would fold the offset
  /// surface, the top layer's contact vertices are offsets, not on the bones).
  bool footprint = false;
  RefinedSurface refinedA, refinedB; ///< with bones: the bones with the footprint vertices
  /// The thickness realised away from the bones: distances (mm) from the offset layer's
  /// vertices (neither footprints nor moved onto a bone) to the other layer's surface.
  double thicknessMedian = 0, thicknessMin = 0, thicknessMax = 0;
};

/// Extrudes an open, manifold, consistently oriented sheet along its vertex normals into a
/// watertight prism-layer solid (conforming to the bones when they are given). Throws InputError for a bad sheet or thickness, and
/// AlgorithmError when the thickness folds the offset surface (thickness too large for the
/// sheet's curvature).
ExtrudedSolid extrudeSheet(const TriMesh& sheet, const ExtrusionOptions& options);

} // namespace ligament
