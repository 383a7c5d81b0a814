# benchmarks are added here

# MeshSimilarity vs vtkHausdorffDistancePointSetFilter (point-to-point); not a CTest test.
add_custom_target(bench_mesh_similarity
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_mesh_similarity.py"
  DEPENDS LigamentModeling
  USES_TERMINAL
  COMMENT "Benchmark: MeshSimilarity vs vtkHausdorffDistancePointSetFilter")

# LigamentSheet + ExtrudeLigament + TetrahedralizeLigament for one CB; not a CTest test.
add_custom_target(bench_ligament_chain
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/Python:${PROJECT_SOURCE_DIR}/Testing/Python"
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_ligament_chain.py"
  DEPENDS LigamentModeling
  USES_TERMINAL
  COMMENT "Benchmark: sheet + extrusion + TetGen for one ligament")

# Shape models: RegisterShapeModel (rank 100, ~3k-vertex radius) and BuildShapeModel (18
# synthetic bones of ~3k vertices); not a CTest test.
add_custom_target(bench_shape_model
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_shape_model.py"
  DEPENDS LigamentModeling
  USES_TERMINAL
  COMMENT "Benchmark: RegisterShapeModel and BuildShapeModel")

# RigidAlign vs vtkIterativeClosestPointTransform (rigid, 100 iterations); not a CTest test.
add_custom_target(bench_rigid_align
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_rigid_align.py"
  DEPENDS LigamentModeling
  USES_TERMINAL
  COMMENT "Benchmark: RigidAlign vs vtkIterativeClosestPointTransform")
