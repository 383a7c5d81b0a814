#include "vtkLigamentReader.h"

#include "MeshConversion.h"

vtkLigamentReader::vtkLigamentReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkLigamentReader::~vtkLigamentReader()
{
  this->SetFileName(nullptr);
}

void vtkLigamentReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}

std::string vtkLigamentReader::RequireFileName(const std::string& what, const std::string& choice) const
{
  if (!this->FileName || !*this->FileName)
  {
    throw ligament::InputError(what + ": no FileName set; choose " + choice);
  }
  return this->FileName;
}
