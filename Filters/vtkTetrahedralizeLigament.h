/**
 * @class vtkTetrahedralizeLigament
 * @brief Fills a closed ligament solid with linear tetrahedra (TetGen), for FE models.
 *
 * Input: a closed, manifold, consistently oriented triangle surface (typically
 * vtkExtrudeLigament's output). Output: a vtkUnstructuredGrid of VTK_TETRA cells (positive
 * volume). The input's single-component integer point arrays (BoneContact, BoneVertexId,
 * Layer, ...) are carried to the nodes: input vertices keep their values; a new point on the
 * input surface takes the value shared by the corners of the input vertex / edge / triangle it
 * lies on, otherwise 0 for the label array (LabelArrayName, default BoneContact) and -1 for the
 * others. A point array SurfacePointId gives the input point id of every node (-1 for new
 * points). Field data: the input's, plus MinRadiusEdgeRatio, MaxRadiusEdgeRatio,
 * MinDihedralAngle, MaxDihedralAngle, Volume, SurfaceVolume, NumberOfTetrahedra,
 * InvertedTetrahedra, NumberOfSteinerPoints and TetGenSwitches.
 * The algorithm is ligament::tetrahedralizeSurface (Filters/Core/Tetrahedralize.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include <vtkUnstructuredGridAlgorithm.h>

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkTetrahedralizeLigament : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetrahedralizeLigament* New();
  vtkTypeMacro(vtkTetrahedralizeLigament, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// TetGen -q: maximum circumradius / shortest edge (default 1.5; 0 = no quality refinement).
  vtkSetMacro(MaxRadiusEdgeRatio, double);
  vtkGetMacro(MaxRadiusEdgeRatio, double);

  /// TetGen -q.../d: minimum dihedral angle in degrees (default 0 = TetGen's default).
  vtkSetMacro(MinDihedralAngle, double);
  vtkGetMacro(MinDihedralAngle, double);

  /// TetGen -a: maximum tetrahedron volume in mm^3 (default 0 = none).
  vtkSetMacro(MaxVolume, double);
  vtkGetMacro(MaxVolume, double);

  /// TetGen -Y: keep the boundary triangles unchanged (default off).
  vtkSetMacro(PreserveBoundary, bool);
  vtkGetMacro(PreserveBoundary, bool);
  vtkBooleanMacro(PreserveBoundary, bool);

  /// Isotropic surface remeshing before TetGen, target edge length in mm (default 0 = none).
  vtkSetMacro(TargetEdgeLength, double);
  vtkGetMacro(TargetEdgeLength, double);

  /// The integer point array whose nonzero vertices stay fixed when remeshing (default
  /// "BoneContact"); missing arrays are fine (nothing is fixed).
  vtkSetStdStringFromCharMacro(LabelArrayName);
  vtkGetCharFromStdStringMacro(LabelArrayName);

protected:
  vtkTetrahedralizeLigament() = default;
  ~vtkTetrahedralizeLigament() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double MaxRadiusEdgeRatio = 1.5;
  double MinDihedralAngle = 0.0;
  double MaxVolume = 0.0;
  bool PreserveBoundary = false;
  double TargetEdgeLength = 0.0;
  std::string LabelArrayName = "BoneContact";

private:
  vtkTetrahedralizeLigament(const vtkTetrahedralizeLigament&) = delete;
  void operator=(const vtkTetrahedralizeLigament&) = delete;
};
