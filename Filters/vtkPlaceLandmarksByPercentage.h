/**
 * @class vtkPlaceLandmarksByPercentage
 * @brief Landmarks at percentages of bone length from the distal end, on the crest facing
 * the other bone (mm).
 *
 * Inputs: port 0 Bone, port 1 OtherBone (triangle surfaces, millimetres, the two bones of a
 * pair in one frame). The length axis is the bone's principal axis; the distal end is given
 * (DistalEnd 1 -axis, 2 +axis, 3 the end nearer DistalHint) or detected (0, see
 * ligament::detectDistalEnd). Each landmark is the bone vertex of the cross-section slab
 * (SlabThickness) at its height with the largest projection onto the direction from the
 * bone's section centroid to the other bone's section centroid at that height.
 * Output: vtkPolyData of vertex cells with point arrays `Label` (string), `PercentOfLength`
 * (realised, double), `RequestedPercent` (double), `BoneVertexId` (int); field data
 * `BoneLength`, `DistalEnd` (point), `LengthAxis` (unit, distal to proximal),
 * `DistalEndMethod`, `DistalEndReason`.
 * The algorithm is ligament::placeLandmarksByPercentage (Filters/Core/LandmarkPlacement.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

class LIGAMENTMODELINGFILTERS_EXPORT vtkPlaceLandmarksByPercentage : public vtkPolyDataAlgorithm
{
public:
  static vtkPlaceLandmarksByPercentage* New();
  vtkTypeMacro(vtkPlaceLandmarksByPercentage, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum DistalEndModes
  {
    AUTOMATIC = 0,
    MINUS_AXIS = 1,
    PLUS_AXIS = 2,
    NEARER_HINT = 3
  };

  ///@{ Landmark labels and their percentages of bone length from the distal end.
  void AddLabel(const char* label);
  void ClearLabels();
  void AddPercentage(double percent);
  void ClearPercentages();
  ///@}

  vtkSetMacro(SlabThickness, double);
  vtkGetMacro(SlabThickness, double);
  vtkSetClampMacro(DistalEnd, int, AUTOMATIC, NEARER_HINT);
  vtkGetMacro(DistalEnd, int);
  vtkSetVector3Macro(DistalHint, double);
  vtkGetVector3Macro(DistalHint, double);
  /// OtherBone farther than this from Bone (mm, at the closest) is refused (default 30).
  vtkSetMacro(MaxBoneGap, double);
  vtkGetMacro(MaxBoneGap, double);

protected:
  vtkPlaceLandmarksByPercentage();
  ~vtkPlaceLandmarksByPercentage() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::vector<std::string> Labels;
  std::vector<double> Percentages;
  double SlabThickness = 2.0;
  int DistalEnd = AUTOMATIC;
  double DistalHint[3] = { 0, 0, 0 };
  double MaxBoneGap = 30.0;

private:
  vtkPlaceLandmarksByPercentage(const vtkPlaceLandmarksByPercentage&) = delete;
  void operator=(const vtkPlaceLandmarksByPercentage&) = delete;
};
