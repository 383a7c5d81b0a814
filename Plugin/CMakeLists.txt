file(GLOB ligament_proxy_xmls CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/../ServerManager/*.xml")
list(SORT ligament_proxy_xmls)

paraview_add_plugin(LigamentModeling
  VERSION "${PROJECT_VERSION}"
  MODULES LigamentModeling::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML ${ligament_proxy_xmls})
