# Statistical shape models: Gaussian-process kernels and models, fitting (LBFGS++), building
# (Spectra), shape alignment and landmark transfer.
ligament_core_library(LigamentShapeModel
  SOURCES
    GaussianProcess.cxx
    LandmarkTransfer.cxx
    ShapeAlignment.cxx
    ShapeModelBuilder.cxx
    ShapeModelFitting.cxx
  DEPENDS LigamentMesh)
target_include_directories(LigamentShapeModel PRIVATE "${LBFGSPP_INCLUDE_DIR}")
target_link_libraries(LigamentShapeModel PRIVATE Spectra::Spectra)
