#!/usr/bin/env bash
# shadelab bench --scenes area --quick, as a user runs it: the study's files, every number finite,
# the sampling error falling with the samples, the method errors small, deferred-naive exact to
# itself; and its refusals.
set -u
shadelab=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
refuse() {  # refuse NAME EXPECTED-TEXT ARGS...: exit 2, one line naming the problem, no output
  local name=$1 text=$2; shift 2
  "$shadelab" bench "$@" --out "$work/refused" 2>"$work/err" >/dev/null
  local rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$text" "$work/err" && [ "$(wc -l <"$work/err")" -eq 1 ] && [ ! -e "$work/refused" ]; then
    echo "ok - $name"
  else
    echo "not ok - $name (exit $rc: $(cat "$work/err"))"; failed=1
  fi
}
refuse "area with other scenes" "a study of its own" --scenes default,area
refuse "area with --scene" "not with --scenes area" --scenes area --scene x.json
refuse "a forward method" "is not one of deferred-naive,deferred,deferred-tree" --scenes area --methods flat
refuse "more samples than lights" "more than the 1000000" --scenes area --lights 400000

if ! "$shadelab" bench --scenes area --quick --validate --out "$work/area" 2>"$work/stderr"; then
  echo "not ok - bench --scenes area --quick failed:"; cat "$work/stderr"; echo "0 passed, 1 failed"; exit 1
fi
python3 - "$work/area" "$failed" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
passed, failed = 0, int(sys.argv[2])
def check(name, ok, why=""):
    global passed, failed
    if ok: passed += 1; print("ok -", name)
    else: failed += 1; print("not ok -", name, why)
study = json.load(open(os.path.join(out, "area_lights.json")))
rows = study["rows"]
csv_rows = list(csv.DictReader(open(os.path.join(out, "area_lights.csv"))))
check("json and csv have the same rows", len(rows) == len(csv_rows) == 8, f"{len(rows)} vs {len(csv_rows)}")
for key in ("device", "driver", "cpu", "commit", "date"):
    check(f"machine.{key} recorded", bool(study["machine"].get(key)))
check("the exact image's integrals state their error",
      0 <= study["exact"]["integral_error_max"] < 0.05 and study["exact"]["cpu_ms"] > 0, repr(study["exact"]))
for r in rows:
    name = f"{r['samples']} samples, {r['setting']}"
    check(f"{name}: finite", all(math.isfinite(r[k]) for k in ("lighting_ms", "rmse", "max_relative", "method_rmse"))
          and r["non_finite"] == 0 and r["lighting_ms"] > 0, repr(r))
    check(f"{name}: three area lights' samples", r["lights"] == 3 * r["samples"], repr(r["lights"]))
    if r["method"] == "deferred-naive":
        check(f"{name}: the method error's reference is itself", r["method_rmse"] == 0, repr(r["method_rmse"]))
    else:
        # The tree within E of deferred-naive; the tiled method exact at cutoff 0 (its culling drops
        # only lights facing away), within 1e-3 of the peak at 1e-4 here.
        limit = 1e-6 if r["method"] == "deferred" and r["cutoff"] == 0 else 1e-3
        check(f"{name}: the method's own error is small", r["method_rmse"] < limit, repr(r["method_rmse"]))
naive = sorted((r["samples"], r["rmse"]) for r in rows if r["method"] == "deferred-naive")
check(f"the sampling error falls with the samples {naive}", all(b[1] < a[1] for a, b in zip(naive, naive[1:])))
check("16 samples an area light are within 1% RMSE of the integrals here", naive[-1][1] < 0.01, repr(naive))
tiled = [r for r in rows if r["method"] == "deferred" and r["cutoff"] > 0]
check("the tiled method's cutoff shows as a method error of its own",
      all(r["method_rmse"] > 0 for r in tiled), repr([r["method_rmse"] for r in tiled]))
first = study["first_samples_within_1pct_rmse"]
check("the fewest samples within 1% RMSE, for each setting", len(first) == 4, repr(first))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
