// Landmark files: 3D Slicer markups JSON (.mrk.json) and fiducial CSV (.fcsv), Scalismo
// landmark JSON (.json), MeshLab picked points (.pp) and plain CSV (label,x,y,z).
// See docs/LandmarkFiles.md.
//
// Units: millimetres, as everywhere in LigamentModeling; no unit conversion is done.
// Coordinates are taken as given in the frame of the bone meshes, which LigamentModeling
// assumes to be LPS (the frame ITK, Scalismo and Slicer >= 4.11 use for saved files). Slicer
// files state their frame: RAS positions are converted to LPS on reading (x and y negated;
// RAS <-> LPS flips x and y), and Slicer files are always written as LPS. Scalismo, MeshLab
// and CSV files carry no frame and are read and written unchanged.
#pragma once

#include "Mesh.h"

#include <string>
#include <vector>

namespace ligament
{

struct Landmark
{
  std::string label;
  Vec3 position = Vec3::Zero(); ///< mm, mesh frame (LPS)
};

enum class LandmarkFormat
{
  SlicerJson,   ///< .mrk.json
  SlicerFcsv,   ///< .fcsv
  ScalismoJson, ///< .json (other than .mrk.json)
  MeshLabPP,    ///< .pp
  Csv           ///< .csv, header label,x,y,z
};

/// Format from the file name's extension (case-insensitive). Throws InputError for any
/// other extension, listing the supported ones.
LandmarkFormat landmarkFormatFromPath(const std::string& path);

/// Short name of a format ("Slicer markups JSON", ...).
std::string landmarkFormatName(LandmarkFormat format);

/// Checks labels (non-empty, unique, no leading/trailing white space, no control characters)
/// and positions (finite) and that there is at least one landmark. Throws InputError naming `what`.
void validateLandmarks(const std::vector<Landmark>& landmarks, const std::string& what);

/// Reads a landmark file in the format of its extension (or the given one). Strict: syntax
/// errors, missing fields, non-numeric or non-finite coordinates, duplicate labels and empty
/// files throw InputError naming the file, the line or field, and what to do.
std::vector<Landmark> readLandmarks(const std::string& path);
std::vector<Landmark> readLandmarks(const std::string& path, LandmarkFormat format);

/// Writes landmarks (validated first) in the format of the extension (or the given one), with
/// round-trip-exact numbers (shortest representation that reads back to the same double).
/// Atomic: a temporary file in the same folder is renamed over `path`.
void writeLandmarks(const std::string& path, const std::vector<Landmark>& landmarks);
void writeLandmarks(
  const std::string& path, const std::vector<Landmark>& landmarks, LandmarkFormat format);

/// True when `path` has a landmark extension and reads as a valid landmark file of that
/// format (never throws; for reader factories, so that other .json or .csv files are left
/// to other readers).
bool isLandmarkFile(const std::string& path);

/// Shortest decimal text that reads back (strtod) to exactly `v`.
std::string formatExact(double v);

} // namespace ligament
