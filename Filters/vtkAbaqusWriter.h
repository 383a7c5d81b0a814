/**
 * @class vtkAbaqusWriter
 * @brief Writes a tetrahedral ligament mesh as an Abaqus input file (*NODE, C3D4 *ELEMENT, bone-contact *NSET, element-based outer *SURFACE).
 *
 * See vtkLigamentFEWriter for the input, the node sets and the names; the format is
 * described in docs/FEExport.md. Extension .inp.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"
#include "vtkLigamentFEWriter.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkAbaqusWriter : public vtkLigamentFEWriter
{
public:
  static vtkAbaqusWriter* New();
  vtkTypeMacro(vtkAbaqusWriter, vtkLigamentFEWriter);

protected:
  vtkAbaqusWriter() = default;
  ~vtkAbaqusWriter() override = default;
  int Format() const override { return 1; }

private:
  vtkAbaqusWriter(const vtkAbaqusWriter&) = delete;
  void operator=(const vtkAbaqusWriter&) = delete;
};
