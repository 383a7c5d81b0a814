// ligament::ProcessGroup over ParaView's/VTK's vtkMultiProcessController (the MPI ranks of
// `pvbatch --symmetric` or of a parallel pvserver), for filters whose work the ranks share
// (BuildShapeModel's per-shape registrations).
#pragma once

#include "ProcessGroup.h"

#include <memory>

class vtkInformationVector;
class vtkMultiProcessController;

namespace ligament
{
namespace vtk
{

class ControllerProcessGroup : public ProcessGroup
{
public:
  explicit ControllerProcessGroup(vtkMultiProcessController* controller);
  int rank() const override;
  int size() const override;
  void broadcast(std::vector<double>& data, int root) override;
  void broadcast(std::string& text, int root) override;

private:
  vtkMultiProcessController* controller_;
};

/// The group of all ranks when every rank of the global controller executes this request
/// for its own piece (piece == rank, pieces == ranks: the symmetric batch or a parallel
/// server); null otherwise (one process, or a rank working alone with piece 0 of 1).
std::unique_ptr<ControllerProcessGroup> cooperatingRanks(vtkInformationVector* outputVector);

/// Every input of `self` requested whole (piece 0 of 1) on every rank.
int requestWholeInputsOnEveryRank(vtkInformationVector** inputVector, int ports);

} // namespace vtk
} // namespace ligament
