#include "vtkRigidAlign.h"

#include "MeshConversion.h"
#include "RigidAlignment.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkReverseSense.h>
#include <vtkTransform.h>
#include <vtkTransformFilter.h>

#include <map>
#include <set>
#include <string>

vtkStandardNewMacro(vtkRigidAlign);

namespace
{
/// Landmark pairs from the two optional landmark inputs: by the string point array `Label`
/// when both have one, else by point order.
void readLandmarkPairs(vtkPointSet* moving, vtkPointSet* fixed, std::vector<ligament::Vec3>& m,
  std::vector<ligament::Vec3>& f)
{
  if (!moving && !fixed)
  {
    return;
  }
  if (!moving || !fixed)
  {
    throw ligament::InputError(std::string("RigidAlign: only the ") +
      (moving ? "MovingLandmarks" : "FixedLandmarks") +
      " input is connected; connect both landmark inputs (corresponding points on Moving and "
      "on Fixed) or neither");
  }
  vtkAbstractArray* lm = moving->GetPointData()->GetAbstractArray("Label");
  vtkAbstractArray* lf = fixed->GetPointData()->GetAbstractArray("Label");
  if (!lm || !lf)
  {
    m = ligament::vtk::toPoints(moving, "RigidAlign input MovingLandmarks");
    f = ligament::vtk::toPoints(fixed, "RigidAlign input FixedLandmarks");
    return; // paired by order; counts are checked by the core
  }
  std::map<std::string, ligament::Vec3> byLabel;
  for (vtkIdType i = 0; i < fixed->GetNumberOfPoints(); ++i)
  {
    ligament::Vec3 p;
    fixed->GetPoint(i, p.data());
    if (!byLabel.emplace(lf->GetVariantValue(i).ToString(), p).second)
    {
      throw ligament::InputError("RigidAlign: landmark label '" +
        lf->GetVariantValue(i).ToString() +
        "' appears more than once in FixedLandmarks; labels must be unique");
    }
  }
  std::set<std::string> seen;
  for (vtkIdType i = 0; i < moving->GetNumberOfPoints(); ++i)
  {
    const std::string label = lm->GetVariantValue(i).ToString();
    if (!seen.insert(label).second)
    {
      throw ligament::InputError("RigidAlign: landmark label '" + label +
        "' appears more than once in MovingLandmarks; labels must be unique");
    }
    auto it = byLabel.find(label);
    if (it == byLabel.end())
    {
      std::string present;
      for (const auto& kv : byLabel)
        present += (present.empty() ? "" : ", ") + kv.first;
      throw ligament::InputError("RigidAlign: landmark '" + label +
        "' of MovingLandmarks is not in FixedLandmarks (labels there: " + present +
        "); give the same labels on both");
    }
    ligament::Vec3 p;
    moving->GetPoint(i, p.data());
    m.push_back(p);
    f.push_back(it->second);
  }
}
} // namespace

vtkRigidAlign::vtkRigidAlign()
{
  this->SetPortTypes({ "vtkPolyData", "vtkPolyData", "vtkPointSet?", "vtkPointSet?" },
    { "vtkPolyData" });
  this->NumberOfThreads = this->Options.threads;
}

int vtkRigidAlign::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* moving = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* fixed = vtkPolyData::GetData(inputVector[1], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!fixed)
  {
    throw ligament::InputError("RigidAlign input Fixed is missing: connect the surface to "
                               "align to (the target) to the Fixed input");
  }
  if (this->GetMirror() < MIRROR_OFF || this->GetMirror() > MIRROR_AUTO)
  {
    throw ligament::InputError("RigidAlign: Mirror is " + std::to_string(this->GetMirror()) +
      "; use 0 (off), 1 (mirror Moving first, left <-> right) or 2 (automatic)");
  }
  const ligament::TriMesh m = ligament::vtk::toTriMesh(moving, "RigidAlign input Moving");
  const ligament::TriMesh f = ligament::vtk::toTriMesh(fixed, "RigidAlign input Fixed");
  this->UpdateProgress(0.05);

  ligament::RigidAlignmentOptions opt = this->Options;
  opt.threads = this->NumberOfThreads;
  readLandmarkPairs(vtkPointSet::GetData(inputVector[2], 0),
    vtkPointSet::GetData(inputVector[3], 0), opt.movingLandmarks, opt.fixedLandmarks);
  opt.progress = this->Progress(0.05, 0.95);
  const ligament::RigidAlignmentResult r = ligament::alignRigid(m, f, opt);
  for (const auto& w : r.warnings)
  {
    this->Warn(w);
  }

  // Move the original Moving data set (all arrays; active normals and vectors transformed).
  vtkNew<vtkMatrix4x4> matrix;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      matrix->SetElement(i, j, r.transform(i, j));
  vtkNew<vtkTransform> transform;
  transform->SetMatrix(matrix);
  vtkNew<vtkPolyData> in;
  in->ShallowCopy(moving);
  vtkNew<vtkTransformFilter> tf;
  tf->SetInputData(in);
  tf->SetTransform(transform);
  tf->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  tf->Update();
  if (r.mirrored)
  {
    // A reflection turns outward triangles inward: reverse the polygon order. Normals were
    // already mapped by the transform (inverse transpose), so they are not flipped again.
    vtkNew<vtkReverseSense> rs;
    rs->SetInputData(tf->GetOutput());
    rs->ReverseCellsOn();
    rs->ReverseNormalsOff();
    rs->Update();
    output->ShallowCopy(rs->GetOutput());
  }
  else
  {
    output->ShallowCopy(tf->GetOutput());
  }

  vtkFieldData* fd = output->GetFieldData();
  fd->DeepCopy(moving->GetFieldData());
  // PrepareBone's geometric field data move with the bone: its axis (a direction) and its
  // end points (points); the distal-to-proximal sense of the axis is kept.
  for (const char* name : { "LengthAxis", "DistalEnd", "ProximalEnd" })
  {
    ligament::Vec3 v;
    if (!ligament::vtk::readField(fd, name, v))
    {
      continue;
    }
    const bool point = std::string(name) != "LengthAxis";
    Eigen::Vector4d h(v.x(), v.y(), v.z(), point ? 1.0 : 0.0);
    const Eigen::Vector4d m = r.transform * h;
    ligament::Vec3 moved = m.head<3>();
    if (!point && moved.norm() > 0)
    {
      moved.normalize();
    }
    fd->RemoveArray(name);
    ligament::vtk::addField(fd, name, moved);
  }
  vtkNew<vtkDoubleArray> t;
  t->SetName("Transform");
  t->SetNumberOfComponents(16);
  t->SetNumberOfTuples(1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      t->SetComponent(0, 4 * i + j, r.transform(i, j));
  fd->AddArray(t);
  using ligament::vtk::addField;
  addField(fd, "RMSDistance", r.rmsDistance);
  addField(fd, "RMSDistanceAll", r.rmsDistanceAll);
  addField(fd, "Iterations", static_cast<double>(r.iterations));
  addField(fd, "Converged", r.converged ? 1.0 : 0.0);
  addField(fd, "Scale", r.scale);
  addField(fd, "Mirrored", r.mirrored ? 1.0 : 0.0);
  addField(fd, "FlipCandidate", static_cast<double>(r.candidate));
  addField(fd, "Initialisation", r.initialisation);
  if (!opt.movingLandmarks.empty())
  {
    addField(fd, "LandmarkRMSDistance", r.landmarkRms);
    addField(fd, "FinalLandmarkRMSDistance", r.finalLandmarkRms);
  }
  this->UpdateProgress(1.0);
  return 1;
}
