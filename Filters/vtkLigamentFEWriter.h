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
 * FEModel 0 (default) writes the mesh only; FEModel 1 a complete static model: the material
 * (FiberModulus, TransverseModulus, AxialPoissonRatio, TransversePoissonRatio,
 * AxialShearModulus; FEBio also FiberToeStretch, FiberToeExponent), the fibre direction per
 * element (the input's cell array FiberDirection, else computed from the contact labels,
 * ligament::fiberField), bone A's contact nodes fixed and bone B's displaced along their
 * fibres by Strain, a static step and output requests (docs/FEExport.md).
 * Files are written to a temporary file in the same folder and renamed over FileName.
 * The algorithms are ligament::writeFEBio / writeAbaqus (Filters/Core/ligament/FEExport.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentWriter.h"

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentFEWriter : public vtkLigamentWriter
{
public:
  vtkTypeMacro(vtkLigamentFEWriter, vtkLigamentWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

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

  /// 0: the mesh only (default); 1: a complete static model.
  vtkSetClampMacro(FEModel, int, 0, 1);
  vtkGetMacro(FEModel, int);
  /// Fibre strain by which bone B's contact nodes are displaced along their fibres.
  vtkSetMacro(Strain, double);
  vtkGetMacro(Strain, double);
  /// Material (MPa): E1 along the fibres, E2 = E3 across, nu12 = nu13, nu23, G12 = G13.
  vtkSetMacro(FiberModulus, double);
  vtkGetMacro(FiberModulus, double);
  vtkSetMacro(TransverseModulus, double);
  vtkGetMacro(TransverseModulus, double);
  vtkSetMacro(AxialPoissonRatio, double);
  vtkGetMacro(AxialPoissonRatio, double);
  vtkSetMacro(TransversePoissonRatio, double);
  vtkGetMacro(TransversePoissonRatio, double);
  vtkSetMacro(AxialShearModulus, double);
  vtkGetMacro(AxialShearModulus, double);
  /// FEBio's fibre toe region: lam_max and the exponent c4.
  vtkSetMacro(FiberToeStretch, double);
  vtkGetMacro(FiberToeStretch, double);
  vtkSetMacro(FiberToeExponent, double);
  vtkGetMacro(FiberToeExponent, double);
  /// FEBio's bulk modulus k (MPa); 0 (default): 50 x the matrix shear modulus.
  vtkSetMacro(BulkModulus, double);
  vtkGetMacro(BulkModulus, double);

protected:
  vtkLigamentFEWriter();
  ~vtkLigamentFEWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteLigamentData() override;

  /// Which format: 0 FEBio, 1 Abaqus.
  virtual int Format() const = 0;

  std::string LabelArrayName = "BoneContact";
  std::string BoneAName;
  std::string BoneBName;
  std::string PartName;
  std::string SurfaceName;
  int FEModel = 0;
  double Strain;
  double FiberModulus;
  double TransverseModulus;
  double AxialPoissonRatio;
  double TransversePoissonRatio;
  double AxialShearModulus;
  double FiberToeStretch;
  double FiberToeExponent;
  double BulkModulus;

private:
  vtkLigamentFEWriter(const vtkLigamentFEWriter&) = delete;
  void operator=(const vtkLigamentFEWriter&) = delete;
};
