#!/usr/bin/env bash
# shadelab bench --animate N, as a user runs it: on assets/moving_lights.json the last of N moving
# frames of deferred-naive is the still render of the scene's time (the same error against the
# same truth, bit for bit), deferred-tree's, its tree refitted on the GPU each frame (a timed
# light_tree_build pass), is within its proven bound of the exact image; the flag's refusals and
# its warning for lights that stand still.
set -u
shadelab=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
. "$(dirname "$0")/cli_bench_study.sh"
refuse "--animate with --frames" "without --frames" --quick --animate 3 --frames 2
refuse "--animate 0" "--animate" --quick --animate 0
refuse "--animate with the area study" "stand still" --scenes area --animate 3

sweep=(--scene "$source_dir/assets/moving_lights.json" --methods deferred-tree,deferred-naive --lights 512
       --tessellation 8 --error 0.3 --tree-min-lights 0 --size 64x36 --no-report --validate)
if ! "$shadelab" bench "${sweep[@]}" --animate 3 --out "$work/moving" 2>"$work/stderr" ||
   ! "$shadelab" bench "${sweep[@]}" --frames 1 --out "$work/still" 2>>"$work/stderr"; then
  echo "not ok - bench failed:"; cat "$work/stderr"; echo "0 passed, 1 failed"; exit 1
fi
if "$shadelab" bench --quick --scenes default --methods deferred --animate 2 --no-report --out "$work/default" 2>"$work/stderr" &&
   grep -q "warning: --animate: the lights of default do not move" "$work/stderr"; then
  echo "ok - --animate warns where the lights stand still"
else
  echo "not ok - no warning for still lights: $(cat "$work/stderr")"; failed=1
fi

python3 - "$work/moving" "$work/still" "$failed" <<'PY' || failed=1
import json, math, os, sys
moving, still = (json.load(open(os.path.join(d, "results.json"))) for d in sys.argv[1:3])
passed, failed = 0, int(sys.argv[3])
def check(name, ok, why=""):
    global passed, failed
    if ok: passed += 1; print("ok -", name)
    else: failed += 1; print("not ok -", name, why)
check("parameters record the animation", moving["parameters"]["animate"] == {"frames": 3, "step_s": 1 / 30}
      and moving["parameters"]["frames"] == 3 and still["parameters"]["animate"] is None, repr(moving["parameters"]["animate"]))
rows = {r["id"]: r for r in still["configurations"]}
for r in moving["configurations"]:
    s = rows[r["id"]]
    check(f"{r['id']}: no NaN or Inf", r["non_finite"] == 0, repr(r["non_finite"]))
    if r["method"] == "deferred-naive":
        check(f"{r['id']}: the last moving frame is the still render of the scene's time",
              (r["rmse"], r["max_abs_error"]) == (s["rmse"], s["max_abs_error"]), repr((r["rmse"], s["rmse"])))
    if r["method"] == "deferred-tree":
        check(f"{r['id']}: --tree-min-lights 0: the cut", r["tree_shading"] == "cut" and moving["parameters"]["scenes"][0]["tree_min_lights"] == 0,
              repr(r["tree_shading"]))
        check(f"{r['id']}: the tree refitted each frame is a timed pass, the still one's not",
              r["light_tree_build_ms"]["median"] > 0 and s["light_tree_build_ms"] is None, repr(r["light_tree_build_ms"]))
        check(f"{r['id']}: within its proven bound of the exact image",
              r["max_relative_vs_exact"] <= min(r["error_bound_max"] + 1e-3, r["tree_error"]),
              repr((r["max_relative_vs_exact"], r["error_bound_max"])))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
exit $failed
