/**
 * @class vtkLigamentDefinitionReader
 * @brief Reads a ligament definition file (Data/iom_definition.json, format_version 1) as a
 * table with one row per ligament.
 *
 * Parsing and validation are ligament::parseLigamentDefinition (Filters/Core/
 * LigamentDefinition.h) with the descriptive entries of LigamentDefinitionDetails.h; every
 * problem is an error naming the file and the field. Columns: Name, FullName, Mode
 * (four_landmarks / mid_point_width), EndPointMode (the LigamentSheet value, 0 / 1), BoneA,
 * BoneB (bone names), LandmarkRoles (the roles in the file's order, comma-separated), per role
 * BoneA1, BoneA2, BoneB1, BoneB2, BoneAMid, BoneBMid: the label ("" when the mode has no such
 * role) and <Role>Percent (of the bone length from the distal end; NaN when absent),
 * <Role>Source, <Role>Note; WidthA, WidthB, Thickness (mm; NaN width when not given),
 * IntraBoneSamples, InterBoneSamples, WidthSource, ThicknessSource, SamplesSource, WidthNote,
 * ThicknessNote, SamplesNote. Field data: DefinitionName, DefinitionPath, FormatVersion,
 * Units, PercentOfLength, BoneAName, BoneBName, BoneASuffix, BoneBSuffix,
 * DefaultIntraBoneSamples, DefaultInterBoneSamples, DefaultThickness and the sources
 * SourceKeys, SourceCitations, SourceDOIs (one value per source).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentReader.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentDefinitionReader : public vtkLigamentReader
{
public:
  static vtkLigamentDefinitionReader* New();
  vtkTypeMacro(vtkLigamentDefinitionReader, vtkLigamentReader);

  /// 1 for a JSON file whose "format" is "LigamentModeling ligament definition".
  int CanReadFile(const char* fileName);

protected:
  vtkLigamentDefinitionReader();
  ~vtkLigamentDefinitionReader() override;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;


private:
  vtkLigamentDefinitionReader(const vtkLigamentDefinitionReader&) = delete;
  void operator=(const vtkLigamentDefinitionReader&) = delete;
};
