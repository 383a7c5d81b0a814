/**
 * @class vtkLandmarkReader
 * @brief Reads a landmark file: 3D Slicer markups (.mrk.json, .fcsv), Scalismo landmarks
 * (.json), MeshLab picked points (.pp) or CSV (label,x,y,z).
 *
 * Output: vtkPolyData with one point and one vertex cell per landmark, in file order, and the
 * string point array `Label`; field data `LandmarkFormat` (the format's name). Coordinates in
 * mm in the mesh frame (LPS): Slicer RAS files are converted (x and y negated). The format
 * comes from the extension. Reading is ligament::readLandmarks (Filters/Core/io/LandmarkIO.h);
 * see docs/LandmarkFiles.md.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentReader.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkLandmarkReader : public vtkLigamentReader
{
public:
  static vtkLandmarkReader* New();
  vtkTypeMacro(vtkLandmarkReader, vtkLigamentReader);

  /// 1 when the file has a landmark extension and parses as a valid landmark file of that
  /// format (so other .json or .csv files are left to other readers).
  int CanReadFile(const char* fileName);

protected:
  vtkLandmarkReader();
  ~vtkLandmarkReader() override;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;


private:
  vtkLandmarkReader(const vtkLandmarkReader&) = delete;
  void operator=(const vtkLandmarkReader&) = delete;
};
