# What every domain uses: mesh types and errors (Mesh.h), the thread helper (Parallel.h),
# spatial search, process groups, text and JSON helpers.
ligament_core_library(LigamentCommon
  SOURCES
    SpatialSearch.cxx)
target_link_libraries(LigamentCommon PRIVATE nanoflann::nanoflann)
