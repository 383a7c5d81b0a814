/**
 * @class vtkPrepareBone
 * @brief Bone mesh preparation: units to mm, CGAL repair, remeshing to a target resolution,
 * length axis / ends / side as field data.
 *
 * Input port 0: Bone (vtkPolyData surface, any units). Optional port 1: Landmarks (a point
 * set with a string point array `Label`), used when DistalEnd is NEARER_LANDMARK. Optional
 * port 2: Reference (a bone surface of the same type whose side is known: ReferenceSide, or
 * its field data Side when ReferenceSide is FROM_REFERENCE_FIELD), used to tell the side
 * (ligament::detectSide) unless Side is given.
 * Output: the prepared triangle surface (mm, manifold, consistently outward oriented; open
 * only where the bone is cut, unless FillHoles is ALL) with the report as field data (see
 * docs/PrepareBone.md). Point and cell arrays of the input are not carried over (the
 * vertices change). The algorithm is ligament::prepareBone (Filters/Core/mesh/BonePreparation.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkPrepareBone : public vtkLigamentAlgorithm
{
public:
  static vtkPrepareBone* New();
  vtkTypeMacro(vtkPrepareBone, vtkLigamentAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum BoneTypes { RADIUS = 0, ULNA = 1, GENERIC = 2 };
  enum UnitModes { AUTOMATIC_UNITS = 0, MILLIMETRES = 1, CENTIMETRES = 2, METRES = 3, EXPLICIT_SCALE = 4, NORMALISE = 5 };
  enum HoleModes { NO_FILLING = 0, HOLES_ONLY = 1, HOLES_AND_CUTS = 2 };
  enum ResolutionModes { KEEP = 0, ISOTROPIC_REMESHING = 1, DECIMATION = 2 };
  enum DistalModes { AUTOMATIC = 0, MINUS_AXIS = 1, PLUS_AXIS = 2, NEARER_HINT = 3, NEARER_LANDMARK = 4 };
  enum Sides { UNKNOWN_SIDE = 0, LEFT = 1, RIGHT = 2 };
  enum ReferenceSides { FROM_REFERENCE_FIELD = 0, REFERENCE_LEFT = 1, REFERENCE_RIGHT = 2 };

  ///@{ Units
  vtkSetClampMacro(BoneType, int, RADIUS, GENERIC);
  vtkGetMacro(BoneType, int);
  /// Expected full length (mm) of a GENERIC bone.
  vtkSetVector2Macro(ExpectedLengthRange, double);
  vtkGetVector2Macro(ExpectedLengthRange, double);
  vtkSetClampMacro(Units, int, AUTOMATIC_UNITS, NORMALISE);
  vtkGetMacro(Units, int);
  /// mm per input unit (Units = EXPLICIT_SCALE).
  vtkSetMacro(ScaleFactor, double);
  vtkGetMacro(ScaleFactor, double);
  ///@}
  ///@{ Repair
  vtkSetClampMacro(FillHoles, int, NO_FILLING, HOLES_AND_CUTS);
  vtkGetMacro(FillHoles, int);
  vtkSetMacro(RemoveSmallComponents, bool);
  vtkGetMacro(RemoveSmallComponents, bool);
  vtkSetMacro(RemoveSpikes, bool);
  vtkGetMacro(RemoveSpikes, bool);
  vtkSetMacro(SpikeFactor, double);
  vtkGetMacro(SpikeFactor, double);
  ///@}
  ///@{ Resolution
  vtkSetClampMacro(ResolutionMethod, int, KEEP, DECIMATION);
  vtkGetMacro(ResolutionMethod, int);
  vtkSetMacro(TargetVertices, int);
  vtkGetMacro(TargetVertices, int);
  vtkSetMacro(TargetEdgeLength, double);
  vtkGetMacro(TargetEdgeLength, double);
  vtkSetMacro(RemeshingIterations, int);
  vtkGetMacro(RemeshingIterations, int);
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}
  ///@{ Anatomy
  vtkSetClampMacro(DistalEnd, int, AUTOMATIC, NEARER_LANDMARK);
  vtkGetMacro(DistalEnd, int);
  vtkSetVector3Macro(DistalHint, double);
  vtkGetVector3Macro(DistalHint, double);
  vtkSetStdStringFromCharMacro(DistalLandmark);
  vtkGetCharFromStdStringMacro(DistalLandmark);
  vtkSetClampMacro(Side, int, UNKNOWN_SIDE, RIGHT);
  vtkGetMacro(Side, int);
  /// Side of the Reference input: from its field data Side (default), left or right.
  vtkSetClampMacro(ReferenceSide, int, FROM_REFERENCE_FIELD, REFERENCE_RIGHT);
  vtkGetMacro(ReferenceSide, int);
  /// The worse of the two reference fits (as it is, mirrored) must be this many times the
  /// better one, else the side is undetermined.
  vtkSetMacro(SideRatioThreshold, double);
  vtkGetMacro(SideRatioThreshold, double);
  ///@}

protected:
  vtkPrepareBone();
  ~vtkPrepareBone() override;

  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int BoneType;
  double ExpectedLengthRange[2] = { 10.0, 1000.0 };
  int Units;
  double ScaleFactor;
  int FillHoles;
  bool RemoveSmallComponents;
  bool RemoveSpikes;
  double SpikeFactor;
  int ResolutionMethod;
  int TargetVertices;
  double TargetEdgeLength;
  int RemeshingIterations;
  double Tolerance;
  int DistalEnd;
  double DistalHint[3] = { 0, 0, 0 };
  std::string DistalLandmark;
  int Side;
  int ReferenceSide = FROM_REFERENCE_FIELD;
  double SideRatioThreshold;

private:
  vtkPrepareBone(const vtkPrepareBone&) = delete;
  void operator=(const vtkPrepareBone&) = delete;
};
