#!/usr/bin/env bash
# The test command of the README: set-up, build, then every test on lavapipe with validation on,
# twice: in build/ (the normal build) and in build-asan/ (AddressSanitizer + UBSan, where the
# fuzz test runs its full count). Extra arguments go to both ctest runs (e.g. -R Fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
# One style for the C++ (.clang-format, clang-format 14 of Debian 12): a file it would change fails
# the run, naming the lines.
find src tests -name '*.cpp' -o -name '*.h' | sort | xargs clang-format --dry-run --Werror
# -O1, as ASan's documentation recommends (usable speed, accurate stack traces); asserts stay on.
[ -f build-asan/build.ninja ] || cmake -S . -B build-asan -G Ninja -DSHADELAB_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" >/dev/null
cmake --build build-asan
# lavapipe, even where a GPU exists: the suite's numbers and tolerances are measured there.
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation
ctest --test-dir build --output-on-failure -j2 "$@"
# The sanitizers' options are built in (src/sanitizer_options.cpp); ASAN_OPTIONS can add to them.
ctest --test-dir build-asan --output-on-failure -j2 "$@"
