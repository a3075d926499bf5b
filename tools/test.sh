#!/usr/bin/env bash
# The test command of the README: set-up, build, then every test on lavapipe with validation on.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
# lavapipe, even where a GPU exists: the suite's numbers and tolerances are measured there.
export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation
ctest --test-dir build --output-on-failure -j2 "$@"
