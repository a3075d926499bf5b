// Sanitizer defaults of the SHADELAB_SANITIZE build, linked into shadelab and shadelab_tests so
// they hold however the executables run (ctest, the command-line tests, by hand, test discovery).
// ASAN_OPTIONS / UBSAN_OPTIONS in the environment are applied after these and win.

// No leak check: lavapipe (LLVM) and the validation layer keep allocations until exit, and are
// not instrumented, so the reports name no code of ours. Every other ASan report is an error.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }

// UBSan aborts on the first report (-fno-sanitize-recover); the stack says where it came from.
extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1"; }
