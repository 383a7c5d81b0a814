#include "vtkShapeModelAlgorithm.h"

#include "ShapeModelBuilder.h"

vtkShapeModelAlgorithm::vtkShapeModelAlgorithm()
{
  const ligament::ModelBuildingOptions d;
  this->LandmarkScale = d.kernel.landmarkScale;
  this->LandmarkSigma = d.kernel.landmarkSigma;
  this->BoneScale = d.kernel.boneScale;
  this->BoneSigma = d.kernel.boneSigma;
  this->Rank = d.lowRank.rank;
  this->LowRankMethod = static_cast<int>(d.lowRank.method);
  this->CoefficientBound = d.fitting.coefficientBound;
  this->LandmarkWeight = d.fitting.landmarkWeight;
  this->AlignRigidly = d.alignRigidly ? 1 : 0;
  this->RegularisationWeights = d.fitting.regularisation;
  this->IterationCounts = d.fitting.iterations;
  this->ReferenceIndex = d.referenceIndex;
  this->NoiseVariance = d.noiseVariance;
  this->NumberOfModes = d.maxModes;
  this->SurfaceAlignment = d.surfaceAlignment ? 1 : 0;
  this->AlignmentLandmarkWeight = d.alignmentLandmarkWeight;
  this->NumberOfThreads = d.threads;
}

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
