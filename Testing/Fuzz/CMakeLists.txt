# libFuzzer targets of every parser and writer input the project has (docs/Robustness.md):
# the five landmark formats (LandmarkIO), the shape-model reader (StatismoIO) and the FE
# writers (FEExport). Built with clang -fsanitize=fuzzer,address,undefined when
# LIGAMENT_ENABLE_FUZZING is on (core only, no ParaView). Each target is also a CTest test
# (label fuzz) that runs it for LIGAMENT_FUZZ_SECONDS on its committed seed corpus
# (Testing/Fuzz/corpus/<target>/: files the project writes itself and inputs of past
# findings), with new inputs going to the build folder, never into the source tree.
set(LIGAMENT_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs as a CTest test")

function(ligament_add_fuzzer name source)
  add_executable(${name} "${source}"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Sanitizers/sanitizer_defaults.cxx")
  target_link_libraries(${name} PRIVATE LigamentCore)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(ARGN)
    target_compile_definitions(${name} PRIVATE ${ARGN})
  endif()
  add_test(NAME fuzz.${name}
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh" "$<TARGET_FILE:${name}>"
      "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}" "${CMAKE_CURRENT_BINARY_DIR}/runs/${name}"
      "${LIGAMENT_FUZZ_SECONDS}")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz
    TIMEOUT 300 PASS_REGULAR_EXPRESSION "fuzz ${name}: [0-9]+ executions")
endfunction()

foreach(fmt IN ITEMS "slicer_json:.mrk.json" "fcsv:.fcsv" "scalismo_json:.json" "pp:.pp" "csv:.csv")
  string(REPLACE ":" ";" parts "${fmt}")
  list(GET parts 0 tag)
  list(GET parts 1 ext)
  ligament_add_fuzzer(fuzz_landmarks_${tag} fuzz_landmarks.cxx
    "LIGAMENT_FUZZ_EXTENSION=\"${ext}\"")
endforeach()
ligament_add_fuzzer(fuzz_statismo_reader fuzz_statismo_reader.cxx)
target_link_libraries(fuzz_statismo_reader PRIVATE PkgConfig::LIGAMENT_HDF5)
ligament_add_fuzzer(fuzz_fe_export fuzz_fe_export.cxx)
