# Bone surfaces: checks, main axis, preparation, refinement, rigid alignment, similarity.
ligament_core_library(LigamentMesh
  SOURCES
    BoneAxis.cxx
    BonePreparation.cxx
    BoneRefinement.cxx
    MeshChecks.cxx
    RigidAlignment.cxx
    Similarity.cxx
  DEPENDS LigamentCommon)
