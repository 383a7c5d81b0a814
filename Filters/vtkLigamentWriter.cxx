#include "vtkLigamentWriter.h"

#include "MeshConversion.h"

#include <vtkErrorCode.h>
#include <vtkInformation.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkLigamentWriter::vtkLigamentWriter() = default;

vtkLigamentWriter::~vtkLigamentWriter()
{
  this->SetFileName(nullptr);
}

void vtkLigamentWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "ErrorText: " << this->ErrorText << "\n";
  os << indent << "WarningText: " << this->WarningText << "\n";
  this->PrintedProperties.Print(os, indent);
}

void vtkLigamentWriter::WriteData()
{
  vtkInformation* inInfo = this->GetInputInformation();
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
    inInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    return; // under MPI only piece 0 writes
  }
  const int ok = ligament::vtk::runGuarded(this, this->ErrorText, this->WarningText, [&]() {
    this->WriteLigamentData();
    return 1;
  });
  if (!ok)
  {
    this->SetErrorCode(vtkErrorCode::UserError);
  }
}

std::string vtkLigamentWriter::RequireFileName(const std::string& what) const
{
  if (!this->FileName || !*this->FileName)
  {
    throw ligament::InputError(what + ": no FileName set; give the file to write");
  }
  return this->FileName;
}

void vtkLigamentWriter::Warn(const std::string& message)
{
  ligament::vtk::appendLine(this->WarningText, message);
  vtkWarningMacro(<< message);
}
