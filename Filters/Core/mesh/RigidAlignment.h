// Rigid (optionally similarity, optionally mirrored) alignment of a moving surface to a fixed
// surface: coarse alignment by principal axes, then trimmed point-to-plane ICP.
// Units: millimetres.
//
// Transform convention: `transform` maps moving coordinates to fixed coordinates,
//   x_fixed = transform * [x_moving; 1],   transform = [ s R  t ; 0 0 0 1 ]
// where R is orthogonal (det +1, or det -1 when the moving mesh was mirrored), s > 0 the
// uniform scale (1 unless scaling is allowed) and t the translation.
//
// Mirroring (for aligning a left bone to a right one) is a reflection of the moving mesh
// across the plane through its area-weighted surface centroid c normal to the x axis of its
// own coordinate system: (x, y, z) -> (2 c_x - x, y, z). It is applied first and is part of
// `transform` (whose linear part then has a negative determinant).
#pragma once

#include "Mesh.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ligament
{

enum class MirrorMode
{
  Off = 0,  ///< never mirror
  On = 1,   ///< always mirror the moving mesh first (left <-> right)
  Auto = 2, ///< try both (8 principal-axis candidates) and keep the better fit
};

/// The mixed-units rule: bone surfaces whose largest extents differ by more than this factor
/// are taken to be in different units (mm against cm: 10, or m), not surfaces of one bone.
/// RigidAlign refuses such a pair (a warning with AllowScaling), BuildShapeModel and
/// CrossValidateShapeModel such a training collection (requireComparableExtents,
/// shapemodel/ShapeModelBuilder.h), and with them the atlas tool.
constexpr double kMaxUnitsRatio = 8.0;

struct RigidAlignmentOptions
{
  MirrorMode mirror = MirrorMode::Off;
  /// Also estimate one uniform scale factor (similarity transform). ICP then minimises a
  /// symmetric objective (Moving -> Fixed plus Fixed -> Moving point-to-plane distances),
  /// because the Moving -> Fixed distances alone vanish when Moving shrinks onto a point.
  bool allowScaling = false;
  /// Coarse alignment by principal axes (area weighted), trying the sign/flip candidates
  /// and the input pose (identity). Off: ICP starts from the identity (after the mirror, if
  /// any).
  bool usePrincipalAxes = true;
  /// Maximum ICP iterations of the final (full) run, >= 1.
  int maxIterations = 100;
  /// Fraction of the correspondences kept in each iteration (the closest ones), in (0, 1]:
  /// 1 for full overlap, for example 0.9 when only part of one surface overlaps the other.
  /// With allowScaling the same fraction of the Fixed vertices is kept for the reverse
  /// (Fixed -> Moving) matches.
  double trimFraction = 1.0;
  /// Convergence: stop when the RMS distance changes by less than this (mm), > 0.
  double tolerance = 1e-6;
  /// ICP iterations used to rank each principal-axis candidate, >= 1.
  int candidateIterations = 10;
  /// Moving vertices used to rank the candidates (an even subsample), >= 3.
  int candidateSamples = 400;
  /// Closest points: false (default) = nearest fixed vertex (nanoflann k-d tree), then the
  /// closest point on the triangles around it; true = exact closest point on the whole
  /// fixed surface (CGAL AABB tree; slower to build).
  bool exactClosestPoints = false;
  /// Optional landmark initialisation: corresponding points on Moving and on Fixed (same
  /// count, at least 3, not collinear). When given they replace the principal axes: the
  /// coarse transform is their least-squares fit (Umeyama 1991; with scale if allowScaling,
  /// a reflection with MirrorMode::On, the better of both after ICP with Auto).
  std::vector<Vec3> movingLandmarks;
  std::vector<Vec3> fixedLandmarks;
  /// Weight w of the landmark pairs in ICP (landmark-weighted ICP). 0 (default): the
  /// landmarks only start ICP. > 0: every ICP step minimises the mean squared point-to-plane
  /// distance of the (kept) surface matches plus w times the mean squared distance of the
  /// transformed Moving landmarks to the Fixed ones (point-to-point, all three coordinates),
  /// so that the landmarks hold what the surfaces leave free (the position along the shaft of
  /// two bones of different lengths) and the surfaces set what the landmarks leave free
  /// (the rotation about the line of nearly collinear landmarks). Both terms are in mm^2.
  double landmarkWeight = 0.0;
  /// Worker threads for the correspondence search; 0 = all hardware threads.
  int threads = 0;
  /// Called from the calling thread only, with a fraction in [0, 1].
  ProgressFn progress;
};

struct RigidAlignmentResult
{
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity(); ///< moving -> fixed
  /// RMS of the distances of the Moving vertices (those in a triangle) to the Fixed surface
  /// over the kept (trimmed) correspondences at the final transform (mm).
  double rmsDistance = 0;
  /// RMS over all moving vertices (equals rmsDistance when trimFraction = 1).
  double rmsDistanceAll = 0;
  int iterations = 0;     ///< ICP iterations of the final run
  bool converged = false; ///< RMS change fell below the tolerance before maxIterations
  double scale = 1;       ///< uniform scale s (1 without allowScaling)
  bool mirrored = false;  ///< the moving mesh was mirrored (det of the linear part < 0)
  /// How ICP was started: "principal axes", "landmarks" or "identity".
  std::string initialisation;
  /// Landmark fit RMS (mm) of the chosen landmark transform (0 without landmarks).
  double landmarkRms = 0;
  /// RMS distance (mm) of the transformed Moving landmarks to the Fixed ones at the final
  /// transform (0 without landmarks).
  double finalLandmarkRms = 0;
  /// Winning candidate with principal axes: index into candidateRms (first the 4 or 8
  /// principal-axis sign candidates, then the input pose, unmirrored and/or mirrored);
  /// -1 without principal axes or with landmarks.
  int candidate = -1;
  /// Signs applied to the moving principal axes (smallest, middle, largest) of the winner;
  /// zero when the input pose won.
  Eigen::Vector3i candidateSigns = Eigen::Vector3i::Ones();
  /// Trimmed RMS of every candidate after candidateIterations ICP iterations (mm).
  std::vector<double> candidateRms;
  std::vector<std::string> warnings;
};

/// Aligns `moving` to `fixed`. Both must be valid triangle surfaces in millimetres (see
/// requireBoneSurface). Throws InputError for empty or non-finite input, metre-scaled meshes,
/// meshes whose sizes differ by more than a units factor without allowScaling, and
/// out-of-range options; AlgorithmError if the ICP solve breaks down.
RigidAlignmentResult alignRigid(
  const TriMesh& moving, const TriMesh& fixed, const RigidAlignmentOptions& options = {});

/// Least-squares transform mapping `from` onto `to` (corresponding points, Umeyama 1991):
/// rotation and translation, with a uniform scale if `scaling`, and a reflection instead of
/// a rotation if `mirrored`. Throws InputError (naming `what`) for fewer than 3 pairs,
/// different counts, non-finite or collinear points.
Eigen::Matrix4d landmarkTransform(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
  bool scaling, bool mirrored, const std::string& what = "RigidAlign landmarks");

/// Applies a 4x4 transform to points.
std::vector<Vec3> transformPoints(const Eigen::Matrix4d& transform, const std::vector<Vec3>& p);

} // namespace ligament
