/**
 * @class vtkLandmarkWriter
 * @brief Writes a labelled point set as a landmark file; the format comes from the file
 * extension: .mrk.json (3D Slicer markups, LPS), .fcsv (Slicer fiducial CSV, LPS), .json
 * (Scalismo landmarks), .pp (MeshLab picked points), .csv (label,x,y,z).
 *
 * Input: any vtkPointSet; labels from the string point array `Label` (missing: L0, L1, ...).
 * Coordinates are written as given (mm, mesh frame), with round-trip-exact numbers. The file
 * is written to a temporary file in the same folder and renamed (ligament::writeLandmarks,
 * Filters/Core/io/LandmarkIO.h). Duplicate or empty labels and non-finite points are refused.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentWriter.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkLandmarkWriter : public vtkLigamentWriter
{
public:
  static vtkLandmarkWriter* New();
  vtkTypeMacro(vtkLandmarkWriter, vtkLigamentWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkLandmarkWriter();
  ~vtkLandmarkWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteLigamentData() override;


private:
  vtkLandmarkWriter(const vtkLandmarkWriter&) = delete;
  void operator=(const vtkLandmarkWriter&) = delete;
};
