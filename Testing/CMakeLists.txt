# CTest: C++ tests of the core algorithms (GoogleTest) and Python tests that load the built
# plugin in pvpython / pvbatch and use the filters through paraview.simple.
find_package(GTest REQUIRED)

# The real bone meshes the tests use ship with the project (Data/bones: OpenSim, openforge and
# ManskeLab meshes, each folder with its licence and attribution), so a fresh clone needs nothing
# beside it.
set(LIGAMENT_BONE_DATA "${PROJECT_SOURCE_DIR}/Data/bones" CACHE PATH
  "Folder of the real bone meshes (opensim/, openforge/, manske/)")

file(GLOB ligament_cxx_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Cxx/test_*.cxx")
list(SORT ligament_cxx_tests)
add_executable(LigamentCoreTests ${ligament_cxx_tests})
target_link_libraries(LigamentCoreTests PRIVATE LigamentCore GTest::gtest_main CGAL::CGAL
  PkgConfig::LIGAMENT_HDF5) # the Statismo file tests inspect the files with HDF5 directly
target_compile_definitions(LigamentCoreTests PRIVATE
  CGAL_NDEBUG
  LIGAMENT_BONE_DATA="${LIGAMENT_BONE_DATA}"
  LIGAMENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(LIGAMENT_ENABLE_SANITIZERS)
  # The sanitizer run-time options (halt on the first report, leak checking) and the
  # suppressions of third-party reports, compiled in so that every run (CTest, test discovery,
  # by hand) uses them: Testing/Sanitizers/sanitizer_defaults.cxx.
  target_sources(LigamentCoreTests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Sanitizers/sanitizer_defaults.cxx")
  # one label: gtest_discover_tests passes PROPERTIES unquoted, a list would split
  set(ligament_cxx_labels "sanitizers")
else()
  set(ligament_cxx_labels "cxx")
endif()
include(GoogleTest)
gtest_discover_tests(LigamentCoreTests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${ligament_cxx_labels}")

if(LIGAMENT_ENABLE_FUZZING)
  add_subdirectory(Fuzz)
endif()
if(LIGAMENT_CORE_ONLY)
  return() # no ParaView: no Python, MPI, GUI tests, no benchmarks
endif()

find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
find_program(PVBATCH_EXECUTABLE pvbatch REQUIRED)
# Python tests: each Testing/Python/test_*.py runs under pvpython (and those named
# test_batch_*.py under pvbatch), with the plugin path and the data folders in the environment.
set(ligament_py_env
  "LIGAMENT_PLUGIN=${LIGAMENT_PLUGIN_PATH}"
  "LIGAMENT_BONE_DATA=${LIGAMENT_BONE_DATA}"
  "LIGAMENT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONPATH=${PROJECT_SOURCE_DIR}/Python:${CMAKE_CURRENT_SOURCE_DIR}/Python"
  "PVBATCH=${PVBATCH_EXECUTABLE}"
  "OMPI_ALLOW_RUN_AS_ROOT=1"
  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# test_remote_server.py starts a local pvserver (ParaView's client-server mode) itself.
find_program(PVSERVER_EXECUTABLE pvserver)
if(PVSERVER_EXECUTABLE)
  list(APPEND ligament_py_env "LIGAMENT_PVSERVER=${PVSERVER_EXECUTABLE}")
endif()
file(GLOB ligament_py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_*.py")
list(SORT ligament_py_tests)
foreach(t IN LISTS ligament_py_tests)
  get_filename_component(name "${t}" NAME_WE)
  if(name MATCHES "^test_batch_")
    set(exe "${PVBATCH_EXECUTABLE}")
  else()
    set(exe "${PVPYTHON_EXECUTABLE}")
  endif()
  add_test(NAME py.${name} COMMAND "${exe}" --force-offscreen-rendering "${t}")
  set_tests_properties(py.${name} PROPERTIES
    ENVIRONMENT "${ligament_py_env}"
    LABELS python
    TIMEOUT 600
    FAIL_REGULAR_EXPRESSION "Traceback")
endforeach()
# The main job runs the whole protocol on the demo cohort (about 80 s of CPU; several
# minutes of wall time when the machine is shared).
if(TEST py.test_batch_demo)
  set_tests_properties(py.test_batch_demo PROPERTIES TIMEOUT 1500)
endif()
# Against local pvservers: an atlas and a patient, each builtin and remote (about 3 min).
if(TEST py.test_remote_server)
  set_tests_properties(py.test_remote_server PROPERTIES TIMEOUT 900)
endif()

add_subdirectory(Benchmarks)

# The filters inside ParaView's parallel engine: mpirun -np 2 pvbatch --symmetric.
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
if(MPIEXEC_EXECUTABLE)
  add_test(NAME py.mpi_pipeline
    COMMAND "${MPIEXEC_EXECUTABLE}" --allow-run-as-root --oversubscribe -np 2
      "${PVBATCH_EXECUTABLE}" --symmetric "${CMAKE_CURRENT_SOURCE_DIR}/Python/mpi_pipeline.py")
  set_tests_properties(py.mpi_pipeline PROPERTIES
    ENVIRONMENT "${ligament_py_env};LIGAMENT_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}"
    LABELS "python;mpi" TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "Traceback")
  add_test(NAME py.mpi_shape_model
    COMMAND "${MPIEXEC_EXECUTABLE}" --allow-run-as-root --oversubscribe -np 2
      "${PVBATCH_EXECUTABLE}" --symmetric "${CMAKE_CURRENT_SOURCE_DIR}/Python/mpi_shape_model.py")
  set_tests_properties(py.mpi_shape_model PROPERTIES
    ENVIRONMENT "${ligament_py_env}" LABELS "python;mpi" TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "Traceback")
  # The MPI cohort runner of ligament_model_patient.py: a serial driver (pvpython) that runs
  # mpirun -np 2 pvbatch --symmetric itself and checks the results.
  add_test(NAME py.mpi_cohort
    COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/mpi_cohort.py")
  set_tests_properties(py.mpi_cohort PROPERTIES
    ENVIRONMENT "${ligament_py_env};LIGAMENT_MPIEXEC=${MPIEXEC_EXECUTABLE};LIGAMENT_PVBATCH=${PVBATCH_EXECUTABLE};LIGAMENT_PVPYTHON=${PVPYTHON_EXECUTABLE}"
    LABELS "python;mpi" TIMEOUT 600
    FAIL_REGULAR_EXPRESSION "Traceback")
endif()

# The plugin in the real ParaView GUI, under Xvfb: each gui_*.py runs inside `paraview
# --script` (Qt access through PyQt5) and prints "<name> PASSED" at the end.
# Every test that needs an X display gets a private Xvfb from ligament_modeling.xvfb (the X
# server picks a free display itself: tests can run at once, also several ctest runs).
find_program(XVFB_EXECUTABLE Xvfb)
find_program(LIGAMENT_PYTHON3 NAMES python3 HINTS /usr/bin)  # the system Python (stdlib only)
find_program(PARAVIEW_EXECUTABLE paraview)
set(ligament_xvfb "${LIGAMENT_PYTHON3}" -m ligament_modeling.xvfb)
if(XVFB_EXECUTABLE AND LIGAMENT_PYTHON3 AND PARAVIEW_EXECUTABLE)
  foreach(gui IN ITEMS "smoke|gui_smoke.py|GUI smoke test PASSED"
                       "iom|gui_iom.py|GUI IOM test PASSED"
                       "screenshots|gui_screenshots.py|GUI screenshots PASSED")
    string(REPLACE "|" ";" gui "${gui}")
    list(GET gui 0 name)
    list(GET gui 1 script)
    list(GET gui 2 pass)
    add_test(NAME gui.${name}
      COMMAND ${ligament_xvfb} --screen 1280x1024x24 --
        "${PARAVIEW_EXECUTABLE}" "--script=${CMAKE_CURRENT_SOURCE_DIR}/Python/${script}" --exit)
    set_tests_properties(gui.${name} PROPERTIES
      ENVIRONMENT "${ligament_py_env};LIGAMENT_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}"
      LABELS "gui" TIMEOUT 300
      PASS_REGULAR_EXPRESSION "${pass}"
      FAIL_REGULAR_EXPRESSION "FAILED")
  endforeach()
endif()

# The report's ParaView renders need an X display: pvbatch under Xvfb.
if(XVFB_EXECUTABLE AND LIGAMENT_PYTHON3)
  add_test(NAME py.report_render
    COMMAND ${ligament_xvfb} --screen 1600x1200x24 --
      "${PVBATCH_EXECUTABLE}" --force-offscreen-rendering
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/report_render.py")
  set_tests_properties(py.report_render PROPERTIES
    ENVIRONMENT "${ligament_py_env}" LABELS "python;gui" TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "Traceback"
    PASS_REGULAR_EXPRESSION "report_render: OK")
endif()
