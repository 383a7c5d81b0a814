/**
 * @class vtkCheckBone
 * @brief Checks that a surface is a usable bone in millimetres and passes it through with
 * its size.
 *
 * The checks every filter applies to its bones (ligament::requireBoneSurface, Filters/Core/
 * mesh/MeshChecks.h): triangles present, finite coordinates, coordinates within
 * kMaxCoordinateMM of the origin, not only degenerate triangles, and a largest extent within
 * kMinBoneExtentMM..kMaxBoneExtentMM (with the metre / centimetre / micrometre advice). A bone
 * that fails is an error naming BoneName; the Python tools run this before any work. Output:
 * the input surface unchanged, with field data MaxExtent (largest side of the bounding box,
 * mm) and MainAxisLength (extent along the area-weighted principal axis, mm:
 * ligament::boneMainAxis, Filters/Core/mesh/BoneAxis.h).
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include "vtkLigamentAlgorithm.h"

#include <string>

class LIGAMENTMODELINGFILTERS_EXPORT vtkCheckBone : public vtkLigamentAlgorithm
{
public:
  static vtkCheckBone* New();
  vtkTypeMacro(vtkCheckBone, vtkLigamentAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The bone's name in the messages (default "Bone"), e.g. "BoneA (radius) bone.vtp".
  vtkSetStdStringFromCharMacro(BoneName);
  vtkGetCharFromStdStringMacro(BoneName);

protected:
  vtkCheckBone();
  ~vtkCheckBone() override = default;
  int RequestLigamentData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string BoneName = "Bone";

private:
  vtkCheckBone(const vtkCheckBone&) = delete;
  void operator=(const vtkCheckBone&) = delete;
};
