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
#include <vtkPolyData.h>
#include <vtkReverseSense.h>
#include <vtkTransform.h>
#include <vtkTransformFilter.h>

vtkStandardNewMacro(vtkRigidAlign);

vtkRigidAlign::vtkRigidAlign()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

void vtkRigidAlign::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mirror: " << this->Mirror << "\n";
  os << indent << "AllowScaling: " << this->AllowScaling << "\n";
  os << indent << "UsePrincipalAxes: " << this->UsePrincipalAxes << "\n";
  os << indent << "MaximumIterations: " << this->MaximumIterations << "\n";
  os << indent << "TrimFraction: " << this->TrimFraction << "\n";
  os << indent << "Tolerance: " << this->Tolerance << " mm\n";
  os << indent << "ExactClosestPoints: " << this->ExactClosestPoints << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}

int vtkRigidAlign::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0 || port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  return 0;
}

int vtkRigidAlign::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

int vtkRigidAlign::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::guarded(this, [&]() {
    if (ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    vtkPolyData* moving = vtkPolyData::GetData(inputVector[0], 0);
    vtkPolyData* fixed = vtkPolyData::GetData(inputVector[1], 0);
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    if (!fixed)
    {
      throw ligament::InputError("RigidAlign input Fixed is missing: connect the surface to "
                                 "align to (the target) to the Fixed input");
    }
    if (this->Mirror < MIRROR_OFF || this->Mirror > MIRROR_AUTO)
    {
      throw ligament::InputError("RigidAlign: Mirror is " + std::to_string(this->Mirror) +
        "; use 0 (off), 1 (mirror Moving first, left <-> right) or 2 (automatic)");
    }
    const ligament::TriMesh m = ligament::vtk::toTriMesh(moving, "RigidAlign input Moving");
    const ligament::TriMesh f = ligament::vtk::toTriMesh(fixed, "RigidAlign input Fixed");
    this->UpdateProgress(0.05);

    ligament::RigidAlignmentOptions opt;
    opt.mirror = static_cast<ligament::MirrorMode>(this->Mirror);
    opt.allowScaling = this->AllowScaling;
    opt.usePrincipalAxes = this->UsePrincipalAxes;
    opt.maxIterations = this->MaximumIterations;
    opt.trimFraction = this->TrimFraction;
    opt.tolerance = this->Tolerance;
    opt.exactClosestPoints = this->ExactClosestPoints;
    opt.threads = this->NumberOfThreads;
    opt.progress = ligament::vtk::progressOf(this, 0.05, 0.95);
    const ligament::RigidAlignmentResult r = ligament::alignRigid(m, f, opt);
    for (const auto& w : r.warnings)
    {
      vtkWarningMacro(<< w);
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
    fd->ShallowCopy(moving->GetFieldData());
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
    this->UpdateProgress(1.0);
    return 1;
  });
}
