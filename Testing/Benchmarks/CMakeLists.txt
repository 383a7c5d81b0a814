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
ligament_add_benchmark(registration_length
  "TransferLandmarks / RegisterShapeModel onto real bones 10 % shorter or longer, bent and twisted (landmark errors)")
ligament_add_benchmark(prepare_bone
  "PrepareBone: a 36k-vertex CT radius (manske) to 3k vertices, isotropic remeshing and decimation")

ligament_add_benchmark(patient_pipeline
  "ligament_model_patient.py: one patient (2 bones, 5 ligaments, tets) and a 4-patient cohort on 1 and 2 MPI ranks")
ligament_add_benchmark(patient_prepare
  "ligament_model_patient.py --prepare: a real patient from raw bone files (PrepareBone x2, transfer, 5 ligaments, tets, FE files)")

# The C++ side of the benchmarks: CGAL's approximate_Hausdorff_distance and TetGen's own
# tetrahedralize() as peers, and ligament::computeSimilarity alone for profiling (callgrind).
add_executable(ligament_bench_core cxx/bench_core.cxx)
target_link_libraries(ligament_bench_core PRIVATE LigamentCore CGAL::CGAL TetGen::TetGen)
target_compile_definitions(ligament_bench_core PRIVATE CGAL_NDEBUG)

# All benchmarks in one run (about 15-20 min on 2 cores): writes BENCHMARKS.md, results.json
# and plots/ into this source folder. Extra arguments: -DLIGAMENT_BENCH_ARGS="--cap;30".
set(LIGAMENT_BENCH_ARGS "" CACHE STRING "Extra arguments of run_benchmarks.py (a CMake list)")
set(ligament_bench_env ${ligament_py_env}
  "PYTHONPATH=${PROJECT_SOURCE_DIR}/Python:${PROJECT_SOURCE_DIR}/Testing/Python:${CMAKE_CURRENT_SOURCE_DIR}")
add_custom_target(benchmarks
  COMMAND "${CMAKE_COMMAND}" -E env ${ligament_bench_env}
    "LIGAMENT_BENCH_COMMAND=cmake --build ${CMAKE_BINARY_DIR} --target benchmarks"
    "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/run_benchmarks.py" --core "$<TARGET_FILE:ligament_bench_core>"
    --output "${CMAKE_CURRENT_SOURCE_DIR}" ${LIGAMENT_BENCH_ARGS}
  DEPENDS LigamentModeling ligament_bench_core
  USES_TERMINAL
  COMMENT "Benchmarks: every stage against its peer and the scaling studies (BENCHMARKS.md)")

# Smoke test (CTest, label bench): every stage of run_benchmarks.py on its smallest size, one
# repeat, output in the build folder. Checks that the benchmarks run and agree with their peers;
# no timing is asserted.
add_test(NAME bench.smoke
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/run_benchmarks.py" --quick
    --core "$<TARGET_FILE:ligament_bench_core>" --output "${CMAKE_CURRENT_BINARY_DIR}/smoke")
set_tests_properties(bench.smoke PROPERTIES
  ENVIRONMENT "${ligament_bench_env}" LABELS "bench" TIMEOUT 300
  FAIL_REGULAR_EXPRESSION "Traceback")
