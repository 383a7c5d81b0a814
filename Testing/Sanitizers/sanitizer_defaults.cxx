// Default run-time options of AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer
// for the sanitizer builds (LIGAMENT_ENABLE_SANITIZERS / LIGAMENT_ENABLE_FUZZING), compiled
// into LigamentCoreTests and the fuzz targets so that every run uses them (CTest, gtest test
// discovery at build time, a run by hand). Options in ASAN_OPTIONS / UBSAN_OPTIONS /
// LSAN_OPTIONS given at run time still override these. See docs/Robustness.md.

extern "C"
{

// Stop at the first report and fail; check for leaks at exit.
const char* __asan_default_options()
{
  return "halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1:"
         "detect_stack_use_after_return=1:check_initialization_order=1:"
         "strict_init_order=1";
}

const char* __ubsan_default_options()
{
  return "halt_on_error=1:print_stacktrace=1:report_error_type=1";
}

// One leak suppression, deliberate: after a TetGen error code, runTetGen
// (Filters/Core/ligament/Tetrahedralize.cxx) does not delete the tetgenmesh, because TetGen 1.5.0's
// terminatetetgen() has already freed its memory pools and deleting it would free them again
// (the crash that function exists to avoid); TetGen's own temporary arrays in the throwing
// frame (e.g. constrainedfacets) are lost with the exception. Only error paths leak, once per
// refused input. HDF5 of Debian's openmpi build was checked for leaks at exit: none.
const char* __lsan_default_suppressions()
{
  return "leak:runTetGen\n"
         "leak:libtet.so\n";
}

} // extern "C"
