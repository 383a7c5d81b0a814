# LigamentCore: the method's algorithms in plain C++ (Eigen, CGAL, TetGen, nanoflann,
# nlohmann-json, expat).
# No VTK here: the vtkAlgorithm layer in Filters/ converts and calls in.
# HDF5 (Statismo shape-model files): exactly the library Debian's ParaView/VTK link, the
# openmpi build (libhdf5_openmpi.so.103), through its pkg-config file. Not find_package(HDF5):
# ParaView's CMake config already ran FindHDF5, which on Debian picks the serial build (h5cc).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIGAMENT_HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-openmpi)

file(GLOB ligament_core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cxx")
list(SORT ligament_core_sources)
add_library(LigamentCore STATIC ${ligament_core_sources})
target_include_directories(LigamentCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(LigamentCore
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL nanoflann::nanoflann TetGen::TetGen PkgConfig::LIGAMENT_HDF5)
# CGAL in release with CGAL_NDEBUG: CGAL's debug preconditions abort on real bone meshes
# (see ../shared/reference/platform-notes.md); errors are caught at the filter boundary.
target_compile_definitions(LigamentCore PRIVATE CGAL_NDEBUG)
# AddressSanitizer + UndefinedBehaviorSanitizer (docs/Robustness.md): on LigamentCore and,
# through PUBLIC, on everything linking it (LigamentCoreTests, the fuzz targets). Any UBSan
# report is fatal (-fno-sanitize-recover), as ASan's are; line tables for readable reports;
# -O1 (after the build type's -O3, so it wins), as the sanitizers' documentation advises: it
# keeps the reports exact and the instrumented CGAL/Eigen/Spectra code several times faster
# to compile than -O3.
if(LIGAMENT_ENABLE_SANITIZERS)
  target_compile_options(LigamentCore PUBLIC -O1 -fsanitize=address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer
    $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  target_link_options(LigamentCore PUBLIC -fsanitize=address,undefined)
endif()
# libFuzzer's coverage instrumentation of the parsers under test (the fuzz targets link
# -fsanitize=fuzzer; LigamentCoreTests runs the same instrumented library without it, the
# sanitizer runtime provides the coverage callbacks).
if(LIGAMENT_ENABLE_FUZZING)
  target_compile_options(LigamentCore PRIVATE -fsanitize=fuzzer-no-link)
endif()
# Shape models (GaussianProcess, ShapeModelFitting, ShapeModelBuilder): Spectra (Debian
# libspectra-dev) for large eigen-problems; LBFGS++ (liblbfgspp-dev) is header-only in /usr/include.
find_package(spectra REQUIRED)
find_path(LBFGSPP_INCLUDE_DIR LBFGSB.h REQUIRED)
target_include_directories(LigamentCore PRIVATE "${LBFGSPP_INCLUDE_DIR}")
target_link_libraries(LigamentCore PRIVATE Spectra::Spectra)
# Landmark files (LandmarkIO, StatismoIO's landmark JSON): nlohmann-json (Debian
# nlohmann-json3-dev, header-only) for JSON and expat (libexpat1-dev, as ParaView) for XML.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(EXPAT REQUIRED)
target_link_libraries(LigamentCore PRIVATE nlohmann_json::nlohmann_json EXPAT::EXPAT)
