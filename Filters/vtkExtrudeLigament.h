/**
 * @class vtkExtrudeLigament
 * @brief Closes a ligament sheet into a watertight solid of a given thickness (mm).
 *
 * Input port 0: an open, consistently oriented triangle sheet (typically vtkLigamentSheet's
 * output 0). Optional ports 1 BoneA and 2 BoneB: the bones (vtkLigamentSheet's outputs 1 and
 * 2, so that the sheet's BoneVertexId refer to them); with them the solid conforms to the
 * bones: at the bone-contact vertices the top layer is laid onto the bone (the insertion
 * footprint, inserted into the bones as vertices), and no solid vertex lies inside a bone.
 * Output 0: a closed, manifold, outward-oriented triangle surface made of the sheet (bottom),
 * its offset along the vertex normals by Thickness (top) and side walls. All point arrays of
 * the sheet (BoneContact, BoneVertexId, ...) are copied to both layers (BoneVertexId of the
 * footprint vertices: their new bone vertex); a point array `Layer` (0 bottom, 1 top) is
 * added, and field data Thickness, Volume, SheetArea, MovedOntoBone. Outputs 1 and 2: the
 * bones with the footprint vertices (point array LigamentContact), or as given.
 * The algorithm is ligament::extrudeSheet (Filters/Core/ligament/Extrusion.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#ifndef __VTK_WRAP__
#include "Extrusion.h"
#endif

class LIGAMENTMODELINGFILTERS_EXPORT vtkExtrudeLigament : public vtkLigamentAlgorithm
{
public:
  static vtkExtrudeLigament* New();
  vtkTypeMacro(vtkExtrudeLigament, vtkLigamentAlgorithm);

  /// Ligament thickness in mm (default 1.3, Noda et al. 2009 for the IOM central band).
  vtkLigamentOptionMacro(Thickness, double, Options.thickness);

  /// Off (default): the sheet is the bottom face, so bone-contact nodes stay on bone vertices.
  /// On: the sheet is the mid-surface.
  vtkLigamentOptionBooleanMacro(Centered, Options.centered);

protected:
  vtkExtrudeLigament();
  ~vtkExtrudeLigament() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

#ifndef __VTK_WRAP__
  /// The properties (defaults: the core's).
  ligament::ExtrusionOptions Options;
#endif

private:
  vtkExtrudeLigament(const vtkExtrudeLigament&) = delete;
  void operator=(const vtkExtrudeLigament&) = delete;
};
