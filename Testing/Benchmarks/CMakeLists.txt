# benchmarks are added here

# MeshSimilarity vs vtkHausdorffDistancePointSetFilter (point-to-point); not a CTest test.
add_custom_target(bench_mesh_similarity
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_mesh_similarity.py"
  DEPENDS LigamentModeling
  USES_TERMINAL
  COMMENT "Benchmark: MeshSimilarity vs vtkHausdorffDistancePointSetFilter")

# RigidAlign vs vtkIterativeClosestPointTransform (rigid, 100 iterations); not a CTest test.
add_custom_target(bench_rigid_align
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_rigid_align.py"
  DEPENDS LigamentModeling
  USES_TERMINAL
  COMMENT "Benchmark: RigidAlign vs vtkIterativeClosestPointTransform")
