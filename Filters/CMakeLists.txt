# The VTK layer: thin vtkAlgorithm subclasses over the plain C++ core (Filters/Core).
# Every vtk*.h here is a wrapped class; other sources are private helpers.
file(GLOB ligament_vtk_headers CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
  "${CMAKE_CURRENT_SOURCE_DIR}/vtk*.h")
list(SORT ligament_vtk_headers)
set(ligament_classes)
foreach(h IN LISTS ligament_vtk_headers)
  get_filename_component(c "${h}" NAME_WE)
  list(APPEND ligament_classes "${c}")
endforeach()

vtk_module_add_module(LigamentModeling::Filters
  FORCE_STATIC
  CLASSES ${ligament_classes}
  SOURCES MeshConversion.cxx ControllerProcessGroup.cxx
  PRIVATE_HEADERS MeshConversion.h ControllerProcessGroup.h)
vtk_module_link(LigamentModeling::Filters PRIVATE LigamentCore)
# Each filter holds its core options struct (vtkRigidAlign: ligament::RigidAlignmentOptions
# Options): the core's headers and Eigen are on the public include path (headers only; the
# core's compile and sanitizer options stay private).
vtk_module_link(LigamentModeling::Filters PUBLIC $<BUILD_INTERFACE:Eigen3::Eigen>)
vtk_module_include(LigamentModeling::Filters PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core/common>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core/mesh>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core/ligament>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core/shapemodel>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core/io>)
# vtkIOMLigaments finds the shipped definition in the source tree (or installed beside the plugin).
vtk_module_definitions(LigamentModeling::Filters PRIVATE
  LIGAMENT_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
install(FILES "${PROJECT_SOURCE_DIR}/Data/iom_definition.json"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/LigamentModeling")
