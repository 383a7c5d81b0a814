#include "vtkShapeModelAlgorithm.h"

#include "ShapeModelBuilder.h"

vtkShapeModelAlgorithm::vtkShapeModelAlgorithm()
{
  this->NumberOfThreads = this->Options.threads;
}

void vtkShapeModelAlgorithm::AddRegularisationWeight(double w)
{
  this->Options.fitting.regularisation.push_back(w);
  this->Modified();
}

void vtkShapeModelAlgorithm::RemoveAllRegularisationWeights()
{
  this->Options.fitting.regularisation.clear();
  this->Modified();
}

void vtkShapeModelAlgorithm::AddIterationCount(int n)
{
  this->Options.fitting.iterations.push_back(n);
  this->Modified();
}

void vtkShapeModelAlgorithm::RemoveAllIterationCounts()
{
  this->Options.fitting.iterations.clear();
  this->Modified();
}
