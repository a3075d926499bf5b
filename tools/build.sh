#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), then configures and builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
[ -f build/build.ninja ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADELAB_WERROR=ON >/dev/null
cmake --build build
