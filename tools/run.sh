#!/usr/bin/env bash
# The main job of the README: set-up, build, then shadelab on the embedded default scene.
# Extra arguments go to `shadelab render` (e.g. --lights 256 --size 640x360).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh >/dev/null
exec build/shadelab render --frames 3 --out out/render "$@"
