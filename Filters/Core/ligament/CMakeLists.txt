# The ligament model: definition, landmark placement on the facing crest, sheet, extrusion,
# tetrahedralisation (TetGen), fibre field and FE export.
ligament_core_library(LigamentLigament
  SOURCES
    Extrusion.cxx
    FEExport.cxx
    FacingCrest.cxx
    FiberField.cxx
    LandmarkPlacement.cxx
    LigamentDefinition.cxx
    LigamentDefinitionDetails.cxx
    LigamentSheet.cxx
    Tetrahedralize.cxx
  DEPENDS LigamentMesh)
target_link_libraries(LigamentLigament PRIVATE TetGen::TetGen nlohmann_json::nlohmann_json)
