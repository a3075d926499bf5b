#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), then configures and builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
# -g1: line tables only (a crash's stack trace keeps its files and lines), at two thirds of full
# -g's compile time (a test batch: 15.3 against 23.8 CPU-s); configure a tree of your own for a
# debugger's variables.
[ -f build/build.ninja ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DSHADELAB_WERROR=ON >/dev/null
cmake --build build
