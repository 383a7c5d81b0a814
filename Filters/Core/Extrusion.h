// Step 2c of the method: close a ligament sheet into a solid of a given thickness.
#pragma once

#include "Mesh.h"

#include <vector>

namespace ligament
{

struct ExtrusionOptions
{
  double thickness = 1.0; ///< mm, > 0
  /// false: the sheet is the bottom face (its bone-contact vertices stay exactly on the bone
  /// vertices) and the top face is offset by +thickness along the normals;
  /// true: the sheet is the mid-surface (offsets -t/2 and +t/2).
  bool centered = false;
  /// Smoothing iterations of the extrusion directions (one-ring averages of vertex normals).
  int normalSmoothing = 10;
};

struct ExtrudedSolid
{
  TriMesh surface;            ///< closed, manifold, outward-oriented
  std::vector<int> sourceVertex; ///< for every solid vertex: the sheet vertex it comes from
  std::vector<int> layer;        ///< 0 bottom, 1 top
};

/// Area-weighted vertex normals of a consistently oriented triangle surface (unit length).
std::vector<Vec3> vertexNormals(const TriMesh& mesh);

/// Extrudes an open, manifold, consistently oriented sheet along its vertex normals into a
/// watertight prism-layer solid. Throws InputError for a bad sheet or thickness, and
/// AlgorithmError when the thickness folds the offset surface (thickness too large for the
/// sheet's curvature).
ExtrudedSolid extrudeSheet(const TriMesh& sheet, const ExtrusionOptions& options);

} // namespace ligament
