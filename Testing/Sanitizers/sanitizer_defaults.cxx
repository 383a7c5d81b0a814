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

// Suppressions of leaks in third-party libraries only (never in project code). Each line
// says why.
const char* __lsan_default_suppressions()
{
  return
    // HDF5 (Debian's openmpi build, libhdf5_openmpi.so.103) loads Open MPI's libraries, whose
    // one-time initialisation allocations (hwloc topology, opal/PMIx) are never freed; they are
    // not reachable from project code.
    "leak:libopen-pal.so\n"
    "leak:libopen-rte.so\n"
    "leak:libmpi.so\n"
    "leak:libhwloc.so\n";
}

} // extern "C"
