/**
 * @class vtkPlaceLandmarksByPercentage
 * @brief Landmarks at percentages of bone length from the distal end, on the crest facing
 * the other bone (mm).
 *
 * Inputs: port 0 Bone, port 1 OtherBone (triangle surfaces, millimetres, the two bones of a
 * pair in one frame). The length axis is the bone's principal axis (or PrepareBone's
 * LengthAxis); the distal end is given (DistalEnd 1 -axis, 2 +axis, 3 the end nearer
 * DistalHint) or detected (0, see ligament::detectDistalEnd). The crest of Bone facing
 * OtherBone is found on cross-sections every SectionSpacing mm (the sharpest convex contour
 * point facing OtherBone, continuous along the bone: ligament::findFacingCrest); each
 * landmark is the crest point at its height (on the surface, not necessarily a vertex).
 * Output 0: vtkPolyData of vertex cells with point arrays `Label` (string),
 * `PercentOfLength` (realised), `RequestedPercent`, `BoneVertexId` (nearest vertex, int),
 * `VertexDistance`, `CrestTurning`, `FacingAngle` (degrees); field data `BoneLength`,
 * `MeasuredLength`, `DistalEnd` (point), `LengthAxis` (unit, distal to proximal),
 * `DistalEndMethod`, `DistalEndReason`. Output 1: the crest as a polyline with point arrays
 * `Height` (mm), `PercentOfLength`, `Turning`, `FacingAngle` (degrees).
 * Optional port 2 AtHeightsOf (labelled points, string point array `Label`, e.g. landmarks
 * transferred by a shape model): each of its points is placed on the crest at its own height
 * (Labels and Percentages are then ignored); output 0 also gets `MovedBy` (mm from the given
 * point).
 * The algorithm is ligament::placeLandmarksByPercentage (Filters/Core/ligament/LandmarkPlacement.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#include <string>
#include <vector>

class LIGAMENTMODELINGFILTERS_EXPORT vtkPlaceLandmarksByPercentage : public vtkLigamentAlgorithm
{
public:
  static vtkPlaceLandmarksByPercentage* New();
  vtkTypeMacro(vtkPlaceLandmarksByPercentage, vtkLigamentAlgorithm);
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

  /// The whole bone's length (mm) the percentages refer to; 0 (default): the measured
  /// extent. Give it for a partial bone (a distal CT segment).
  vtkSetClampMacro(BoneLength, double, 0.0, 1e4);
  vtkGetMacro(BoneLength, double);
  /// Crest search: mm between cross-sections (1), mm of contour arc on each side for the
  /// turning angle (2), degrees within which a contour normal faces OtherBone (45), the weight
  /// of facing against sharpness (30 degrees), and of continuity (0.5 per degree^2 per mm).
  vtkSetClampMacro(SectionSpacing, double, 0.05, 50.0);
  vtkGetMacro(SectionSpacing, double);
  vtkSetClampMacro(SharpnessWindow, double, 0.05, 50.0);
  vtkGetMacro(SharpnessWindow, double);
  vtkSetClampMacro(FacingHalfAngle, double, 1.0, 180.0);
  vtkGetMacro(FacingHalfAngle, double);
  vtkSetClampMacro(FacingWeight, double, 0.0, 1000.0);
  vtkGetMacro(FacingWeight, double);
  vtkSetClampMacro(ContinuityWeight, double, 0.0, 1000.0);
  vtkGetMacro(ContinuityWeight, double);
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
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::vector<std::string> Labels;
  std::vector<double> Percentages;
  double BoneLength = 0.0;
  double SectionSpacing;
  double SharpnessWindow;
  double FacingHalfAngle;
  double FacingWeight;
  double ContinuityWeight;
  int DistalEnd;
  double DistalHint[3] = { 0, 0, 0 };
  double MaxBoneGap;

private:
  vtkPlaceLandmarksByPercentage(const vtkPlaceLandmarksByPercentage&) = delete;
  void operator=(const vtkPlaceLandmarksByPercentage&) = delete;
};
