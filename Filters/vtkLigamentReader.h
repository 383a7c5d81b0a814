/**
 * @class vtkLigamentReader
 * @brief Common base of the LigamentModeling readers (vtkLandmarkReader, vtkShapeModelReader,
 * vtkLigamentDefinitionReader): vtkLigamentAlgorithm with no input and a FileName.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentReader : public vtkLigamentAlgorithm
{
public:
  vtkTypeMacro(vtkLigamentReader, vtkLigamentAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

protected:
  vtkLigamentReader();
  ~vtkLigamentReader() override;
  /// FileName, or an InputError "<what>: no FileName set; choose <choice>".
  std::string RequireFileName(const std::string& what, const std::string& choice) const;

  char* FileName = nullptr;

private:
  vtkLigamentReader(const vtkLigamentReader&) = delete;
  void operator=(const vtkLigamentReader&) = delete;
};
