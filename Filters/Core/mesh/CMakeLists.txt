# Bone surfaces: checks, main axis, preparation, side (mirror decision), refinement, rigid
# alignment, similarity.
ligament_core_library(LigamentMesh
  SOURCES
    BoneAnatomy.cxx
    BoneAxis.cxx
    BonePreparation.cxx
    BoneRefinement.cxx
    BoneRepair.cxx
    BoneSide.cxx
    MeshChecks.cxx
    RigidAlignment.cxx
    RigidLandmarks.cxx
    Similarity.cxx
  DEPENDS LigamentCommon)
