// Shape-model files in the Statismo HDF5 layout, version 0.9 (as written by Statismo's
// vtkStandardMeshRepresenter and read by Statismo and Scalismo). See docs/ShapeModelFiles.md.
//
//   /version/majorVersion, /version/minorVersion   int32 scalars 0 and 9
//   /representer          attributes name, version, datasetType (strings)
//   /representer/points   float32 [3, N]   reference vertices (row x, row y, row z)
//   /representer/cells    uint32  [3, M]   triangles
//   /model/mean           float32 [3N]     absolute coordinates, x0 y0 z0 x1 ...
//   /model/pcaBasis       float32 [3N, k]  orthonormal columns
//   /model/pcaVariance    float32 [k]
//   /model/noiseVariance  float32 scalar
//   /modelinfo/...        build-time, scores, modelBuilder-0/{builderName, buildTime,
//                         parameters/, dataInfo/} (fixed-length string datasets)
//   /landmarks/...        LigamentModeling only (ignored by Statismo and Scalismo):
//                         labels (strings [L]), pointIds (int32 [L]), positions (float32 [3, L])
//
// Values are float32 in the file: a written and read-back model holds the float32-rounded
// values, and writing that model again gives byte-identical files (no timestamps are stored
// in the HDF5 object headers; /modelinfo/build-time is the model's buildTime).
#pragma once

#include "ShapeModel.h"

#include <string>
#include <vector>

namespace ligament
{

/// Checks a model before it is written (sizes, finite values, non-negative variances,
/// triangle and landmark indices, parameter names). Throws InputError naming `what`.
void validateShapeModel(const ShapeModel& model, const std::string& what);

/// Writes `model` to `path` (Statismo 0.9 layout plus the /landmarks group). Atomic: the data
/// go to a temporary file in the same folder which is then renamed over `path`, so a reader
/// never sees a half-written model. When the model has landmarks and `landmarkSidecar` is
/// true, also writes landmarkSidecarPath(path) (Scalismo landmark JSON), atomically too.
/// An empty model.buildTime is written as the current UTC time (ISO 8601).
/// Throws InputError (invalid model, folder not writable, disk full ...).
void writeStatismoModel(const ShapeModel& model, const std::string& path,
  bool landmarkSidecar = true);

/// Reads a model written by writeStatismoModel, Statismo (vtkStandardMeshRepresenter, 0.9)
/// or Scalismo (triangle-mesh models). Validates everything and throws InputError saying
/// what is wrong with which file and what to do: missing or unreadable file, not an HDF5
/// file, truncated file, missing groups or datasets, wrong dtypes or shapes, inconsistent
/// sizes, indices out of range, negative or non-finite variances, unsupported versions.
/// A basis whose columns are not orthonormal (|B^T B - I| > 1e-3) is accepted with a warning.
/// Landmarks come from the /landmarks group, or else from the sidecar JSON if there is one
/// (point id = nearest reference vertex).
ShapeModel readStatismoModel(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// True when `path` is an HDF5 file with /representer and /model groups (cheap check,
/// never throws; for reader factories).
bool isStatismoModelFile(const std::string& path);

/// `<folder>/<stem>.landmarks.json` for `<folder>/<stem>.h5` (any other name: path + ".landmarks.json").
std::string landmarkSidecarPath(const std::string& modelPath);

/// Scalismo landmark JSON: [{"id": label, "coordinates": [x, y, z]}, ...]. Written atomically.
/// Coordinates at float32 precision (as the model file), or, with `exactDoubles`, as the
/// shortest text that reads back to the same double (landmark files, LandmarkIO.h).
void writeLandmarksJson(const std::vector<ModelLandmark>& landmarks, const std::string& path,
  bool exactDoubles = false);

/// Reads a Scalismo landmark JSON file (other keys, such as "uncertainty", are ignored);
/// point ids are -1. The one reader of this format: shape-model sidecars and LandmarkIO's
/// .json landmark files (JSON parsed with nlohmann-json). Throws InputError naming the file
/// and the line and column (syntax errors) or the entry (missing or mistyped keys).
std::vector<ModelLandmark> readLandmarksJson(const std::string& path);

} // namespace ligament
