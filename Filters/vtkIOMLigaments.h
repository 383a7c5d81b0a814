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
 * Output 4 (Sheets) and 5 (Solids): vtkMultiBlockDataSets with one block per chosen ligament,
 * named after it: its Ligament Sheet output (field data WidthA, WidthB, Length,
 * IntraBoneSamples, ...) and its Extrude Ligament output (SheetArea, Volume,
 * MeasuredThickness, ...); the blocks of a failed ligament are empty. Output 6 (Summary): a
 * vtkTable with one row per chosen ligament: Name, Status ("ok" / "failed"), Error, Warnings
 * (one a line), Seconds, SheetPoints, SheetCells and every numeric field of the sheet, the
 * solid and the tetrahedra (NaN where absent, see SummaryColumns()).
 * ContinueOnFailure (default off): a failed ligament is a row with Status failed and its
 * message (and a warning), the next ligaments go on with the bones refined so far; off, the
 * first failure fails the filter as before.
 * Progress is reported across the ligaments; the progress text is "ligament NAME (k of n)"
 * while the k-th is built. Abort stops between and inside the steps: an Abort set by a
 * progress observer at the start of a ligament (the first progress event with its text)
 * stops the run before that ligament is built.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"
#include <vtkNew.h>

#include <string>
#include <vector>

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

  /// Keep going after a failed ligament (its blocks empty, Status failed in the summary, its
  /// message as a warning). Default off: the first failure fails the filter.
  vtkSetMacro(ContinueOnFailure, bool);
  vtkGetMacro(ContinueOnFailure, bool);
  vtkBooleanMacro(ContinueOnFailure, bool);

  /// The numeric columns of the Summary table after Name, Status, Error, Warnings: Seconds,
  /// SheetPoints, SheetCells, then the field data of the sheet (WidthA, WidthB, Length,
  /// IntraBoneSamples), the solid (SheetArea, Volume, MeasuredThickness) and the tetrahedra
  /// (NumberOfTetrahedra, MinRadiusEdgeRatio, MaxRadiusEdgeRatio, ...).
  static const std::vector<std::string>& SummaryColumns();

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
  bool ContinueOnFailure = false;
  vtkNew<vtkDataArraySelection> LigamentSelection; // the user's choice
  vtkNew<vtkDataArraySelection> LigamentInfo;      // the definition's ligaments
  bool ExplicitSelection = false;                  // LigamentSelection holds the choice

private:
  void UpdateLigamentInfo();
  bool IsLigamentChosen(const std::string& name) const;
  vtkIOMLigaments(const vtkIOMLigaments&) = delete;
  void operator=(const vtkIOMLigaments&) = delete;
};
