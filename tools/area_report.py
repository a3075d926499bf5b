#!/usr/bin/env python3
"""The Python part of `shadelab bench --scenes area`: FLIP, the chart and report.html of the
area-light study.

usage: tools/.venv/bin/python tools/area_report.py DIR

DIR is what the study wrote (area_lights.json, area_lights.csv, images/). This script
  1. computes FLIP (LDR, default pixels per degree) of every configuration's PNG against its
     scene's exact image (the area lights' integrals), and writes flip_mean back into
     area_lights.json and area_lights.csv, with each scene's first_samples_within_flip_0.01;
  2. draws charts/area_lights (PNG and SVG): for each scene, time against RMSE (top) and against
     FLIP (bottom), one curve per method and setting, the sample count along each curve;
  3. writes report.html: the machine, and for each scene a table of the fewest samples at which
     each setting reaches 1% RMSE and FLIP 0.01, with the chart and every row.
A missing or malformed area_lights.json is a one-line error and exit status 1. Image paths must
lie in DIR/images/: the file is read as hostile input.
"""

from __future__ import annotations

import csv
import io
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import report  # noqa: E402  (the bench report's FLIP, chart style and HTML helpers)
from report import ReportError, esc, fmt, warn  # noqa: E402

SCHEMA_VERSION = 2
RMSE_TARGET = 0.01
FLIP_TARGET = 0.01
CSV_EXTRA = ["flip_mean", "flip_p99"]


def number(row: dict, key: str) -> float | None:
    v = row.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        return None
    return float(v)


def image_in(out_dir: Path, rel) -> str | None:
    """rel when it names a file under DIR/images/ (no absolute path, no '..'), else None."""
    if not isinstance(rel, str) or not rel:
        return None
    p = Path(rel)
    if p.is_absolute() or ".." in p.parts or len(p.parts) != 2 or p.parts[0] != "images":
        return None
    return rel


def load_study(out_dir: Path) -> dict:
    path = out_dir / "area_lights.json"
    data = report.load_json_object(path, "shadelab bench --scenes area", "shadelab_area_study", SCHEMA_VERSION)
    rows, scenes = data.get("rows"), data.get("scenes")
    if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
        raise ReportError(f"{path}: malformed (no rows array of objects)")
    if not isinstance(scenes, list) or not all(isinstance(s, dict) and isinstance(s.get("scene"), str) for s in scenes):
        raise ReportError(f"{path}: malformed (no scenes array of objects with a scene name)")
    if not isinstance(data.get("machine"), dict):
        data["machine"] = {}
    exact_images = {s["scene"]: image_in(out_dir, s.get("exact_image")) for s in scenes}
    for k, r in enumerate(rows):
        for key in ("scene", "setting", "method"):
            if not isinstance(r.get(key), str):
                raise ReportError(f"{path}: malformed (rows[{k}].{key} is not a string)")
        for key in ("samples", "lighting_ms", "rmse"):
            if number(r, key) is None:
                raise ReportError(f"{path}: malformed (rows[{k}].{key} is not a finite number)")
        if r["scene"] not in exact_images:
            raise ReportError(f"{path}: malformed (rows[{k}].scene {r['scene']!r} is not among the scenes)")
        r["_id"] = f"area-{k}-{r['scene']}-{r['samples']}-{r['setting']}"
        # FLIP reads only what the study wrote under images/; a path elsewhere is left out, with a warning.
        r["_image"], r["_truth"] = image_in(out_dir, r.get("image")), exact_images[r["scene"]]
        if r["_image"] is None or r["_truth"] is None:
            warn(f"rows[{k}]: its image or its scene's exact image is not a file under images/; FLIP skipped")
    return data


def compute_flip(out_dir: Path, rows: list[dict]) -> None:
    configs = [{"_id": r["_id"], "image": r["_image"], "truth_image": r["_truth"]} for r in rows]
    report.compute_flip(out_dir, configs)
    for r, c in zip(rows, configs):
        r["flip_mean"], r["flip_p99"] = c["flip_mean"], c["flip_p99"]
        r["_flip_map"] = c.get("_flip_map")


def first_samples(rows: list[dict], scene: str, key: str, target: float) -> dict:
    """For each setting of the scene: the fewest samples whose `key` is at most target, or None."""
    out: dict[str, int | None] = {}
    for r in sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["samples"]):
        out.setdefault(r["setting"], None)
        v = number(r, key)
        if out[r["setting"]] is None and v is not None and v <= target:
            out[r["setting"]] = int(r["samples"])
    return out


def save(out_dir: Path, data: dict) -> None:
    clean = dict(data)
    clean["rows"] = [{k: v for k, v in r.items() if not k.startswith("_")} for r in data["rows"]]
    report.write_atomically(out_dir / "area_lights.json",
                            json.dumps(report.finite_or_null(clean), indent=2, allow_nan=False) + "\n")
    # The CSV's columns: its own header, FLIP's added where missing.
    columns: list[str] = []
    try:
        with open(out_dir / "area_lights.csv", newline="", encoding="utf-8") as f:
            columns = next(csv.reader(f), [])
    except (OSError, UnicodeDecodeError) as e:
        warn(f"{out_dir / 'area_lights.csv'}: cannot read its header ({e}); writing the JSON's columns")
    if not columns:
        columns = [k for k in clean["rows"][0] if not isinstance(clean["rows"][0][k], (dict, list))]
    columns += [c for c in CSV_EXTRA if c not in columns]
    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(columns)
    for r in clean["rows"]:
        w.writerow([report.csv_cell(r.get(c)) for c in columns])
    report.write_atomically(out_dir / "area_lights.csv", text.getvalue())


def settings_of(rows: list[dict]) -> list[str]:
    out: list[str] = []
    for r in rows:
        if r["setting"] not in out:
            out.append(r["setting"])
    return out


def chart(plt, out_dir: Path, data: dict) -> list[str]:
    """Time against error, one column a scene; each setting a curve through its sample counts."""
    rows, scenes = data["rows"], [s["scene"] for s in data["scenes"]]
    settings = settings_of(rows)
    fig, axes = plt.subplots(2, len(scenes), figsize=(5.6 * len(scenes), 8.4), squeeze=False, layout="constrained")
    for col, scene in enumerate(scenes):
        for row_k, (key, label, target) in enumerate((("rmse", "RMSE / peak vs the exact image", RMSE_TARGET),
                                                      ("flip_mean", "FLIP mean vs the exact image", FLIP_TARGET))):
            ax = axes[row_k][col]
            ax.set_title(scene, fontsize=9)
            xs, ys = [], []
            for setting in settings:
                pts = sorted(((number(r, "lighting_ms"), number(r, key), int(r["samples"]))
                              for r in rows if r["scene"] == scene and r["setting"] == setting),
                             key=lambda p: p[2])
                pts = [p for p in pts if p[0] is not None and p[1] is not None and p[0] > 0 and p[1] > 0]
                if not pts:
                    continue
                st = report.line_style(settings, setting)
                ax.plot([p[0] for p in pts], [p[1] for p in pts], label=setting, **st)
                # The sample count at each point, offset by the setting's place so labels do not sit
                # on each other where curves meet.
                k = settings.index(setting)
                for x, y, n in pts:
                    ax.annotate(str(n), (x, y), fontsize=6, color=st["color"], xytext=(5, -8 + 6 * k),
                                textcoords="offset points")
                xs += [p[0] for p in pts]
                ys += [p[1] for p in pts]
            ax.axhline(target, color="tab:green", lw=0.9, ls=":", label=f"target {target:g}", zorder=1)
            ys.append(target)
            if xs:
                ax.set_xscale("log")
                ax.set_yscale("log")
            else:
                report.no_data(ax, "no finite values")
            ax.set_xlabel("lighting ms (every pass but the G-buffer; median)")
            ax.set_ylabel(label)
    report.suptitle(fig, "Area lights: time against error, the samples per area light along each curve")
    return report.finish(plt, fig, out_dir, "area_lights", report.collect_legend(list(axes.flat)))


def first_table(data: dict, scene: str) -> str:
    rows = data["rows"]
    rmse, flip = first_samples(rows, scene, "rmse", RMSE_TARGET), first_samples(rows, scene, "flip_mean", FLIP_TARGET)

    def at(setting: str, n) -> str:
        if n is None:
            return '<td class="na">never here</td><td class="na">—</td>'
        ms = next(number(r, "lighting_ms") for r in rows
                  if r["scene"] == scene and r["setting"] == setting and r["samples"] == n)
        return f'<td class="n">{n}</td><td class="n">{fmt(ms)}</td>'

    body = "".join(f"<tr><td>{esc(s)}</td>{at(s, rmse[s])}{at(s, flip[s])}</tr>" for s in rmse)
    return ('<table class="rec"><tr><th>setting</th><th>fewest samples within 1% RMSE</th><th>its lighting ms</th>'
            f"<th>fewest samples within FLIP {FLIP_TARGET:g}</th><th>its lighting ms</th></tr>{body}</table>")


ROW_COLUMNS = [("samples", "samples"), ("lights", "lights"), ("setting", "setting"), ("lighting_ms", "lighting ms"),
               ("rmse", "RMSE / peak"), ("max_relative", "max relative"), ("flip_mean", "FLIP mean"),
               ("method_rmse", "method RMSE"), ("method_max_relative", "method max relative"),
               ("error_bound_max", "tree's bound")]


def rows_table(data: dict, scene: str) -> str:
    head = "".join(f"<th>{esc(label)}</th>" for _, label in ROW_COLUMNS)
    body = ""
    for r in data["rows"]:
        if r["scene"] != scene:
            continue
        cells = []
        for key, _ in ROW_COLUMNS:
            v = r.get(key)
            cells.append(f"<td>{esc(v)}</td>" if isinstance(v, str) else
                         f'<td class="n">{fmt(number(r, key)) if number(r, key) is not None else "—"}</td>')
        body += "<tr>" + "".join(cells) + "</tr>"
    return f'<div class="scroll"><table class="results"><tr>{head}</tr>{body}</table></div>'


def write_html(out_dir: Path, data: dict, charts: list[str]) -> Path:
    machine = {k: v for k, v in data["machine"].items() if not isinstance(v, (dict, list))}
    parts = [f"<h1>How many point lights an area light needs</h1>",
             f"<p>{esc(data.get('width'))}x{esc(data.get('height'))}, {esc(data.get('frames'))} timed frames "
             "after a warm-up, medians. Errors are against each scene's exact image (the area lights' "
             "integrals on the same G-buffer, on the CPU in double); the method's own error against "
             "deferred-naive at the same samples. FLIP: LDR, default pixels per degree, on the PNGs at the "
             "exact image's exposure.</p>",
             "<h2>Machine</h2>", report.kv_table(machine)]
    chart_png = next((c for c in charts if c.endswith(".png")), None)
    if chart_png:
        parts.append(f'<figure><img class="chart" src="{report.href(out_dir, chart_png)}" alt="time against error">'
                     "<figcaption>Time against error; the number at each point is the samples per area light."
                     "</figcaption></figure>")
    for s in data["scenes"]:
        scene = s["scene"]
        exact = s.get("exact") if isinstance(s.get("exact"), dict) else {}
        parts.append(f"<h2>{esc(scene)}</h2>")
        parts.append(f"<p>{esc(s.get('area_lights'))} area lights; the exact image took "
                     f"{fmt(number(exact, 'cpu_ms'))} ms on the CPU, its integrals' largest own error estimate "
                     f"{fmt(number(exact, 'integral_error_max'))}.</p>")
        parts.append(first_table(data, scene))
        parts.append(report.img_or_missing(out_dir, image_in(out_dir, s.get("exact_image")), "the exact image"))
        parts.append(rows_table(data, scene))
    return report.write_page(out_dir, "shadelab: area lights", "".join(parts))


def run(out_dir: Path) -> int:
    if not out_dir.is_dir():
        raise ReportError(f"{out_dir}: not a directory")
    data = load_study(out_dir)
    report.require_packages("area_report.py", "flip_evaluator", "matplotlib", "numpy")
    plt = report.chart_style()
    compute_flip(out_dir, data["rows"])
    for s in data["scenes"]:
        s["first_samples_within_flip_0.01"] = first_samples(data["rows"], s["scene"], "flip_mean", FLIP_TARGET)
    try:
        save(out_dir, data)
    except OSError as e:
        raise ReportError(f"{out_dir}: cannot write the study's files ({e})") from None
    try:
        charts = chart(plt, out_dir, data)
    except Exception as e:  # the chart must not cost the rest of the report
        plt.close("all")
        warn(f"chart area_lights failed: {e.__class__.__name__}: {e}")
        charts = []
    page = write_html(out_dir, data, charts)
    for s in data["scenes"]:
        for setting, n in s["first_samples_within_flip_0.01"].items():
            print(f"{s['scene']}, {setting}: " +
                  (f"within FLIP {FLIP_TARGET:g} from {n} samples per area light" if n is not None
                   else f"never within FLIP {FLIP_TARGET:g} here"))
    print(f"area_report: {page.resolve()}")
    return 0


def main(argv: list[str]) -> int:
    return report.main_of("area_report", "area_report.py DIR   (DIR: the output folder of shadelab bench --scenes area)", run, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
