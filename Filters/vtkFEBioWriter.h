/**
 * @class vtkFEBioWriter
 * @brief Writes a tetrahedral ligament mesh as an FEBio model (febio_spec 4.0 Mesh: nodes, tet4 elements, bone-contact NodeSets, tri3 outer Surface).
 *
 * See vtkLigamentFEWriter for the input, the node sets and the names; the format is
 * described in docs/FEExport.md. Extension .feb.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"
#include "vtkLigamentFEWriter.h"

class LIGAMENTMODELINGFILTERS_EXPORT vtkFEBioWriter : public vtkLigamentFEWriter
{
public:
  static vtkFEBioWriter* New();
  vtkTypeMacro(vtkFEBioWriter, vtkLigamentFEWriter);

protected:
  vtkFEBioWriter() = default;
  ~vtkFEBioWriter() override = default;
  int Format() const override { return 0; }

private:
  vtkFEBioWriter(const vtkFEBioWriter&) = delete;
  void operator=(const vtkFEBioWriter&) = delete;
};
