/**
 * @class vtkIOMLigaments
 * @brief All ligaments of a definition (the forearm IOM) in one step, as a multiblock (mm).
 *
 * Input port 0 Radius and port 1 Ulna (bone surfaces, mm; BoneA and BoneB of the definition).
 * Landmarks from either port 2 Landmarks (labelled points, string point array Label) or the
 * atlas: port 3 RadiusModel and port 4 UlnaModel (shape models with landmarks, from
 * BuildShapeModel or the Shape Model Reader), whose landmarks are transferred to the bones
 * exactly as the Transfer Landmarks filter does with its default settings.
 * For each selected ligament of the definition file (DefinitionFile; empty = the project's
 * Data/iom_definition.json): Ligament Sheet -> Extrude Ligament (the ligament's thickness) ->
 * optionally Tetrahedralize Ligament, the same filters with the same settings as when applied
 * one by one, each ligament's sheet taking the bones as refined by the ligaments before it.
 * Output 0: a vtkMultiBlockDataSet with one block per ligament, named after it (the closed
 * solid, or its tetrahedra). Output 1: the landmarks used (both bones). Outputs 2 and 3: the
 * radius and the ulna with the contact points of every ligament inserted as vertices
 * (ContactVertices 0; point array LigamentContact), the conforming bones of an FE model.
 * Progress is reported across the ligaments; Abort stops between and inside the steps.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"
#include <vtkNew.h>

#include <string>

class vtkDataArraySelection;
class vtkStringArray;

class LIGAMENTMODELINGFILTERS_EXPORT vtkIOMLigaments : public vtkLigamentAlgorithm
{
public:
  static vtkIOMLigaments* New();
  vtkTypeMacro(vtkIOMLigaments, vtkLigamentAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The ligament definition (.json). Empty (default): the project's Data/iom_definition.json,
  /// looked up beside the plugin (share/LigamentModeling) and in the source tree.
  void SetDefinitionFile(const char* path);
  vtkGetCharFromStdStringMacro(DefinitionFile);
  /// The definition file actually read (DefinitionFile, or the shipped one when empty).
  std::string GetResolvedDefinitionFile() const;
  /// The project's shipped definition (empty when it cannot be found).
  static std::string DefaultDefinitionFile();

  /// The ligaments of the definition, each with whether it will be built (the information
  /// behind the Ligaments check list).
  vtkDataArraySelection* GetLigamentInfo();
  /// Which ligaments to build. Until the first ClearLigamentStatus every ligament of the
  /// definition is built; after it, only those given ON by SetLigamentStatus (a name that is
  /// not in the definition is refused when the filter runs). ParaView's Ligaments property
  /// clears and then sets every pair, so IOMLigaments(..., Ligaments=["CB"]) builds the CB only.
  void ClearLigamentStatus();
  void SetLigamentStatus(const char* name, int status);

  /// Also fill every solid with tetrahedra (Tetrahedralize Ligament). Default on.
  vtkSetMacro(Tetrahedralize, bool);
  vtkGetMacro(Tetrahedralize, bool);
  vtkBooleanMacro(Tetrahedralize, bool);
  /// TetGen radius-edge bound (Tetrahedralize Ligament MaxRadiusEdgeRatio). Default 1.5.
  vtkSetMacro(MaxRadiusEdgeRatio, double);
  vtkGetMacro(MaxRadiusEdgeRatio, double);
  /// Ligament Sheet ContactVertices (0 insert into the bones, default; 1 snap to bone
  /// vertices; 2 projected only).
  vtkSetClampMacro(ContactVertices, int, 0, 2);
  vtkGetMacro(ContactVertices, int);
  /// Ligament Sheet MaxLandmarkDistance (mm). Default 5.
  vtkSetMacro(MaxLandmarkDistance, double);
  vtkGetMacro(MaxLandmarkDistance, double);
  /// Atlas mode: Transfer Landmarks Mirror (0 off, 1 on, 2 automatic). Default 0.
  vtkSetClampMacro(Mirror, int, 0, 2);
  vtkGetMacro(Mirror, int);
  /// Atlas mode: move every transferred landmark onto its bone's crest facing the other bone
  /// at its transferred height (Place Landmarks By Percentage, AtHeightsOf). Default on.
  vtkSetMacro(LandmarksOntoCrest, bool);
  vtkGetMacro(LandmarksOntoCrest, bool);
  vtkBooleanMacro(LandmarksOntoCrest, bool);

  vtkMTimeType GetMTime() override;

protected:
  vtkIOMLigaments();
  ~vtkIOMLigaments() override;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string DefinitionFile;
  bool Tetrahedralize = true;
  double MaxRadiusEdgeRatio = 1.5;
  int ContactVertices = 0;
  double MaxLandmarkDistance = 5.0;
  int Mirror = 0;
  bool LandmarksOntoCrest = true;
  vtkNew<vtkDataArraySelection> LigamentSelection; // the user's choice
  vtkNew<vtkDataArraySelection> LigamentInfo;      // the definition's ligaments
  bool ExplicitSelection = false;                  // LigamentSelection holds the choice

private:
  void UpdateLigamentInfo();
  bool IsLigamentChosen(const std::string& name) const;
  vtkIOMLigaments(const vtkIOMLigaments&) = delete;
  void operator=(const vtkIOMLigaments&) = delete;
};
