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

#ifndef __VTK_WRAP__
#include "FEExport.h"
#endif

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentFEWriter : public vtkLigamentWriter
{
public:
  vtkTypeMacro(vtkLigamentFEWriter, vtkLigamentWriter);

  vtkLigamentStringMacro(LabelArrayName, LabelArrayName);
  vtkLigamentStringMacro(BoneAName, BoneAName);
  vtkLigamentStringMacro(BoneBName, BoneBName);
  vtkLigamentStringMacro(PartName, PartName);
  vtkLigamentStringMacro(SurfaceName, SurfaceName);

  /// 0: the mesh only (default); 1: a complete static model.
  vtkLigamentOptionClampMacro(FEModel, int, FEModel, 0, 1);
  /// Fibre strain by which bone B's contact nodes are displaced along their fibres.
  vtkLigamentOptionMacro(Strain, double, Strain);
  /// Material (MPa): E1 along the fibres, E2 = E3 across, nu12 = nu13, nu23, G12 = G13.
  vtkLigamentOptionMacro(FiberModulus, double, Material.fiberModulus);
  vtkLigamentOptionMacro(TransverseModulus, double, Material.transverseModulus);
  vtkLigamentOptionMacro(AxialPoissonRatio, double, Material.axialPoissonRatio);
  vtkLigamentOptionMacro(TransversePoissonRatio, double, Material.transversePoissonRatio);
  vtkLigamentOptionMacro(AxialShearModulus, double, Material.axialShearModulus);
  /// FEBio's fibre toe region: lam_max and the exponent c4.
  vtkLigamentOptionMacro(FiberToeStretch, double, Material.fiberToeStretch);
  vtkLigamentOptionMacro(FiberToeExponent, double, Material.fiberToeExponent);
  /// FEBio's bulk modulus k (MPa); 0 (default): 50 x the matrix shear modulus.
  vtkLigamentOptionMacro(BulkModulus, double, Material.bulkModulus);

protected:
  vtkLigamentFEWriter();
  ~vtkLigamentFEWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteLigamentData() override;

  /// Which format: 0 FEBio, 1 Abaqus.
  virtual int Format() const = 0;

#ifndef __VTK_WRAP__
  std::string LabelArrayName = "BoneContact";
  std::string BoneAName;
  std::string BoneBName;
  std::string PartName;
  std::string SurfaceName = ligament::FEExportOptions().surfaceName;
  int FEModel = 0;
  double Strain = ligament::FEStaticModel().strain;
  /// The material of FEModel 1 (defaults: the core's).
  ligament::FEMaterial Material;
#endif

private:
  vtkLigamentFEWriter(const vtkLigamentFEWriter&) = delete;
  void operator=(const vtkLigamentFEWriter&) = delete;
};
