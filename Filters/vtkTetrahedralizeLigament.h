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
 * InvertedTetrahedra, NumberOfSteinerPoints, TetGenSwitches, TetrahedraAboveRadiusEdgeBound,
 * ShareAboveRadiusEdgeBound, SurfaceRemeshed, RemeshEdgeLength, FirstPassShareAboveBound
 * and, with a fibre field, FiberLength.
 * AutoRemesh (default on): when TargetEdgeLength is 0 and more than MaxShareAboveBound of the
 * tetrahedra exceed MaxRadiusEdgeRatio, the surface is remeshed at half the thickness (field
 * data Thickness, else 2 x volume / area; labelled vertices kept) and tetrahedralized again
 * with -Y (Tetrahedralize.h). Cell array FiberDirection: the unit fibre direction of every
 * tetrahedron from the bone-A to the bone-B contact line (ligament::fiberField), when the
 * labels mark both contact walls.
 * The algorithm is ligament::tetrahedralizeSurface (Filters/Core/ligament/Tetrahedralize.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#ifndef __VTK_WRAP__
#include "Tetrahedralize.h"
#endif

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkTetrahedralizeLigament : public vtkLigamentAlgorithm
{
public:
  static vtkTetrahedralizeLigament* New();
  vtkTypeMacro(vtkTetrahedralizeLigament, vtkLigamentAlgorithm);

  /// TetGen -q: maximum circumradius / shortest edge (default 1.5; 0 = no quality refinement).
  vtkLigamentOptionMacro(MaxRadiusEdgeRatio, double, Options.maxRadiusEdgeRatio);

  /// TetGen -q.../d: minimum dihedral angle in degrees (default 0 = TetGen's default).
  vtkLigamentOptionMacro(MinDihedralAngle, double, Options.minDihedralAngle);

  /// TetGen -a: maximum tetrahedron volume in mm^3 (default 0 = none).
  vtkLigamentOptionMacro(MaxVolume, double, Options.maxVolume);

  /// TetGen -Y: keep the boundary triangles unchanged (default off).
  vtkLigamentOptionBooleanMacro(PreserveBoundary, Options.preserveBoundary);

  /// Isotropic surface remeshing before TetGen, target edge length in mm (default 0 = none).
  vtkLigamentOptionMacro(TargetEdgeLength, double, Options.targetEdgeLength);

  /// Remesh and tetrahedralize again when too many tetrahedra exceed the bound (default on).
  vtkLigamentOptionBooleanMacro(AutoRemesh, Options.autoRemesh);

  /// The share (0..1) of tetrahedra above MaxRadiusEdgeRatio accepted without remeshing
  /// (default 0.01).
  vtkLigamentOptionMacro(MaxShareAboveBound, double, Options.maxShareAboveBound);

  /// Compute the cell array FiberDirection (default on; needs contact labels 1 and 2).
  vtkLigamentOptionBooleanMacro(ComputeFiberDirection, ComputeFiberDirection);

  /// The integer point array whose nonzero vertices stay fixed when remeshing (default
  /// "BoneContact"); missing arrays are fine (nothing is fixed).
  vtkLigamentStringMacro(LabelArrayName, LabelArrayName);

protected:
  vtkTetrahedralizeLigament();
  ~vtkTetrahedralizeLigament() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

#ifndef __VTK_WRAP__
  /// The properties (defaults: the core's); the thickness is read per run.
  ligament::TetrahedralizeOptions Options;
#endif
  bool ComputeFiberDirection = true;
  std::string LabelArrayName = "BoneContact";

private:
  vtkTetrahedralizeLigament(const vtkTetrahedralizeLigament&) = delete;
  void operator=(const vtkTetrahedralizeLigament&) = delete;
};
