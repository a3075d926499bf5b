#!/usr/bin/env bash
# The main job of the README: set-up, build, then the default benchmark on the embedded default
# scene into out/bench (report.html, results.csv, results.json, charts/, images/).
# Extra arguments go to `shadelab bench` (e.g. --quick, or --methods deferred --lights 4096).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh >/dev/null
# The Python part (FLIP, charts, HTML); without it the benchmark still writes its CSV and JSON.
bash tools/setup_report.sh || echo "run: the report's Python environment could not be installed; continuing without it" >&2
exec build/shadelab bench --out out/bench "$@"
