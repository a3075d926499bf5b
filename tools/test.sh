#!/usr/bin/env bash
# The test command of the README: set-up, build, then every test on lavapipe with validation on,
# twice: in build/ (the normal build) and in build-asan/ (AddressSanitizer + UBSan, where the
# fuzz test runs its full count). Extra arguments go to both ctest runs (e.g. -R Fuzz).
# Each phase's time goes to stderr as it ends.
set -euo pipefail
cd "$(dirname "$0")/.."

phase_start=$SECONDS
phase_done() {
    echo "test.sh: $1 took $((SECONDS - phase_start)) s ($SECONDS s in all)" >&2
    phase_start=$SECONDS
}

bash tools/build.sh
phase_done "set-up and build/"
# One style for the C++ (.clang-format, clang-format 14 of Debian 12): a file it would change fails
# the run, naming the lines.
find src tests -name '*.cpp' -o -name '*.h' | sort | xargs clang-format --dry-run --Werror
# -O0: the sanitizers check no less unoptimised, and the tree compiles in half the time (176 CPU-s
# against about 380 at -O1, measured on 2 cores) for about 11% more suite time; the CPU model,
# where that suite spends most of it, is compiled at -O2 all the same (CMakeLists.txt). -g1, line
# tables only: the reports' stack traces keep their files and lines. Asserts stay on.
[ -f build-asan/build.ninja ] || cmake -S . -B build-asan -G Ninja -DSHADELAB_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" >/dev/null

# The sanitizer tree builds while build/'s suite runs: the suite leaves a core idle for much of its
# time (one long viewer test at the end, processes waiting on each other), which the compiler takes.
asan_log=build-asan/build.log
# In a session of its own (setsid), so that a failed suite stops the whole build, compilers too.
setsid cmake --build build-asan >"$asan_log" 2>&1 &
asan_build=$!
trap 'kill -- -"$asan_build" 2>/dev/null || true' EXIT

# lavapipe, even where a GPU exists: the suite's numbers and tolerances are measured there.
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation
ctest --test-dir build --output-on-failure -j2 "$@"
phase_done "build/'s suite (build-asan/ building beside it)"
if ! wait "$asan_build"; then
    cat "$asan_log"
    echo "test.sh: building build-asan/ failed (above; also in $asan_log)" >&2
    exit 1
fi
trap - EXIT
phase_done "the rest of build-asan/'s build"
# The sanitizers' options are built in (src/sanitizer_options.cpp); ASAN_OPTIONS can add to them.
ctest --test-dir build-asan --output-on-failure -j2 "$@"
phase_done "build-asan/'s suite"
