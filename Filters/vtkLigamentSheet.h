/**
 * @class vtkLigamentSheet
 * @brief Ligament sheet between two bone surfaces from insertion landmarks (mm).
 *
 * Inputs: port 0 BoneA and port 1 BoneB (triangle surfaces, millimetres), port 2 Landmarks
 * (a point set with a string point array `Label`). End vertices: either four landmark labels
 * (EndPointMode 0: A1, A2 on bone A, B1, B2 on bone B; A1 and B1 at the same end) or one
 * mid-point label per bone with a width per bone along the bone's main axis (EndPointMode 1;
 * the axis is computed from the mesh unless ComputeBoneAxes is off).
 * The contact points become bone vertices (ContactVertices): inserted into locally refined
 * copies of the bones (INSERT, default), snapped to existing vertices (SNAP, the paper's
 * method) or left as projections (PROJECT).
 * Output 0: the triangle sheet with point arrays `BoneContact` (0 none, 1 bone A, 2 bone B) and
 * `BoneVertexId` (its vertex of the output bone, or -1), and field data `LigamentName`,
 * `WidthA`, `WidthB`, `Length` (mm), `IntraBoneSamples`, `MaxContactShift`, `BoneAAxis`,
 * `BoneBAxis`. Outputs 1 and 2: bone A and bone B with the contact points as vertices (INSERT;
 * the inputs as they are otherwise), point array `LigamentContact` (1 at contact vertices).
 * The algorithm is ligament::buildLigamentSheet (Filters/Core/ligament/LigamentSheet.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include <vtkNew.h>
#include "vtkLigamentAlgorithm.h"
#include <vtkStringArray.h>

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentSheet : public vtkLigamentAlgorithm
{
public:
  static vtkLigamentSheet* New();
  vtkTypeMacro(vtkLigamentSheet, vtkLigamentAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum EndPointModes
  {
    FOUR_LANDMARKS = 0,
    MID_POINT_AND_WIDTH = 1
  };

  vtkSetStringMacro(LigamentName);
  vtkGetStringMacro(LigamentName);

  vtkSetClampMacro(EndPointMode, int, FOUR_LANDMARKS, MID_POINT_AND_WIDTH);
  vtkGetMacro(EndPointMode, int);

  ///@{ Four-landmark mode: labels of the end vertices (A1 and B1 at the same end).
  vtkSetStringMacro(BoneALandmark1);
  vtkGetStringMacro(BoneALandmark1);
  vtkSetStringMacro(BoneALandmark2);
  vtkGetStringMacro(BoneALandmark2);
  vtkSetStringMacro(BoneBLandmark1);
  vtkGetStringMacro(BoneBLandmark1);
  vtkSetStringMacro(BoneBLandmark2);
  vtkGetStringMacro(BoneBLandmark2);
  ///@}

  ///@{ Mid-point mode: one label per bone, the width on each bone (mm) and the axes.
  vtkSetStringMacro(BoneAMidLandmark);
  vtkGetStringMacro(BoneAMidLandmark);
  vtkSetStringMacro(BoneBMidLandmark);
  vtkGetStringMacro(BoneBMidLandmark);
  vtkSetMacro(BoneAWidth, double);
  vtkGetMacro(BoneAWidth, double);
  vtkSetMacro(BoneBWidth, double);
  vtkGetMacro(BoneBWidth, double);
  vtkSetMacro(ComputeBoneAxes, bool);
  vtkGetMacro(ComputeBoneAxes, bool);
  vtkBooleanMacro(ComputeBoneAxes, bool);
  vtkSetVector3Macro(BoneAAxis, double);
  vtkGetVector3Macro(BoneAAxis, double);
  vtkSetVector3Macro(BoneBAxis, double);
  vtkGetVector3Macro(BoneBAxis, double);
  ///@}

  ///@{ Sampling: points along each contact line and across from bone A to bone B.
  vtkSetMacro(IntraBoneSamples, int);
  vtkGetMacro(IntraBoneSamples, int);
  vtkSetMacro(InterBoneSamples, int);
  vtkGetMacro(InterBoneSamples, int);
  ///@}

  enum ContactVerticesModes
  {
    INSERT = 0,
    SNAP = 1,
    PROJECT = 2
  };
  /// How the contact points become bone vertices (default INSERT).
  vtkSetClampMacro(ContactVertices, int, INSERT, PROJECT);
  vtkGetMacro(ContactVertices, int);

  /// mm a contact point may move along its fibre to where the fibre meets the bone (2).
  vtkSetClampMacro(MaxContactShift, double, 0.0, 100.0);
  vtkGetMacro(MaxContactShift, double);

  /// The labels of the current Landmarks input (port 2, its string point array Label), for the
  /// GUI's drop-downs; updates that input first when it has not run yet. Empty without input.
  vtkStringArray* GetLandmarkLabels();

  /// Landmarks farther than this from their bone (mm) are refused (default 5).
  vtkSetMacro(MaxLandmarkDistance, double);
  vtkGetMacro(MaxLandmarkDistance, double);

protected:
  vtkLigamentSheet();
  ~vtkLigamentSheet() override;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* LigamentName = nullptr;
  int EndPointMode = FOUR_LANDMARKS;
  char* BoneALandmark1 = nullptr;
  char* BoneALandmark2 = nullptr;
  char* BoneBLandmark1 = nullptr;
  char* BoneBLandmark2 = nullptr;
  char* BoneAMidLandmark = nullptr;
  char* BoneBMidLandmark = nullptr;
  double BoneAWidth = 9.7;
  double BoneBWidth = 9.7;
  bool ComputeBoneAxes = true;
  double BoneAAxis[3] = { 0, 0, 1 };
  double BoneBAxis[3] = { 0, 0, 1 };
  int IntraBoneSamples;
  int InterBoneSamples;
  int ContactVertices;
  double MaxContactShift;
  double MaxLandmarkDistance;
  vtkNew<vtkStringArray> LandmarkLabels;

private:
  vtkLigamentSheet(const vtkLigamentSheet&) = delete;
  void operator=(const vtkLigamentSheet&) = delete;
};
