// Cooperating processes (MPI ranks) for work that can be shared: an interface the core uses
// without depending on MPI. The VTK layer implements it with ParaView's
// vtkMultiProcessController (Filters/ControllerProcessGroup.h); a null group means "all work
// in this process". Every member must be called by all processes of the group in the same
// order (collective calls).
#pragma once

#include <string>
#include <vector>

namespace ligament
{

class ProcessGroup
{
public:
  virtual ~ProcessGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// `data` of process `root` to every process (resized on the others).
  virtual void broadcast(std::vector<double>& data, int root) = 0;
  virtual void broadcast(std::string& text, int root) = 0;
};

} // namespace ligament
