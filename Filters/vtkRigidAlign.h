/**
 * @class vtkRigidAlign
 * @brief Aligns a Moving surface to a Fixed surface: principal axes, then trimmed ICP (mm).
 *
 * Input port 0 (Moving) and input port 1 (Fixed): triangle surfaces (vtkPolyData) in
 * millimetres. Output: the Moving mesh moved onto Fixed, with all its point, cell and field
 * arrays (active normals and vectors are transformed; if the transform mirrors, the polygon
 * orientation is reversed so that normals still point outward), plus one-tuple field data:
 *  - Transform: 16 components, the 4x4 moving -> fixed matrix in row-major order
 *    (x_fixed = T [x_moving; 1])
 *  - RMSDistance: RMS distance (mm) of the kept (trimmed) Moving vertices to Fixed's surface
 *  - RMSDistanceAll: the same over all Moving vertices
 *  - Iterations, Converged, Scale (uniform scale, 1 without AllowScaling), Mirrored (0/1),
 *    FlipCandidate (which principal-axis sign candidate won; -1 without principal axes).
 * Optional input ports 2 (MovingLandmarks) and 3 (FixedLandmarks): corresponding point sets
 * (at least 3 pairs, not collinear) for the initial alignment instead of the principal axes;
 * paired by a string point array `Label` when both have one, else by point order.
 * Mirror: 0 off, 1 on (Moving is first mirrored across the plane through its area-weighted
 * centroid normal to its x axis, for left <-> right), 2 automatic (both tried).
 * The algorithm is ligament::alignRigid (Filters/Core/mesh/RigidAlignment.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#ifndef __VTK_WRAP__
#include "RigidAlignment.h"
#endif

class LIGAMENTMODELINGFILTERS_EXPORT vtkRigidAlign : public vtkLigamentAlgorithm
{
public:
  static vtkRigidAlign* New();
  vtkTypeMacro(vtkRigidAlign, vtkLigamentAlgorithm);

  enum MirrorModes
  {
    MIRROR_OFF = 0,
    MIRROR_ON = 1,
    MIRROR_AUTO = 2
  };

  /// 0 = off (default), 1 = mirror Moving first (left <-> right), 2 = try both.
  vtkLigamentOptionMacro(Mirror, int, Options.mirror);

  /// Also estimate a uniform scale (similarity transform). Default off.
  vtkLigamentOptionBooleanMacro(AllowScaling, Options.allowScaling);

  /// Coarse alignment by principal axes (trying the axis sign candidates). Default on.
  vtkLigamentOptionBooleanMacro(UsePrincipalAxes, Options.usePrincipalAxes);

  /// Maximum ICP iterations (default 100, at least 1).
  vtkLigamentOptionMacro(MaximumIterations, int, Options.maxIterations);

  /// Fraction of closest correspondences kept, in (0, 1] (default 1: full overlap).
  vtkLigamentOptionMacro(TrimFraction, double, Options.trimFraction);

  /// With landmarks: weight of the landmark pairs in every ICP step (landmark-weighted ICP:
  /// the mean squared point-to-plane distance plus this times the landmarks' mean squared
  /// distance). 0 (default): the landmarks only start ICP.
  vtkLigamentOptionMacro(LandmarkWeight, double, Options.landmarkWeight);

  /// Convergence: stop when the RMS distance changes by less than this, mm (default 1e-6).
  vtkLigamentOptionMacro(Tolerance, double, Options.tolerance);

  /// Exact closest points on the whole Fixed surface (CGAL AABB tree) instead of around the
  /// nearest Fixed vertex (k-d tree). Default off.
  vtkLigamentOptionBooleanMacro(ExactClosestPoints, Options.exactClosestPoints);

  // NumberOfThreads: see vtkLigamentAlgorithm.

  /// Convenience: the Fixed input (port 1) and the optional landmark inputs (ports 2, 3).
  void SetFixedConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetMovingLandmarksConnection(vtkAlgorithmOutput* output)
  {
    this->SetInputConnection(2, output);
  }
  void SetFixedLandmarksConnection(vtkAlgorithmOutput* output)
  {
    this->SetInputConnection(3, output);
  }

protected:
  vtkRigidAlign();
  ~vtkRigidAlign() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The properties (defaults: the core's); landmarks, threads and progress are set per run.
#ifndef __VTK_WRAP__
  ligament::RigidAlignmentOptions Options;
#endif

private:
  vtkRigidAlign(const vtkRigidAlign&) = delete;
  void operator=(const vtkRigidAlign&) = delete;
};
