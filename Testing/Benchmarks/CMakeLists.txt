# Benchmarks: build targets that run a pvpython script and print the timings (never CTest
# tests: timings do not fail the suite). Results are recorded in RESULTS.md.
# `cmake --build build --target bench_<name>`.
function(ligament_add_benchmark name comment)
  add_custom_target(bench_${name}
    COMMAND "${CMAKE_COMMAND}" -E env ${ligament_py_env}
      "PYTHONPATH=${PROJECT_SOURCE_DIR}/Python:${PROJECT_SOURCE_DIR}/Testing/Python"
      "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
      "${CMAKE_CURRENT_SOURCE_DIR}/bench_${name}.py"
    DEPENDS LigamentModeling
    USES_TERMINAL
    COMMENT "Benchmark: ${comment}")
endfunction()

ligament_add_benchmark(mesh_similarity
  "MeshSimilarity vs vtkHausdorffDistancePointSetFilter (point-to-point), 3k to 100k vertices")
ligament_add_benchmark(ligament_chain
  "LigamentSheet + ExtrudeLigament + TetrahedralizeLigament for one CB")
ligament_add_benchmark(shape_model
  "RegisterShapeModel (rank 100, 3k-vertex radius) and BuildShapeModel (18 bones of 3k)")
ligament_add_benchmark(rigid_align
  "RigidAlign vs vtkIterativeClosestPointTransform (rigid, 100 iterations)")
ligament_add_benchmark(prepare_bone
  "PrepareBone: a 36k-vertex CT radius (manske) to 3k vertices, isotropic remeshing and decimation")
