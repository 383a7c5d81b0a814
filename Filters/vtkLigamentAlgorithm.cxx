#include "vtkLigamentAlgorithm.h"

#include "MeshConversion.h"

#include <vtkInformation.h>

void vtkLigamentPrintedProperties::Print(ostream& os, vtkIndent indent) const
{
  for (const auto& e : this->Entries)
  {
    os << indent << e.first << ": ";
    e.second(os);
    os << "\n";
  }
}

vtkLigamentAlgorithm::vtkLigamentAlgorithm() = default;
vtkLigamentAlgorithm::~vtkLigamentAlgorithm() = default;

void vtkLigamentAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ErrorText: " << this->ErrorText << "\n";
  os << indent << "WarningText: " << this->WarningText << "\n";
  this->PrintedProperties.Print(os, indent);
}

int vtkLigamentAlgorithm::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::runGuarded(this, this->ErrorText, this->WarningText, [&]() {
    if (!this->ComputesEveryPiece(outputVector) && ligament::vtk::isSecondaryPiece(outputVector))
    {
      return 1; // not data parallel: piece 0 computes the whole result
    }
    return this->RequestLigamentData(request, inputVector, outputVector);
  });
}

void vtkLigamentAlgorithm::SetPortTypes(
  const std::vector<std::string>& inputs, const std::vector<std::string>& outputs)
{
  this->InputTypes = inputs;
  this->OutputTypes = outputs;
  this->SetNumberOfInputPorts(static_cast<int>(inputs.size()));
  this->SetNumberOfOutputPorts(static_cast<int>(outputs.size()));
}

int vtkLigamentAlgorithm::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port < 0 || port >= static_cast<int>(this->InputTypes.size()))
  {
    return 0;
  }
  std::string type = this->InputTypes[static_cast<std::size_t>(port)];
  if (!type.empty() && type.back() == '?')
  {
    type.pop_back();
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), type.c_str());
  return 1;
}

int vtkLigamentAlgorithm::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port < 0 || port >= static_cast<int>(this->OutputTypes.size()))
  {
    return 0;
  }
  info->Set(vtkDataObject::DATA_TYPE_NAME(), this->OutputTypes[static_cast<std::size_t>(port)].c_str());
  return 1;
}

bool vtkLigamentAlgorithm::ComputesEveryPiece(vtkInformationVector*)
{
  return false;
}

int vtkLigamentAlgorithm::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return ligament::vtk::requestWholeInputs(this, inputVector, outputVector);
}

std::function<void(double)> vtkLigamentAlgorithm::Progress(double from, double to)
{
  return ligament::vtk::progressOf(this, from, to);
}

void vtkLigamentAlgorithm::Warn(const std::string& message)
{
  ligament::vtk::appendLine(this->WarningText, message);
  vtkWarningMacro(<< message);
}
