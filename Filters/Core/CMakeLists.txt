# LigamentCore: the method's algorithms in plain C++ (Eigen, CGAL, TetGen, nanoflann,
# nlohmann-json, expat), one small static library per domain folder:
#
#   common/     LigamentCommon      mesh types and errors, threads, spatial search, files, text
#   mesh/       LigamentMesh        surface checks, bone axis, preparation, refinement,
#                                   rigid alignment, similarity                 (common)
#   ligament/   LigamentLigament    definition, landmark placement, facing crest, sheet,
#                                   extrusion, tetrahedralisation, fibres, FE export (mesh)
#   shapemodel/ LigamentShapeModel  Gaussian-process models, fitting, building, alignment,
#                                   landmark transfer                           (mesh)
#   io/         LigamentIO          Statismo shape-model files, landmark files  (shapemodel)
#
# Each folder is on the PUBLIC include path of its library, so every header stays includable
# by its bare name (#include "RigidAlignment.h"). LigamentCore is the umbrella (INTERFACE)
# target the plugin (Filters/), the tests and the fuzz targets link.
# No VTK here: the vtkAlgorithm layer in Filters/ converts and calls in.

# The settings every domain library gets, exactly as the one LigamentCore library had them.
function(ligament_core_library name)
  cmake_parse_arguments(arg "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(${name} STATIC ${arg_SOURCES})
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PUBLIC Eigen3::Eigen ${arg_DEPENDS} PRIVATE CGAL::CGAL)
  # CGAL in release with CGAL_NDEBUG: CGAL's debug preconditions abort on real bone meshes
  # (../shared/reference/platform-notes.md, beside the repository); errors are caught at the
  # filter boundary.
  target_compile_definitions(${name} PRIVATE CGAL_NDEBUG)
  # AddressSanitizer + UndefinedBehaviorSanitizer (docs/Robustness.md): on every core library
  # and, through PUBLIC, on everything linking it (LigamentCoreTests, the fuzz targets). Any
  # UBSan report is fatal (-fno-sanitize-recover), as ASan's are; line tables for readable
  # reports; -O1 (after the build type's -O3, so it wins), as the sanitizers' documentation
  # advises: it keeps the reports exact and the instrumented CGAL/Eigen/Spectra code several
  # times faster to compile than -O3.
  if(LIGAMENT_ENABLE_SANITIZERS)
    target_compile_options(${name} PUBLIC -O1 -fsanitize=address,undefined
      -fno-sanitize-recover=all -fno-omit-frame-pointer
      $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
    target_link_options(${name} PUBLIC -fsanitize=address,undefined)
  endif()
  # libFuzzer's coverage instrumentation of the parsers under test (the fuzz targets link
  # -fsanitize=fuzzer; LigamentCoreTests runs the same instrumented library without it, the
  # sanitizer runtime provides the coverage callbacks).
  if(LIGAMENT_ENABLE_FUZZING)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# HDF5 (Statismo shape-model files, io/): exactly the library Debian's ParaView/VTK link, the
# openmpi build (libhdf5_openmpi.so.103), through its pkg-config file. Not find_package(HDF5):
# ParaView's CMake config already ran FindHDF5, which on Debian picks the serial build (h5cc).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIGAMENT_HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-openmpi)
# Shape models (shapemodel/: GaussianProcess, ShapeModelFitting, ShapeModelBuilder): Spectra
# (Debian libspectra-dev) for large eigen-problems; LBFGS++ (liblbfgspp-dev) is header-only in
# /usr/include.
find_package(spectra REQUIRED)
find_path(LBFGSPP_INCLUDE_DIR LBFGSB.h REQUIRED)
# JSON (common/JsonText.h: landmark files, Statismo's landmark JSON, ligament definitions):
# nlohmann-json (Debian nlohmann-json3-dev, header-only); XML landmark files (io/LandmarkIO):
# expat (libexpat1-dev, as ParaView).
find_package(nlohmann_json 3.11 REQUIRED)
find_package(EXPAT REQUIRED)

add_subdirectory(common)
add_subdirectory(mesh)
add_subdirectory(ligament)
add_subdirectory(shapemodel)
add_subdirectory(io)

add_library(LigamentCore INTERFACE)
target_link_libraries(LigamentCore INTERFACE
  LigamentCommon LigamentMesh LigamentLigament LigamentShapeModel LigamentIO)
