# What every domain uses: mesh types and errors (Mesh.h), the thread helper (Parallel.h),
# spatial search, process groups, atomic file writes, text and JSON helpers.
ligament_core_library(LigamentCommon
  SOURCES
    AtomicFile.cxx
    SpatialSearch.cxx)
target_link_libraries(LigamentCommon PRIVATE nanoflann::nanoflann)
