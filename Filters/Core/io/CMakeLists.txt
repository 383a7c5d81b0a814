# Files: Statismo shape-model files (HDF5) and the landmark formats (JSON, XML, CSV, PP).
ligament_core_library(LigamentIO
  SOURCES
    LandmarkIO.cxx
    StatismoIO.cxx
    StatismoReader.cxx
    StatismoWriter.cxx
  DEPENDS LigamentShapeModel)
target_link_libraries(LigamentIO PRIVATE PkgConfig::LIGAMENT_HDF5
  nlohmann_json::nlohmann_json EXPAT::EXPAT)
