#!/usr/bin/env bash
# shadelab bench --quick, as a user runs it: the files exist, the columns parse, every error is
# finite, the deferred path matches the model on its G-buffer, and the error falls with tessellation.
set -u
shadelab=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! "$shadelab" bench --quick --no-report --validate --out "$work/bench" 2>"$work/stderr"; then
  echo "not ok - bench --quick failed:"; cat "$work/stderr"; echo "0 passed, 1 failed"; exit 1
fi
python3 - "$work/bench" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
passed = failed = 0
def check(name, ok, why=""):
    global passed, failed
    if ok: passed += 1; print("ok -", name)
    else: failed += 1; print("not ok -", name, why)

results = json.load(open(os.path.join(out, "results.json")))
rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
configs = results["configurations"]
check("results.json and results.csv have the same rows", len(rows) == len(configs) > 0, f"{len(rows)} vs {len(configs)}")
for key in ("device", "driver", "cpu", "commit", "date"):
    check(f"machine.{key} recorded", bool(results["machine"].get(key)))
need = ["id", "method", "lights", "tessellation", "cutoff", "gbuffer_ms", "lighting_ms", "forward_ms", "total_ms", "rmse",
        "max_abs_error", "psnr_db", "non_finite", "gbuffer_max_error", "culling_efficiency", "image"]
check("csv has the documented columns", all(c in rows[0] for c in need), str(set(need) - set(rows[0])))
for r in rows:
    shading = "forward_ms" if r["method"] in ("flat", "gouraud", "forward-phong") else "lighting_ms"
    for c in ("lights", "tessellation", "cutoff", "total_ms", shading, "rmse", "max_abs_error"):
        try: v = float(r[c])
        except ValueError: v = float("nan")
        if not math.isfinite(v): check(f"{r['id']} {c} is a finite number", False, repr(r[c])); break
    else: check(f"{r['id']}: numbers parse and are finite", True)
    check(f"{r['id']}: no NaN/Inf pixel", r["non_finite"] == "0", r["non_finite"])
    check(f"{r['id']}: image written", os.path.getsize(os.path.join(out, r["image"])) > 0)
ceilings = results.get("ceilings") or {}
check("ceilings measured", ceilings.get("phong_evaluations_per_s", 0) > 0 and ceilings.get("fma_per_s", 0) > 0, str(ceilings))
check("the default quick sweep has its five scenes",
      {c["scene"] for c in configs} == {"default", "many_lights", "many_lights_full_reach", "narrow_highlights", "area_lights"},
      str({c["scene"] for c in configs}))
check("results.json lists the CSV's columns", results.get("csv_columns") == list(rows[0].keys()), str(results.get("csv_columns")))
for c in configs:
    if c["method"] == "deferred-tree":
        # Below 2048 point lights every light by deferred-naive's passes; many_lights has ranges.
        want = "culled-lists" if c["scene"] == "many_lights" else "every-light"
        check(f"{c['id']}: shaded as the light count and the ranges say", c["tree_shading"] == want, repr(c["tree_shading"]))
        # Flicker along the camera path: counted over the exact image's stable pixels; none at the
        # default E (deterministic on one device: these are this sweep's own frames).
        stable, flickering = c["flicker_stable_pixels"], c["flicker_pixels"]
        check(f"{c['id']}: flicker measured along the camera path",
              isinstance(stable, int) and stable > 1000 and isinstance(flickering, int) and 0 <= flickering <= stable
              and 0 <= c["flicker_max"] < 255, f"{flickering} of {stable}, max {c['flicker_max']}")
        if c["tree_error"] == 0.05:
            check(f"{c['id']}: no pixel flickers at the default E", flickering == 0, f"{flickering}, max {c['flicker_max']}")
        # Against deferred-naive's float image, whose own rounding is relative to dim pixels (the
        # per-pixel check against the double model is tests/test_light_tree.cpp's): 1e-3 for it.
        check(f"{c['id']}: within its proven bound, within E, of the exact lighting",
              c["max_relative_vs_exact"] is not None and c["error_bound_max"] is not None
              and c["max_relative_vs_exact"] <= min(c["error_bound_max"] + 1e-3, c["tree_error"])
              and c["error_bound_max"] <= c["tree_error"] * (1 + 1e-5),
              repr((c["max_relative_vs_exact"], c["error_bound_max"])))
        check(f"{c['id']}: its seams at the tiles' borders measured against the exact image",
              isinstance(c["tile_seams"], int) and c["tile_seams"] >= 0 and c["tile_seam_max"] >= 0,
              repr((c["tile_seams"], c["tile_seam_max"])))
    else:
        check(f"{c['id']}: no proven bound but the tree's", c["error_bound_max"] is None, repr(c["error_bound_max"]))
    if c["method"] in ("deferred", "deferred-naive"):
        check(f"{c['id']}: lighting matches the model on its G-buffer (<= 1e-4 of peak)",
              c["gbuffer_max_error"] <= 1e-4, str(c["gbuffer_max_error"]))
        ratio = c["ceiling_fraction"]
        check(f"{c['id']}: ceiling fraction is evaluations/s over the ceiling",
              ratio is not None and ratio > 0 and math.isclose(ratio, c["evaluations_per_s"] / ceilings["phong_evaluations_per_s"]),
              repr(ratio))
# Discretisation: against exact geometry the error falls as the spheres get finer.
by = {}
for c in configs:
    if c["cutoff"] == 0 and c["offset"] == 0 and c["gbuffer_precision"] in ("fp32", None) and c["tree_error"] in (None, 0.05):
        by.setdefault((c["scene"], c["method"], c["lights"]), []).append((c["tessellation"], c["rmse"]))
for (scene, method, lights), pts in sorted(by.items()):
    pts.sort()
    check(f"{scene}: {method} at {lights} lights: rmse falls with tessellation {pts}", all(b[1] < a[1] for a, b in zip(pts, pts[1:])))
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
