#include "ShapeModelBuilder.h"
#include "TextFormat.h"

#include "MeshChecks.h"
#include "RigidAlignment.h"
#include "SpatialSearch.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace ligament
{

namespace
{
std::string num(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

std::vector<ModelLandmark> toModelLandmarks(const TriMesh& reference, const LandmarkSet& set)
{
  std::vector<ModelLandmark> out;
  if (set.empty())
    return out;
  const PointIndex index(reference.points);
  for (const auto& [label, p] : set)
  {
    if (!p.allFinite())
    {
      throw InputError("shape model: reference landmark '" + label + "' has a non-finite position");
    }
    ModelLandmark m;
    m.label = label;
    m.pointId = index.nearest(p).first;
    m.position = p;
    out.push_back(m);
  }
  return out;
}

/// Position of `label` in `set`, or throws naming the shape.
const Vec3& landmarkOf(const LandmarkSet& set, const std::string& label, int shape,
  const LandmarkSet& reference)
{
  for (const auto& [l, p] : set)
  {
    if (l == label)
      return p;
  }
  std::string have;
  for (const auto& lp : set)
    have += (have.empty() ? "" : ", ") + lp.first;
  std::string want;
  for (const auto& lp : reference)
    want += (want.empty() ? "" : ", ") + lp.first;
  throw InputError("shape model: landmark '" + label + "' is missing from shape " +
    std::to_string(shape) + " (it has: " + (have.empty() ? "none" : have) +
    "); every shape needs the reference's landmarks " + want);
}
} // namespace

ShapeModel buildPcaModel(const std::vector<TriMesh>& meshes, const PcaOptions& o)
{
  const int n = static_cast<int>(meshes.size());
  if (n < 2)
  {
    throw InputError("PCA shape model: needs at least 2 meshes in correspondence (got " +
      std::to_string(n) + "); add training shapes");
  }
  if (o.referenceIndex < 0 || o.referenceIndex >= n)
  {
    throw InputError("PCA shape model: reference index " + std::to_string(o.referenceIndex) +
      " is outside 0.." + std::to_string(n - 1));
  }
  if (!(o.noiseVariance >= 0) || !std::isfinite(o.noiseVariance))
  {
    throw InputError("PCA shape model: the noise variance must be >= 0 mm^2 (got " +
      num(o.noiseVariance) + ")");
  }
  if (o.maxModes < 0)
  {
    throw InputError("PCA shape model: the number of modes must be >= 0 (0 = all)");
  }
  const std::size_t N = meshes[0].points.size();
  for (int s = 0; s < n; ++s)
  {
    if (meshes[static_cast<std::size_t>(s)].points.size() != N)
    {
      throw InputError("PCA shape model: mesh " + std::to_string(s) + " has " +
        std::to_string(meshes[static_cast<std::size_t>(s)].points.size()) + " vertices but mesh 0 has " +
        std::to_string(N) + "; PCA needs meshes in correspondence (same vertex count and order): "
        "register a reference to every shape first (BuildShapeModel does)");
    }
    requireFinitePoints(meshes[static_cast<std::size_t>(s)].points,
      "PCA shape model mesh " + std::to_string(s));
  }
  if (N == 0)
  {
    throw InputError("PCA shape model: the meshes are empty");
  }
  const auto D = static_cast<Eigen::Index>(3 * N);
  Eigen::MatrixXd X(n, D);
  for (int s = 0; s < n; ++s)
    for (std::size_t i = 0; i < N; ++i)
      X.block<1, 3>(s, static_cast<Eigen::Index>(3 * i)) =
        meshes[static_cast<std::size_t>(s)].points[i].transpose();
  const Eigen::VectorXd mean = X.colwise().mean().transpose();
  X.rowwise() -= mean.transpose();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const Eigen::VectorXd sampleVar = sv.array().square() / static_cast<double>(n - 1);
  const double top = sampleVar.size() ? sampleVar(0) : 0.0;
  int k = 0;
  while (k < sampleVar.size() && k < n - 1 && sampleVar(k) > 1e-12 * top &&
    sampleVar(k) - o.noiseVariance > 1e-12 * top && (o.maxModes == 0 || k < o.maxModes))
    ++k;
  if (!(top > 0) || k == 0)
  {
    throw InputError("PCA shape model: the training meshes do not vary" +
      std::string(top > 0 ? " by more than the noise variance " + num(o.noiseVariance) + " mm^2"
                          : " (all identical)") + "; nothing to model");
  }
  ShapeModel model;
  model.reference = meshes[static_cast<std::size_t>(o.referenceIndex)];
  model.mean = mean;
  model.basis = svd.matrixV().leftCols(k);
  model.variance = (sampleVar.head(k).array() - o.noiseVariance).matrix();
  model.noiseVariance = o.noiseVariance;
  model.landmarks = toModelLandmarks(model.reference, o.referenceLandmarks);
  model.buildTime = isoTimeNow();
  model.builderName = "LigamentModeling PCA model builder";
  model.builderParameters = { { "numberOfShapes", std::to_string(n) },
    { "noiseVariance", num(o.noiseVariance) }, { "referenceIndex", std::to_string(o.referenceIndex) },
    { "rank", std::to_string(k) } };
  return model;
}

namespace
{

/// The low-rank GP of process 0, sent to every process of the group.
ShapeModel sharedLowRankApproximation(
  ProcessGroup& group, const TriMesh& reference, const MatrixValuedKernel& kernel, const LowRankOptions& lr)
{
  ShapeModel gp;
  std::string error;
  std::vector<double> buf;
  if (group.rank() == 0)
  {
    try
    {
      gp = lowRankApproximation(reference, kernel, lr);
      buf.reserve(static_cast<std::size_t>(1 + gp.variance.size() + gp.mean.size() + gp.basis.size()));
      buf.push_back(static_cast<double>(gp.rank()));
      buf.insert(buf.end(), gp.variance.data(), gp.variance.data() + gp.variance.size());
      buf.insert(buf.end(), gp.mean.data(), gp.mean.data() + gp.mean.size());
      buf.insert(buf.end(), gp.basis.data(), gp.basis.data() + gp.basis.size());
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  group.broadcast(error, 0);
  if (!error.empty())
    throw InputError(error);
  group.broadcast(buf, 0);
  if (group.rank() != 0)
  {
    const auto k = static_cast<Eigen::Index>(buf.at(0));
    const auto n3 = static_cast<Eigen::Index>(3 * reference.points.size());
    if (static_cast<Eigen::Index>(buf.size()) != 1 + k + n3 + n3 * k)
      throw AlgorithmError("shape model: the Gaussian process received from process 0 has the "
                           "wrong size (do all processes have the same training shapes?)");
    gp.reference = reference;
    gp.variance = Eigen::Map<const Eigen::VectorXd>(buf.data() + 1, k);
    gp.mean = Eigen::Map<const Eigen::VectorXd>(buf.data() + 1 + k, n3);
    gp.basis = Eigen::Map<const Eigen::MatrixXd>(buf.data() + 1 + k + n3, n3, k);
    gp.noiseVariance = 0.0;
    gp.builderName = "LigamentModeling GaussianProcess lowRankApproximation (from process 0)";
  }
  return gp;
}

/// Every registration (or its error) from the process that made it to every process; throws
/// the first error everywhere.
void shareRegistrations(ProcessGroup& group, const TriMesh& reference, int ref,
  ModelBuildingResult& out, std::vector<std::string>& failures)
{
  const int n = static_cast<int>(out.registered.size());
  for (int s = 0; s < n; ++s)
  {
    if (s == ref)
      continue;
    const auto us = static_cast<std::size_t>(s);
    const int owner = out.registeredBy[us];
    group.broadcast(failures[us], owner);
    if (!failures[us].empty())
      continue;
    std::vector<double> buf;
    if (group.rank() == owner)
    {
      buf = { out.registrationMeanDistance[us], out.registrationRmsDistance[us] };
      for (const auto& p : out.registered[us].points)
        buf.insert(buf.end(), { p.x(), p.y(), p.z() });
    }
    group.broadcast(buf, owner);
    if (group.rank() != owner)
    {
      if (buf.size() != 2 + 3 * reference.points.size())
        throw AlgorithmError("shape model: a registration received from process " +
          std::to_string(owner) + " has the wrong size");
      out.registrationMeanDistance[us] = buf[0];
      out.registrationRmsDistance[us] = buf[1];
      TriMesh m;
      m.triangles = reference.triangles;
      for (std::size_t i = 0; i < reference.points.size(); ++i)
        m.points.emplace_back(buf[2 + 3 * i], buf[3 + 3 * i], buf[4 + 3 * i]);
      out.registered[us] = std::move(m);
    }
  }
  for (int s = 0; s < n; ++s)
    if (!failures[static_cast<std::size_t>(s)].empty())
      throw AlgorithmError("shape model: registration of training shape " + std::to_string(s) +
        " (on process " + std::to_string(out.registeredBy[static_cast<std::size_t>(s)]) +
        ") failed: " + failures[static_cast<std::size_t>(s)]);
}

} // namespace

void requireComparableExtents(const std::vector<TriMesh>& shapes, const std::string& what)
{
  std::size_t small = 0, large = 0;
  std::vector<double> extents;
  for (const TriMesh& s : shapes)
  {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Vec3& p : s.points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    extents.push_back(s.points.empty() ? 0.0 : (hi - lo).maxCoeff());
    if (extents.back() < extents[small])
      small = extents.size() - 1;
    if (extents.back() > extents[large])
      large = extents.size() - 1;
  }
  if (!extents.empty() && extents[large] > kMaxUnitsRatio * extents[small])
  {
    throw InputError(what + ": mixed units: shape " + std::to_string(small) + " is " +
      num(extents[small]) + " mm in its largest extent and shape " + std::to_string(large) + " " +
      num(extents[large]) + " mm (more than " + num(kMaxUnitsRatio) +
      "x apart); scale them all to millimetres");
  }
}

ModelBuildingResult buildShapeModel(const std::vector<TriMesh>& shapes,
  const std::vector<LandmarkSet>& landmarks, const ModelBuildingOptions& o)
{
  const int n = static_cast<int>(shapes.size());
  if (n < 2)
  {
    throw InputError("shape model: needs at least 2 training shapes (got " + std::to_string(n) +
      "); add shapes to the input collection");
  }
  const int ref = o.referenceIndex < 0 ? 0 : o.referenceIndex;
  if (ref >= n)
  {
    throw InputError("shape model: reference index " + std::to_string(o.referenceIndex) +
      " is outside 0.." + std::to_string(n - 1) + " (the number of shapes minus one)");
  }
  if (!landmarks.empty() && static_cast<int>(landmarks.size()) != n)
  {
    throw InputError("shape model: " + std::to_string(landmarks.size()) + " landmark sets for " +
      std::to_string(n) + " shapes; give one landmark set per shape (same order) or none");
  }
  for (int s = 0; s < n; ++s)
  {
    requireValidSurface(shapes[static_cast<std::size_t>(s)], "shape model training shape " + std::to_string(s));
  }
  requireComparableExtents(shapes, "shape model");
  if (o.surfaceAlignment && !(o.alignmentLandmarkWeight > 0 && std::isfinite(o.alignmentLandmarkWeight)))
  {
    throw InputError("shape model: the alignment landmark weight must be > 0 (got " +
      num(o.alignmentLandmarkWeight) + "); 1 weighs the landmarks' mean squared distance like "
      "the surfaces' (switch the surface term off to align by the landmarks alone)");
  }
  const KernelPtr kernel = makeMultiScaleKernel(o.kernel);
  const TriMesh& reference = shapes[static_cast<std::size_t>(ref)];
  const bool useLandmarks = !landmarks.empty() && !landmarks[static_cast<std::size_t>(ref)].empty();
  const LandmarkSet refLandmarks = useLandmarks ? landmarks[static_cast<std::size_t>(ref)] : LandmarkSet{};
  if (useLandmarks)
  {
    for (int s = 0; s < n; ++s)
      for (const auto& lp : refLandmarks)
        landmarkOf(landmarks[static_cast<std::size_t>(s)], lp.first, s, refLandmarks);
  }
  auto progress = [&](double f) {
    if (o.progress)
      o.progress(f);
  };

  ModelBuildingResult out;
  out.referenceIndex = ref;
  // 1. the GP model on the reference (with processes: computed by process 0, sent to all)
  ProcessGroup* group = o.processes && o.processes->size() > 1 ? o.processes : nullptr;
  LowRankOptions lr = o.lowRank;
  lr.threads = o.threads;
  lr.progress = [&](double f) { progress(0.2 * f); };
  if (!group)
    out.gpModel = lowRankApproximation(reference, *kernel, lr);
  else
    out.gpModel = sharedLowRankApproximation(*group, reference, *kernel, lr);
  out.gpModel.landmarks = toModelLandmarks(reference, refLandmarks);
  out.gpModel.builderParameters.emplace_back("landmarkScale", num(o.kernel.landmarkScale));
  out.gpModel.builderParameters.emplace_back("landmarkSigma", num(o.kernel.landmarkSigma));
  out.gpModel.builderParameters.emplace_back("boneScale", num(o.kernel.boneScale));
  out.gpModel.builderParameters.emplace_back("boneSigma", num(o.kernel.boneSigma));

  // 2. rigid alignment to the reference
  out.motions.resize(static_cast<std::size_t>(n));
  out.aligned.resize(static_cast<std::size_t>(n));
  out.alignedLandmarks.resize(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s)
  {
    const auto us = static_cast<std::size_t>(s);
    RigidMotion m;
    if (s != ref && o.alignRigidly)
    {
      // With >= 3 labelled landmarks: their least-squares (Kabsch) fit, refined by
      // landmark-weighted ICP on the surfaces (surfaceAlignment). The landmarks alone leave
      // the rotation about their line free when they are nearly collinear (crest landmarks
      // along the shaft), so it follows their noise; surface ICP alone slides bones of
      // different lengths along the shaft and tilts them (the synthetic demo cohort by up to
      // 21 mm and 13 degrees away from the landmark fit), which PCA then learns as modes.
      // Together the landmarks hold the position along the shaft and the surfaces set the
      // rotation about it. Without landmarks (or collinear ones): principal axes + ICP.
      bool done = false;
      if (useLandmarks && refLandmarks.size() >= 3)
      {
        // Landmark-weighted ICP from the landmarks' fit (RigidAlignmentOptions::landmarkWeight).
        RigidAlignmentOptions ro;
        ro.threads = o.threads;
        ro.usePrincipalAxes = false;
        ro.landmarkWeight = o.alignmentLandmarkWeight;
        for (const auto& lp : refLandmarks)
        {
          ro.movingLandmarks.push_back(landmarkOf(landmarks[us], lp.first, s, refLandmarks));
          ro.fixedLandmarks.push_back(lp.second);
        }
        try
        {
          m = o.surfaceAlignment
            ? rigidMotion(alignRigid(shapes[us], reference, ro).transform)
            : alignPoints(ro.movingLandmarks, ro.fixedLandmarks);
          done = true;
        }
        catch (const InputError& e)
        {
          if (std::string(e.what()).find("one line") == std::string::npos)
            throw;
          // collinear landmarks: principal axes + ICP
        }
      }
      if (!done)
      {
        RigidAlignmentOptions ro;
        ro.threads = o.threads;
        m = rigidMotion(alignRigid(shapes[us], reference, ro).transform);
      }
    }
    out.motions[us] = m;
    out.aligned[us] = transformed(shapes[us], m);
    if (!landmarks.empty())
    {
      for (const auto& [l, p] : landmarks[us])
        out.alignedLandmarks[us].emplace_back(l, m.apply(p));
    }
    progress(0.2 + 0.1 * (s + 1) / n);
  }

  // 3. registration of the GP model to every shape (with processes: shape s by process
  // s % size, then every registration to every process)
  out.registered.resize(static_cast<std::size_t>(n));
  out.registrationMeanDistance.assign(static_cast<std::size_t>(n), 0.0);
  out.registrationRmsDistance.assign(static_cast<std::size_t>(n), 0.0);
  out.registeredBy.assign(static_cast<std::size_t>(n), 0);
  const int me = group ? group->rank() : 0, procs = group ? group->size() : 1;
  std::vector<std::string> failures(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s)
  {
    const auto us = static_cast<std::size_t>(s);
    out.registeredBy[us] = s % procs;
    if (s == ref)
    {
      out.registered[us] = reference;
      continue;
    }
    if (s % procs != me)
      continue;
    FittingOptions fo = o.fitting;
    fo.threads = o.threads;
    fo.landmarks.clear();
    for (const auto& ml : out.gpModel.landmarks)
    {
      PointObservation ob;
      ob.pointId = ml.pointId;
      // Offset of the labelled landmark from its vertex on the reference is kept.
      ob.position = landmarkOf(out.alignedLandmarks[us], ml.label, s, refLandmarks) -
        (ml.position - reference.points[static_cast<std::size_t>(ml.pointId)]);
      fo.landmarks.push_back(ob);
    }
    const double from = 0.3 + 0.65 * s / n, to = 0.3 + 0.65 * (s + 1) / n;
    fo.progress = [&, from, to](double f) { progress(from + (to - from) * f); };
    try
    {
      const FittingResult fit = fitShapeModel(out.gpModel, out.aligned[us], fo);
      out.registered[us] = fit.fitted;
      out.registrationMeanDistance[us] = fit.meanDistance;
      out.registrationRmsDistance[us] = fit.rmsDistance;
    }
    catch (const std::exception& e)
    {
      if (!group)
        throw;
      failures[us] = e.what(); // sent to the others below, then thrown everywhere
    }
  }
  if (group)
    shareRegistrations(*group, reference, ref, out, failures);
  // 4. PCA
  PcaOptions po;
  po.noiseVariance = o.noiseVariance;
  po.maxModes = o.maxModes;
  po.referenceIndex = ref;
  po.referenceLandmarks = refLandmarks;
  out.model = buildPcaModel(out.registered, po);
  out.model.builderName = "LigamentModeling GPMM registration + PCA";
  for (const auto& kv : out.gpModel.builderParameters)
    out.model.builderParameters.emplace_back("gp." + kv.first, kv.second);
  progress(1.0);
  return out;
}

CrossValidationResult crossValidateShapeModel(const std::vector<TriMesh>& shapes,
  const std::vector<LandmarkSet>& landmarks, const ModelBuildingOptions& o)
{
  const int n = static_cast<int>(shapes.size());
  if (n < 3)
  {
    throw InputError("shape model cross-validation: leave-one-out needs at least 3 shapes (got " +
      std::to_string(n) + "), so that every left-out model is built from 2 or more");
  }
  ModelBuildingOptions bo = o;
  bo.progress = [&](double f) {
    if (o.progress)
      o.progress(0.6 * f);
  };
  const ModelBuildingResult all = buildShapeModel(shapes, landmarks, bo);
  CrossValidationResult out;
  for (const auto& ml : all.model.landmarks)
    out.landmarkLabels.push_back(ml.label);
  for (int i = 0; i < n; ++i)
  {
    std::vector<TriMesh> rest;
    for (int s = 0; s < n; ++s)
      if (s != i)
        rest.push_back(all.registered[static_cast<std::size_t>(s)]);
    PcaOptions po;
    po.noiseVariance = o.noiseVariance;
    po.maxModes = o.maxModes;
    po.referenceIndex = 0;
    ShapeModel m = buildPcaModel(rest, po);
    m.landmarks = all.model.landmarks;
    FittingOptions fo = o.fitting;
    fo.threads = o.threads;
    fo.landmarks.clear();
    const FittingResult fit = fitShapeModel(m, all.aligned[static_cast<std::size_t>(i)], fo);
    CrossValidationRow row;
    row.shape = i;
    row.meanDistance = fit.meanDistance;
    row.rmsDistance = fit.rmsDistance;
    row.maxDistance = fit.maxDistance;
    for (const auto& ml : m.landmarks)
    {
      const Vec3 labelled =
        landmarkOf(all.alignedLandmarks[static_cast<std::size_t>(i)], ml.label, i, {});
      const Vec3 offset = ml.position - all.model.reference.points[static_cast<std::size_t>(ml.pointId)];
      row.landmarkError.push_back(
        (fit.fitted.points[static_cast<std::size_t>(ml.pointId)] + offset - labelled).norm());
    }
    out.rows.push_back(row);
    if (o.progress)
      o.progress(0.6 + 0.4 * (i + 1) / n);
  }
  return out;
}

} // namespace ligament
