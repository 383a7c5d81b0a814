/**
 * @class vtkShapeModelWriter
 * @brief Writes a shape model given as a mesh with mode arrays to a Statismo (0.9) .h5 file.
 *
 * Input: a triangle surface (vtkPolyData) whose points are the model mean, with 3-component
 * point arrays `Mode0`, `Mode1`, ... (consecutive from 0) holding each mode scaled by
 * sqrt(variance), and field data `Variance` (one value per mode) and optionally
 * `NoiseVariance`, `BuildTime`, `BuilderName`, and landmarks as `LandmarkLabels`,
 * `LandmarkPointIds`, `LandmarkPositions` (the format of the BuildShapeModel filter and of
 * vtkShapeModelReader's output with all weights at 0). The unit basis is Mode_j / sqrt(Variance_j);
 * the reference mesh is the mean. With landmarks, `<name>.landmarks.json` (Scalismo landmark
 * JSON) is written next to the file. Writing is atomic (temporary file, then rename) and is
 * ligament::writeStatismoModel (Filters/Core/io/StatismoIO.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentWriter.h"

class vtkPolyData;

class LIGAMENTMODELINGFILTERS_EXPORT vtkShapeModelWriter : public vtkLigamentWriter
{
public:
  static vtkShapeModelWriter* New();
  vtkTypeMacro(vtkShapeModelWriter, vtkLigamentWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Also write the Scalismo landmark JSON sidecar when there are landmarks (default on).
  vtkSetMacro(WriteLandmarkFile, bool);
  vtkGetMacro(WriteLandmarkFile, bool);
  vtkBooleanMacro(WriteLandmarkFile, bool);

protected:
  vtkShapeModelWriter();
  ~vtkShapeModelWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteLigamentData() override;

  bool WriteLandmarkFile = true;

private:
  vtkShapeModelWriter(const vtkShapeModelWriter&) = delete;
  void operator=(const vtkShapeModelWriter&) = delete;
};
