#include "vtkShapeModelAlgorithm.h"

#include "MeshConversion.h"

void vtkShapeModelAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LandmarkScale: " << this->LandmarkScale << "\n";
  os << indent << "LandmarkSigma: " << this->LandmarkSigma << "\n";
  os << indent << "BoneScale: " << this->BoneScale << "\n";
  os << indent << "BoneSigma: " << this->BoneSigma << "\n";
  os << indent << "Rank: " << this->Rank << "\n";
  os << indent << "LowRankMethod: " << this->LowRankMethod << "\n";
  os << indent << "CoefficientBound: " << this->CoefficientBound << "\n";
  os << indent << "LandmarkWeight: " << this->LandmarkWeight << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "AlignRigidly: " << this->AlignRigidly << "\n";
  os << indent << "ReferenceIndex: " << this->ReferenceIndex << "\n";
  os << indent << "NoiseVariance: " << this->NoiseVariance << "\n";
  os << indent << "NumberOfModes: " << this->NumberOfModes << "\n";
  os << indent << "SurfaceAlignment: " << this->SurfaceAlignment << "\n";
  os << indent << "AlignmentLandmarkWeight: " << this->AlignmentLandmarkWeight << "\n";
}

void vtkShapeModelAlgorithm::AddRegularisationWeight(double w)
{
  this->RegularisationWeights.push_back(w);
  this->Modified();
}

void vtkShapeModelAlgorithm::RemoveAllRegularisationWeights()
{
  this->RegularisationWeights.clear();
  this->Modified();
}

void vtkShapeModelAlgorithm::AddIterationCount(int n)
{
  this->IterationCounts.push_back(n);
  this->Modified();
}

void vtkShapeModelAlgorithm::RemoveAllIterationCounts()
{
  this->IterationCounts.clear();
  this->Modified();
}

int vtkShapeModelAlgorithm::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}
