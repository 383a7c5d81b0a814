#include "vtkFEBioWriter.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkFEBioWriter);
