#!/usr/bin/env bash
# shadelab bench --scenes scale --quick, as a user runs it: the study's rows (deferred-tree and
# deferred-naive at each count), every number finite, the tree's sampled pixels within its proven
# bound, deferred-naive on the model's values, a finite slope for every pass; its refusals; and
# tools/scale_report.py's refusals of a malformed scale.json (before it needs its packages).
set -u
shadelab=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
. "$(dirname "$0")/cli_bench_study.sh"
refuse "scale with other scenes" "a study of its own" --scenes default,scale
refuse "scale with --methods" "not with --scenes scale" --scenes scale --methods deferred
refuse "scale with two E" "one E with --scenes scale" --scenes scale --error 0.1,0.2
refuse "--check-pixels without scale" "only with --scenes scale" --quick --check-pixels 16

if ! "$shadelab" bench --scenes scale --quick --validate --no-report --out "$work/scale" 2>"$work/stderr"; then
  echo "not ok - bench --scenes scale --quick failed:"; cat "$work/stderr"; echo "0 passed, 1 failed"; exit 1
fi
grep -q "deferred-tree, log-log slope of time against the light count: .*lighting" "$work/stderr" ||
  { echo "not ok - no slope line: $(tail -n 2 "$work/stderr")"; failed=1; }
python3 - "$work/scale" "$failed" <<'PY' || failed=1
import csv, json, math, os, sys
out = sys.argv[1]
passed, failed = 0, int(sys.argv[2])
def check(name, ok, why=""):
    global passed, failed
    if ok: passed += 1; print("ok -", name)
    else: failed += 1; print("not ok -", name, why)
study = json.load(open(os.path.join(out, "scale.json")))
rows = study["rows"]
csv_rows = list(csv.DictReader(open(os.path.join(out, "scale.csv"))))
check("json and csv have the same rows", len(rows) == len(csv_rows) == 4, f"{len(rows)} vs {len(csv_rows)}")
check("the counts in order, each with the tree and deferred-naive",
      [(r["lights"], r["method"]) for r in rows] ==
      [(256, "deferred-tree"), (256, "deferred-naive"), (2048, "deferred-tree"), (2048, "deferred-naive")],
      repr([(r["lights"], r["method"]) for r in rows]))
for r in rows:
    name = f"{r['lights']} lights, {r['method']}"
    numbers = [r["lighting_ms"], r["peak_rss_mb"], r["sampled_max_relative"], r["prepare_ms"]] + list(r["passes_ms"].values())
    check(f"{name}: finite", all(isinstance(v, (int, float)) and math.isfinite(v) for v in numbers), repr(r))
    check(f"{name}: its passes", sorted(r["passes_ms"]) == sorted(["gbuffer", "light_cut", "lighting"] if r["method"] == "deferred-tree" else ["gbuffer", "lighting"]), repr(r["passes_ms"]))
    check(f"{name}: every sampled pixel compared", r["sampled_pixels"] > 100, repr(r["sampled_pixels"]))
    if r["method"] == "deferred-tree":
        check(f"{name}: the tree's sampled pixels within its proven bound", r["sampled_over_bound"] == 0
              and r["sampled_max_relative"] <= r["error_bound_max"] + 1e-4 and r["error_bound_max"] <= 1.0, repr(r))
        check(f"{name}: the tree built on the host, timed", r["light_tree_host_ms"] > 0, repr(r["light_tree_host_ms"]))
    else:
        check(f"{name}: every light at every pixel is the model's image", r["sampled_max_relative"] < 1e-4, repr(r["sampled_max_relative"]))
        check(f"{name}: every light at every pixel", r["evaluations"] >= r["lights"] * r["sampled_pixels"], repr(r["evaluations"]))
check("the peak memory never falls", all(b["peak_rss_mb"] >= a["peak_rss_mb"] for a, b in zip(rows, rows[1:])))
for method in ("deferred-tree", "deferred-naive"):
    s = study["slopes"].get(method, {})
    check(f"{method}: a slope for every pass and the frame", all(isinstance(s.get(k), float) for k in ["gbuffer", "lighting", "frame"]), repr(s))
# The slopes' values are timings (bench/scale_study.h's log_log_slope is unit-tested); here: finite.
check("every slope finite", all(math.isfinite(v) for s in study["slopes"].values() for v in s.values()), repr(study["slopes"]))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY

report_refuses scale_report.py "$work/scale" scale.json "not JSON" "malformed JSON" "raise SystemExit(1)"
report_refuses scale_report.py "$work/scale" scale.json "another schema" "shadelab_scale_study is 2" "d['shadelab_scale_study'] = 2"
report_refuses scale_report.py "$work/scale" scale.json "a row of no count" "rows\[1\].lights is not a positive number" "d['rows'][1]['lights'] = -3"
report_refuses scale_report.py "$work/scale" scale.json "a row without its passes" "rows\[2\].passes_ms is not an object" "d['rows'][2]['passes_ms'] = [1]"
exit $failed
