#include "ControllerProcessGroup.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkStreamingDemandDrivenPipeline.h>

namespace ligament
{
namespace vtk
{

ControllerProcessGroup::ControllerProcessGroup(vtkMultiProcessController* controller)
  : controller_(controller)
{
}

int ControllerProcessGroup::rank() const
{
  return controller_->GetLocalProcessId();
}

int ControllerProcessGroup::size() const
{
  return controller_->GetNumberOfProcesses();
}

void ControllerProcessGroup::broadcast(std::vector<double>& data, int root)
{
  vtkIdType n = static_cast<vtkIdType>(data.size());
  controller_->Broadcast(&n, 1, root);
  data.resize(static_cast<std::size_t>(n));
  if (n > 0)
    controller_->Broadcast(data.data(), n, root);
}

void ControllerProcessGroup::broadcast(std::string& text, int root)
{
  vtkIdType n = static_cast<vtkIdType>(text.size());
  controller_->Broadcast(&n, 1, root);
  text.resize(static_cast<std::size_t>(n));
  if (n > 0)
    controller_->Broadcast(&text[0], n, root);
}

std::unique_ptr<ControllerProcessGroup> cooperatingRanks(vtkInformationVector* outputVector)
{
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  vtkInformation* out = outputVector->GetInformationObject(0);
  if (!c || c->GetNumberOfProcesses() < 2 || !out ||
    !out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) ||
    !out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()))
  {
    return nullptr;
  }
  const int piece = out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  const int pieces = out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  if (pieces != c->GetNumberOfProcesses() || piece != c->GetLocalProcessId())
    return nullptr;
  return std::make_unique<ControllerProcessGroup>(c);
}

int requestWholeInputsOnEveryRank(vtkInformationVector** inputVector, int ports)
{
  for (int port = 0; port < ports; ++port)
  {
    for (int i = 0; i < inputVector[port]->GetNumberOfInformationObjects(); ++i)
    {
      vtkInformation* in = inputVector[port]->GetInformationObject(i);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
  return 1;
}

} // namespace vtk
} // namespace ligament
