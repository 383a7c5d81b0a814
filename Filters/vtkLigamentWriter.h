/**
 * @class vtkLigamentWriter
 * @brief Common base of the LigamentModeling writers (vtkLandmarkWriter,
 * vtkShapeModelWriter, vtkLigamentFEWriter): the writers' share of vtkLigamentAlgorithm.
 *
 * FileName; WriteData writes on piece 0 only (the other MPI ranks would clobber the file),
 * resets ErrorText / WarningText and runs WriteLigamentData guarded: an exception becomes a
 * VTK error, ErrorText and vtkErrorCode::UserError, never a crash. Warn() as in
 * vtkLigamentAlgorithm.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h" // vtkLigamentOptionMacro

#include <vtkWriter.h>

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentWriter : public vtkWriter
{
public:
  vtkTypeMacro(vtkLigamentWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// The message of the last failed Write, "" after a success.
  vtkGetCharFromStdStringMacro(ErrorText);
  /// The warnings of the last Write, one a line, "" if none.
  vtkGetCharFromStdStringMacro(WarningText);

protected:
  vtkLigamentWriter();
  ~vtkLigamentWriter() override;

  void WriteData() final;
  /// The writing, on piece 0 only; throw ligament::InputError on bad input.
  virtual void WriteLigamentData() = 0;
  /// FileName, or an InputError naming `what` when it is not set.
  std::string RequireFileName(const std::string& what) const;
  void Warn(const std::string& message);

  char* FileName = nullptr;
  std::string ErrorText;
  std::string WarningText;
#ifndef __VTK_WRAP__
  vtkLigamentPrintedProperties PrintedProperties;
#endif

private:
  vtkLigamentWriter(const vtkLigamentWriter&) = delete;
  void operator=(const vtkLigamentWriter&) = delete;
};
