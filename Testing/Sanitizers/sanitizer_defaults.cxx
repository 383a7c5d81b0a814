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

// No suppressions: no sanitizer report comes from a third-party library in these runs
// (HDF5 of Debian's openmpi build was checked for leaks at exit: none). Should one appear,
// add it here as __lsan_default_suppressions / a UBSan suppression file, with the reason.

} // extern "C"
