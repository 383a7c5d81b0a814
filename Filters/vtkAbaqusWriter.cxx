#include "vtkAbaqusWriter.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkAbaqusWriter);
