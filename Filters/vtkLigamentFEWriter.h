/**
 * @class vtkLigamentFEWriter
 * @brief Base of the finite-element writers (vtkFEBioWriter, vtkAbaqusWriter).
 *
 * Input: a vtkUnstructuredGrid of VTK_TETRA cells with positive volume (Tetrahedralize
 * Ligament's output). Writes the nodes, the elements, one node set per bone of the nodes whose
 * label (point array LabelArrayName, default BoneContact) is 1 ("<BoneAName>_contact") or 2
 * ("<BoneBName>_contact") and the outer boundary surface (SurfaceName). Bone names: the
 * BoneAName / BoneBName properties, else the string field data BoneAName / BoneBName, else
 * "BoneA" / "BoneB". Part name: PartName, else the field data LigamentName, else "Ligament".
 * Files are written to a temporary file in the same folder and renamed over FileName.
 * The algorithms are ligament::writeFEBio / writeAbaqus (Filters/Core/FEExport.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include <vtkWriter.h>

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentFEWriter : public vtkWriter
{
public:
  vtkTypeMacro(vtkLigamentFEWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  vtkSetStdStringFromCharMacro(LabelArrayName);
  vtkGetCharFromStdStringMacro(LabelArrayName);
  vtkSetStdStringFromCharMacro(BoneAName);
  vtkGetCharFromStdStringMacro(BoneAName);
  vtkSetStdStringFromCharMacro(BoneBName);
  vtkGetCharFromStdStringMacro(BoneBName);
  vtkSetStdStringFromCharMacro(PartName);
  vtkGetCharFromStdStringMacro(PartName);
  vtkSetStdStringFromCharMacro(SurfaceName);
  vtkGetCharFromStdStringMacro(SurfaceName);

protected:
  vtkLigamentFEWriter();
  ~vtkLigamentFEWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  /// Which format: 0 FEBio, 1 Abaqus.
  virtual int Format() const = 0;

  char* FileName = nullptr;
  std::string LabelArrayName = "BoneContact";
  std::string BoneAName;
  std::string BoneBName;
  std::string PartName;
  std::string SurfaceName = "OuterSurface";

private:
  vtkLigamentFEWriter(const vtkLigamentFEWriter&) = delete;
  void operator=(const vtkLigamentFEWriter&) = delete;
};
