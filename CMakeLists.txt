cmake_minimum_required(VERSION 3.16)
project(LigamentModeling VERSION 0.1.0 LANGUAGES C CXX)

# LigamentModeling: a ParaView 5.11 plugin that builds patient-specific ligament
# models from bone surface meshes. Units are millimetres throughout.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CTest)

option(LIGAMENT_ENABLE_SANITIZERS "Build the core library and C++ tests with ASan/UBSan" OFF)
option(LIGAMENT_ENABLE_FUZZING
  "Build the libFuzzer targets (Testing/Fuzz; needs clang; implies LIGAMENT_ENABLE_SANITIZERS and LIGAMENT_CORE_ONLY)" OFF)
option(LIGAMENT_CORE_ONLY
  "Build only LigamentCore and its C++ tests (and fuzz targets), without ParaView and the plugin" OFF)
if(LIGAMENT_ENABLE_FUZZING)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIGAMENT_ENABLE_FUZZING needs clang (libFuzzer): configure with "
      "CC=clang CXX=clang++ (Debian clang-14, libclang-rt-14-dev)")
  endif()
  set(LIGAMENT_ENABLE_SANITIZERS ON CACHE BOOL "" FORCE)
  set(LIGAMENT_CORE_ONLY ON CACHE BOOL "" FORCE)
endif()

if(NOT LIGAMENT_CORE_ONLY)
  find_package(ParaView 5.11 REQUIRED)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(nanoflann REQUIRED)

# TetGen 1.5 as a library (Debian libtet1.5-dev ships tetgen.h and libtet.so, no CMake config).
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
add_library(TetGen::TetGen UNKNOWN IMPORTED)
set_target_properties(TetGen::TetGen PROPERTIES
  IMPORTED_LOCATION "${TETGEN_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${TETGEN_INCLUDE_DIR}"
  INTERFACE_COMPILE_DEFINITIONS "TETLIBRARY")

# The algorithms: plain C++ (Eigen, CGAL, TetGen, nanoflann), no VTK.
add_subdirectory(Filters/Core)

# The ParaView plugin (VTK module in Filters/, proxies in ServerManager/): a shared
# library that LoadPlugin takes in the GUI, pvpython and pvbatch.
if(NOT LIGAMENT_CORE_ONLY)
  set(BUILD_SHARED_LIBS ON)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS ligament_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
    PLUGINS ${ligament_plugins}
    AUTOLOAD ${ligament_plugins})

  # Where the built plugin library lives, for tests and the command-line tools.
  set(LIGAMENT_PLUGIN_PATH
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so")
endif()

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
