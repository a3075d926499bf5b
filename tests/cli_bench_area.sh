#!/usr/bin/env bash
# shadelab bench --scenes area --quick, as a user runs it: the study's files on its two scenes (the
# ceiling panels of assets/area_lights.json, the emissive glTF of assets/emissive_panels.json),
# every number finite, the sampling error falling with the samples, the method errors small,
# deferred-naive exact to itself, each row's PNG and each scene's exact image written; and its
# refusals. (FLIP and report.html are tools/area_report.py's, which needs tools/.venv: --no-report.)
set -u
shadelab=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
. "$(dirname "$0")/cli_bench_study.sh"
refuse "area with other scenes" "a study of its own" --scenes default,area
refuse "area with --scene" "not with --scenes area" --scenes area --scene x.json
refuse "the reference method" "is not one of the methods but reference" --scenes area --methods reference
refuse "more samples than lights" "more than the 1000000" --scenes area --lights 400000
refuse "--check-pixels (the scale study's)" "not with --scenes area" --scenes area --check-pixels 16

if ! "$shadelab" bench --scenes area --quick --validate --no-report --out "$work/area" 2>"$work/stderr"; then
  echo "not ok - bench --scenes area --quick failed:"; cat "$work/stderr"; echo "0 passed, 1 failed"; exit 1
fi
python3 - "$work/area" "$failed" <<'PY' || failed=1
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
check("json and csv have the same rows", len(rows) == len(csv_rows) == 28, f"{len(rows)} vs {len(csv_rows)}")
scenes = {s["scene"]: s for s in study["scenes"]}
check("the two scenes", sorted(scenes) == ["assets/area_lights.json", "assets/emissive_panels.json"], repr(sorted(scenes)))
check("the glTF's emissive triangles are its area lights (a panel of two, a strip of one)",
      scenes.get("assets/emissive_panels.json", {}).get("area_lights") == 3, repr(study["scenes"]))
def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
for key in ("device", "driver", "cpu", "commit", "date"):
    check(f"machine.{key} recorded", bool(study["machine"].get(key)))
for name, s in scenes.items():
    check(f"{name}: the exact image's integrals state their error",
          0 <= s["exact"]["integral_error_max"] < 0.05 and s["exact"]["cpu_ms"] > 0, repr(s["exact"]))
    check(f"{name}: its exact image is a 64x36 PNG", png_size(os.path.join(out, s["exact_image"])) == (64, 36),
          s["exact_image"])
    own = {}
    for r in sorted((r for r in study["rows"] if r["scene"] == name), key=lambda r: r["samples"]):
        own.setdefault(r["setting"], r["samples"] if r["rmse"] <= 0.01 else None)
        if own[r["setting"]] is None and r["rmse"] <= 0.01:
            own[r["setting"]] = r["samples"]
    check(f"{name}: the fewest samples within 1% RMSE, for each setting, from its own rows",
          len(own) == 7 and s["first_samples_within_1pct_rmse"] == own, f"{s['first_samples_within_1pct_rmse']} vs {own}")
for r in rows:
    name = f"{r['scene']}, {r['samples']} samples, {r['setting']}"
    check(f"{name}: finite", all(math.isfinite(r[k]) for k in ("lighting_ms", "rmse", "max_relative", "method_rmse"))
          and r["non_finite"] == 0 and r["lighting_ms"] > 0, repr(r))
    check(f"{name}: three area lights' samples", r["lights"] == 3 * r["samples"], repr(r["lights"]))
    check(f"{name}: its PNG", png_size(os.path.join(out, r["image"])) == (64, 36) and r["flip_mean"] is None, r["image"])
    if r["method"] == "deferred-naive":
        check(f"{name}: the method error's reference is itself", r["method_rmse"] == 0, repr(r["method_rmse"]))
    else:
        # The tree within E of deferred-naive; the tiled method exact at cutoff 0 (its culling drops
        # only lights facing away), within 1e-3 of the peak at 1e-4 here; per-fragment Phong the
        # same model on the same pixels. Flat and Gouraud shade per vertex: their error is their own.
        limit = {"flat": 0.5, "gouraud": 0.5, "forward-phong": 1e-4}.get(r["method"], 1e-6 if r["cutoff"] == 0 and r["method"] == "deferred" else 1e-3)
        check(f"{name}: the method's own error is small", r["method_rmse"] < limit, repr(r["method_rmse"]))
for name in scenes:
    naive = sorted((r["samples"], r["rmse"]) for r in rows if r["method"] == "deferred-naive" and r["scene"] == name)
    check(f"{name}: the sampling error falls with the samples {naive}",
          len(naive) == 2 and all(b[1] < a[1] for a, b in zip(naive, naive[1:])))
    check(f"{name}: 16 samples an area light are within 1% RMSE of the integrals here", naive[-1][1] < 0.01, repr(naive))
for name in scenes:
    per_vertex = {r["method"]: r["method_rmse"] for r in rows if r["scene"] == name and r["samples"] == 16}
    check(f"{name}: flat and Gouraud's per-vertex error shows beside per-fragment Phong's",
          min(per_vertex["flat"], per_vertex["gouraud"]) > 10 * per_vertex["forward-phong"], repr(per_vertex))
tiled = [r for r in rows if r["method"] == "deferred" and r["cutoff"] > 0]
check("the tiled method's cutoff shows as a method error of its own",
      all(r["method_rmse"] > 0 for r in tiled), repr([r["method_rmse"] for r in tiled]))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY

# tools/area_report.py reads area_lights.json as hostile input, before it needs its packages:
# malformed files are one line and exit 1; an image path outside images/ is never read.
report_refuses area_report.py "$work/area" area_lights.json "not JSON" "malformed JSON" "raise SystemExit(1)"
report_refuses area_report.py "$work/area" area_lights.json "another schema" "shadelab_area_study is 1" "d['shadelab_area_study'] = 1"
report_refuses area_report.py "$work/area" area_lights.json "a row without its time" "rows\[3\].lighting_ms is not a finite number" "d['rows'][3]['lighting_ms'] = 'x'"
report_refuses area_report.py "$work/area" area_lights.json "a row of no scene" "is not among the scenes" "d['rows'][0]['scene'] = 'elsewhere.json'"
outside=$(cd "$source_dir/tools" && python3 -c "
import sys; sys.argv = ['x']; import area_report
print(all(area_report.image_in(None, p) is None for p in ('/etc/passwd', '../x.png', 'images/../../x.png', 'x.png', 'images/a/b.png'))
      and area_report.image_in(None, 'images/a.png') == 'images/a.png')")
if [ "$outside" = True ]; then echo "ok - area_report: image paths only under images/"; else echo "not ok - area_report: image paths ($outside)"; failed=1; fi
exit $failed
