#!/usr/bin/env bash
# shadelab bench --scenes stress --quick, as a user runs it (at 32x18): each stress scene of
# assets/stress/ loads and runs at its own lights (their count in the rows, not replaced), with
# deferred-naive, deferred and deferred-tree; deferred at cutoff 0 is the exact image, the tree
# cuts (every scene has 2048 lights or more) within its proven bound, no pixel NaN or Inf; and
# the refusals: --lights with a stress scene, an unknown name (which lists the stress scenes).
set -u
shadelab=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
. "$(dirname "$0")/cli_bench_study.sh"
refuse "--lights with a stress scene" "keeps its own lights" --scenes stress_clusters --lights 64
refuse "an unknown scene names the stress scenes" "stress_terminator_fog,stress" --scenes stress_bogus

if ! "$shadelab" bench --scenes stress --quick --size 32x18 --validate --no-report --out "$work/stress" 2>"$work/stderr"; then
  echo "not ok - bench --scenes stress --quick failed:"; cat "$work/stderr"; echo "0 passed, 1 failed"; exit 1
fi
# Each scene's deferred-naive image is render's of the file at the bench's exposure, byte for byte:
# the scene's own lights, not lights generated in their place (the files' tessellation is the
# preset's, 16).
for name in clusters near_light intensities_line glossy_phong glossy_blinn terminator_fog; do
  image=$(python3 -c 'import json, sys
for r in json.load(open(sys.argv[1]))["configurations"]:
    if r["scene"] == sys.argv[2] and r["method"] == "deferred-naive": print(r["exposure"], r["image"])' \
    "$work/stress/results.json" "stress_$name")
  if "$shadelab" render --scene "$source_dir/assets/stress/$name.json" --size 32x18 --method deferred-naive \
       --exposure "${image%% *}" --out "$work/render_$name" 2>"$work/err" >/dev/null &&
     cmp -s "$work/render_$name/color.png" "$work/stress/${image#* }"; then
    echo "ok - stress_$name: the bench's image is render's of its file"
  else
    echo "not ok - stress_$name: the bench's image differs from render's of its file ($(tail -n 1 "$work/err"))"; failed=1
  fi
done

python3 - "$work/stress" "$failed" <<'PY' || failed=1
import json, os, sys
out = sys.argv[1]
passed, failed = 0, int(sys.argv[2])
def check(name, ok, why=""):
    global passed, failed
    if ok: passed += 1; print("ok -", name)
    else: failed += 1; print("not ok -", name, why)
rows = json.load(open(os.path.join(out, "results.json")))["configurations"]
# The point lights each scene file holds: its explicit lights and its generators' counts.
want = {"stress_clusters": 5120, "stress_near_light": 10001, "stress_intensities_line": 3600,
        "stress_glossy_phong": 4096, "stress_glossy_blinn": 4096, "stress_terminator_fog": 4096}
for scene, lights in want.items():
    mine = [r for r in rows if r["scene"] == scene]
    check(f"{scene}: deferred-naive, deferred and deferred-tree at its own {lights} lights",
          sorted(r["method"] for r in mine) == ["deferred", "deferred-naive", "deferred-tree"]
          and all(r["lights"] == lights and r["width"] == 32 for r in mine), repr([(r["method"], r["lights"]) for r in mine]))
    for r in mine:
        check(f"{r['id']}: no NaN/Inf pixel", r["non_finite"] == 0, repr(r["non_finite"]))
        if r["method"] == "deferred":
            check(f"{r['id']}: the exact image at cutoff 0", r["max_relative_vs_exact"] == 0, repr(r["max_relative_vs_exact"]))
        if r["method"] == "deferred-tree":
            check(f"{r['id']}: the cut, within its proven bound, within E",
                  r["tree_shading"] == "cut" and r["max_relative_vs_exact"] <= min(r["error_bound_max"] + 1e-3, r["tree_error"])
                  and r["error_bound_max"] <= r["tree_error"] * (1 + 1e-5),
                  repr((r["tree_shading"], r["max_relative_vs_exact"], r["error_bound_max"])))
check("only the stress scenes", {r["scene"] for r in rows} == set(want), repr({r["scene"] for r in rows}))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
exit $failed
