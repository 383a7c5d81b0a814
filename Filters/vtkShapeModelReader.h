/**
 * @class vtkShapeModelReader
 * @brief Reads a Statismo (0.9) shape model (.h5) and outputs one instance of it.
 *
 * Output port 0 (Instance): the triangle mesh mean + sum_j w_j sqrt(variance_j) basis_j, where
 * w_j are the mode weights in standard deviations (Mode0..Mode9, or SetModeWeight for any
 * mode; missing weights are 0). Point arrays `Mode0`..`Mode<k-1>`: the modes as 3-component
 * displacements scaled by sqrt(variance) (the format vtkShapeModelWriter takes). Field data:
 * `Variance` (k values), `NoiseVariance`, `Rank`, `ModeWeights`, `BuildTime`, `BuilderName`,
 * and the landmarks as `LandmarkLabels` (strings), `LandmarkPointIds`, `LandmarkPositions`.
 * Output port 1 (Landmarks): the model's landmarks as vertices with the string point array
 * `Label` and `PointId`; a landmark attached to a vertex (PointId >= 0) moves with the
 * instance, others stay where they were labelled.
 * The file is read once and cached; changing weights only recomputes the instance.
 * Reading is ligament::readStatismoModel (Filters/Core/io/StatismoIO.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentReader.h"

#include <memory>
#include <string>
#include <vector>

namespace ligament
{
struct ShapeModel;
}

class LIGAMENTMODELINGFILTERS_EXPORT vtkShapeModelReader : public vtkLigamentReader
{
public:
  static vtkShapeModelReader* New();
  vtkTypeMacro(vtkShapeModelReader, vtkLigamentReader);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// 1 when the file is an HDF5 file with /representer and /model (for ParaView's reader factory).
  int CanReadFile(const char* fileName);

  /// Weight of mode `i` in standard deviations (any i >= 0).
  void SetModeWeight(int i, double w);
  double GetModeWeight(int i) const;
  void RemoveAllModeWeights();

  /// The first ten weights, one property each for the GUI sliders.
  void SetMode0(double w) { this->SetModeWeight(0, w); }
  double GetMode0() const { return this->GetModeWeight(0); }
  void SetMode1(double w) { this->SetModeWeight(1, w); }
  double GetMode1() const { return this->GetModeWeight(1); }
  void SetMode2(double w) { this->SetModeWeight(2, w); }
  double GetMode2() const { return this->GetModeWeight(2); }
  void SetMode3(double w) { this->SetModeWeight(3, w); }
  double GetMode3() const { return this->GetModeWeight(3); }
  void SetMode4(double w) { this->SetModeWeight(4, w); }
  double GetMode4() const { return this->GetModeWeight(4); }
  void SetMode5(double w) { this->SetModeWeight(5, w); }
  double GetMode5() const { return this->GetModeWeight(5); }
  void SetMode6(double w) { this->SetModeWeight(6, w); }
  double GetMode6() const { return this->GetModeWeight(6); }
  void SetMode7(double w) { this->SetModeWeight(7, w); }
  double GetMode7() const { return this->GetModeWeight(7); }
  void SetMode8(double w) { this->SetModeWeight(8, w); }
  double GetMode8() const { return this->GetModeWeight(8); }
  void SetMode9(double w) { this->SetModeWeight(9, w); }
  double GetMode9() const { return this->GetModeWeight(9); }

protected:
  vtkShapeModelReader();
  ~vtkShapeModelReader() override;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::vector<double> ModeWeights;

private:
  vtkShapeModelReader(const vtkShapeModelReader&) = delete;
  void operator=(const vtkShapeModelReader&) = delete;

  std::unique_ptr<ligament::ShapeModel> Model; ///< cached model of LoadedFile
  std::string LoadedFile;
  long long LoadedMTime = -1; ///< ns
  long long LoadedSize = -1;
  std::vector<std::string> LoadWarnings;
};
