// Bone mesh preparation: real segmentation output in, clean model-ready bones out.
// One function per step (convertUnits, repairMesh, changeResolution, detectAnatomy) and
// prepareBone(), which runs them in order and fills a PreparationReport. Units: millimetres
// after convertUnits. Repair, remeshing and decimation use CGAL Polygon Mesh Processing and
// Surface_mesh_simplification. Details and limits: docs/PrepareBone.md.
#pragma once

#include "Mesh.h"

#include <string>
#include <vector>

namespace ligament
{

enum class BoneType
{
  Radius = 0,
  Ulna = 1,
  Generic = 2 ///< expected length range given by the user
};

/// Expected length (mm) of a full bone of each type; Generic uses the user's range.
struct LengthRange
{
  double min = 0;
  double max = 0;
};
LengthRange expectedLength(BoneType type, const LengthRange& genericRange);
const char* boneTypeName(BoneType type);

enum class UnitMode
{
  Automatic = 0,   ///< mm, m, cm or um, whichever first puts the length (partial bones: the largest extent) in the expected range
  Millimetres = 1, ///< already mm (factor 1)
  Centimetres = 2, ///< factor 10
  Metres = 3,      ///< factor 1000
  Explicit = 4,    ///< UnitOptions::scale
  Normalise = 5    ///< arbitrary units: scale to the middle of the expected range
};

struct UnitOptions
{
  UnitMode mode = UnitMode::Automatic;
  double scale = 1.0; ///< used with UnitMode::Explicit, > 0
  BoneType type = BoneType::Radius;
  LengthRange genericRange{ 10.0, 1000.0 }; ///< expected full length (mm) of a Generic bone
};

/// How the unit was decided.
struct UnitDecision
{
  double scale = 1.0;   ///< mm per input unit; the mesh was multiplied by this
  std::string unit;     ///< "mm", "cm", "m", "um", "explicit", "normalised"
  std::string reason;   ///< the measured length and the range it was checked against
  double inputLength = 0; ///< length along the length axis, input units
  bool partial = false;   ///< judged a partial bone (a cut end): the lower bound was relaxed
};

/// A boundary loop of the surface and whether it is a cut (a planar opening as wide as the
/// bone, as where a CT scan or a segmentation ends) or a hole.
struct BoundaryLoop
{
  std::vector<int> vertices; ///< in order along the loop
  Vec3 centroid = Vec3::Zero();
  Vec3 areaVector = Vec3::Zero(); ///< sum of (p_i x p_i+1) / 2: the spanned area times its normal
  double diameter = 0;            ///< largest distance between two loop vertices
  double planarity = 0;           ///< RMS distance of the vertices to their best plane / diameter
  bool cut = false;
};

/// The boundary loops of a manifold-ish triangle surface (edges used by exactly one triangle,
/// chained). `boneWidth` (second principal extent) decides which loops are cuts: diameter at
/// least 0.5 x width, spanned area at least 0.25 x diameter^2, planarity under 0.15.
std::vector<BoundaryLoop> boundaryLoops(const TriMesh& mesh, double boneWidth);

/// Multiplies the points by the decided factor. Throws InputError when Automatic finds no
/// unit (the message gives the length, the ranges and what to set) or the scale is invalid.
/// `filledCuts`: cuts closed by repairMesh (RepairReport::filledCuts), in the mesh's frame.
UnitDecision convertUnits(TriMesh& mesh, const UnitOptions& options,
  const std::vector<BoundaryLoop>& filledCuts = {});

enum class HoleFilling
{
  None = 0,     ///< leave every opening
  HolesOnly = 1,///< fill holes, keep cuts open (partial bones stay open)
  All = 2       ///< fill holes and cuts (closes partial bones)
};

struct RepairOptions
{
  HoleFilling fillHoles = HoleFilling::HolesOnly;
  bool removeSmallComponents = true; ///< drop pieces with fewer than 5 % of the faces
  bool removeSpikes = true;          ///< move isolated spike vertices back onto their one-ring
  double spikeFactor = 8.0;          ///< spike: offset from the one-ring centroid > factor x mean ring edge
};

struct RepairReport
{
  std::size_t mergedPoints = 0;        ///< duplicate points merged
  std::size_t duplicateFaces = 0;      ///< duplicate triangles removed (either orientation)
  std::size_t degenerateFaces = 0;     ///< triangles with a repeated vertex or zero area removed
  std::size_t isolatedPoints = 0;      ///< points used by no triangle removed
  std::size_t nonManifoldSplits = 0;   ///< vertices duplicated to resolve non-manifold edges and vertices
  std::size_t stitchedEdges = 0;       ///< border edge pairs stitched
  std::size_t removedComponents = 0;   ///< small disconnected pieces removed
  std::size_t removedComponentFaces = 0;
  std::size_t spikes = 0;              ///< spike vertices moved
  std::size_t reorientedComponents = 0;///< components flipped to face outward
  std::size_t holesFilled = 0;
  std::size_t holesLeft = 0;           ///< holes (not cuts) left open
  std::size_t cuts = 0;                ///< cut openings (kept open unless HoleFilling::All)
  std::size_t cutsFilled = 0;
  std::size_t selfIntersections = 0;   ///< pairs of intersecting triangles (reported, not fixed)
  /// The cuts that were filled (HoleFilling::All): they still tell the length axis and the
  /// cut end of a partial bone (pass them to convertUnits and detectAnatomy).
  std::vector<BoundaryLoop> filledCuts;
};

/// Repairs a triangle surface in place (CGAL polygon soup repair and orientation, stitching,
/// degenerate faces, non-manifold vertices, components, spikes, holes, outward orientation).
/// Throws InputError when nothing usable is left.
RepairReport repairMesh(TriMesh& mesh, const RepairOptions& options, const ProgressFn& progress = {});

enum class ResolutionMethod
{
  Keep = 0,       ///< no change
  Isotropic = 1,  ///< CGAL isotropic_remeshing (near-equilateral triangles)
  Decimate = 2    ///< CGAL edge collapse (Garland-Heckbert quadrics): keeps shape, uneven triangles
};

struct ResolutionOptions
{
  ResolutionMethod method = ResolutionMethod::Isotropic;
  int targetVertices = 3000;     ///< used when targetEdgeLength <= 0
  double targetEdgeLength = 0;   ///< mm; > 0 overrides targetVertices
  int iterations = 3;            ///< isotropic remeshing iterations
  double featureAngle = 60.0;    ///< degrees: sharper edges are kept as features by the remesher
  double tolerance = 1.0;        ///< mm; a larger Hausdorff distance gives a warning
};

struct ResolutionReport
{
  std::string method;
  double edgeLength = 0;     ///< target edge length used (mm)
  std::size_t pointsBefore = 0, pointsAfter = 0;
  double hausdorff = 0;      ///< symmetric, vertex to surface (Similarity, point-to-surface), mm
  double meanDistance = 0;   ///< average symmetric surface distance, mm
  bool withinTolerance = true;
};

/// Remeshes or decimates in place and measures the Hausdorff distance to the mesh before.
ResolutionReport changeResolution(TriMesh& mesh, const ResolutionOptions& options,
  const ProgressFn& progress = {});

enum class DistalEndChoice
{
  Automatic = 0,  ///< shape cues (see detectAnatomy)
  MinusAxis = 1,  ///< towards -axis (axis sign: largest coordinate component positive)
  PlusAxis = 2,   ///< towards +axis
  NearerHint = 3  ///< the end nearer AnatomyOptions::distalHint
};

enum class BoneSide
{
  Unknown = 0,
  Left = 1,
  Right = 2
};

const char* boneSideName(BoneSide side); ///< "left", "right", "unknown"

/// The side of a bone told by a reference bone of the same type (and the same part: full or
/// the same partial segment) whose side is known: the bone is rigidly aligned (principal axes
/// + ICP, with one uniform scale, alignRigid) to the reference once as it is and once
/// mirrored. The fit of the same side is clearly better; when neither RMS distance is at
/// least `minRatio` times the other the side is undetermined (nearly mirror-symmetric shapes).
struct SideDecision
{
  BoneSide side = BoneSide::Unknown;
  bool determined = false;
  double rmsDirect = 0;   ///< RMS distance (mm) of the bone fitted to the reference as it is
  double rmsMirrored = 0; ///< ... and mirrored
  double ratio = 1;       ///< worse / better RMS
  double minRatio = 0;    ///< the threshold used
  std::string method;     ///< "reference (RMS mirrored x mm vs y mm ...)" or "undetermined (...)"
};

/// Default threshold of detectSide: the worse fit must be 1.2 times the better one.
constexpr double kSideRatioThreshold = 1.2;

/// Side of `bone` from `reference` (both mm; referenceSide Left or Right). Throws InputError
/// for an unknown referenceSide, minRatio <= 1, or meshes alignRigid refuses (empty,
/// non-finite, metre-scaled).
SideDecision detectSide(const TriMesh& bone, const TriMesh& reference, BoneSide referenceSide,
  double minRatio = kSideRatioThreshold, int threads = 0, const ProgressFn& progress = {});

struct AnatomyOptions
{
  BoneType type = BoneType::Radius;
  DistalEndChoice distal = DistalEndChoice::Automatic;
  Vec3 distalHint = Vec3::Zero();
  /// From the user; overrides the reference (a disagreeing reference gives a warning).
  BoneSide side = BoneSide::Unknown;
  /// Optional reference bone of known side (detectSide), in mm after prepareBone's unit step
  /// (prepareBone converts it with automatic units first). Not owned.
  const TriMesh* sideReference = nullptr;
  BoneSide referenceSide = BoneSide::Unknown;
  double sideRatioThreshold = kSideRatioThreshold;
};

struct Anatomy
{
  Vec3 centroid = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  ///< unit length axis; from distal to proximal when distalKnown
  double length = 0;          ///< extent along axis (mm)
  bool partial = false;       ///< the bone has a cut end (a partial shaft)
  bool distalKnown = false;
  Vec3 distalEnd = Vec3::Zero();   ///< most distal vertex (valid when distalKnown)
  Vec3 proximalEnd = Vec3::Zero(); ///< most proximal vertex (valid when distalKnown)
  std::string axisMethod;     ///< "principal axis" or "cut normal"
  std::string distalMethod;   ///< "automatic", "-axis", "+axis", "hint", "undetermined"
  std::string distalReason;
  double endSizeMinus = 0, endSizePlus = 0; ///< largest section diameters near each end (mm)
  BoneSide side = BoneSide::Unknown;
  std::string sideMethod;     ///< "given", "reference (...)", "undetermined ..."
  bool sideCompared = false;  ///< a reference was given: sideDecision is valid
  SideDecision sideDecision;
};

/// Length axis, length, ends and side. Full (closed) bones: the principal axis; radius distal
/// at its larger end (distal flare vs radial head), ulna distal at its smaller end (ulnar
/// head vs olecranon), the ends must differ by 15 % in largest section diameter. Partial
/// bones (a cut end): the axis is the cut's normal, the cut end is taken as proximal (the
/// intact end distal, as for distal segments from wrist CT). Generic bones: only by hint or
/// given end. Throws InputError only for bad hints.
Anatomy detectAnatomy(const TriMesh& mesh, const AnatomyOptions& options,
  const std::vector<BoundaryLoop>& filledCuts = {}, const ProgressFn& progress = {});

struct PreparationOptions
{
  UnitOptions units;
  RepairOptions repair;
  ResolutionOptions resolution;
  AnatomyOptions anatomy; ///< its type is taken from units.type
};

/// Everything prepareBone measured and changed.
struct PreparationReport
{
  std::size_t inputPoints = 0, inputTriangles = 0;
  UnitDecision units;
  RepairReport repair;
  ResolutionReport resolution;
  Anatomy anatomy;
  // The output surface.
  std::size_t points = 0, triangles = 0;
  std::size_t boundaryEdges = 0, nonManifoldEdges = 0, inconsistentEdges = 0;
  double area = 0, volume = 0; ///< volume: signed, meaningful when closed
  bool closed = false;
  std::vector<std::string> warnings;
  std::vector<std::string> log; ///< one line per step, in order

  /// The printed summary: the log lines, then the warnings.
  std::string summary() const;
};

/// Runs convertUnits, repairMesh, changeResolution and detectAnatomy. Throws InputError for
/// empty meshes, non-finite coordinates, bad indices, unknown units or bad options, and
/// AlgorithmError when the output is still not a manifold, consistently oriented surface.
TriMesh prepareBone(const TriMesh& input, const PreparationOptions& options,
  PreparationReport& report, const ProgressFn& progress = {});

} // namespace ligament
