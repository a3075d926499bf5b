#!/usr/bin/env python3
"""The Python part of `shadelab bench --scenes scale`: the chart and report.html of the light
count's cost.

usage: tools/.venv/bin/python tools/scale_report.py DIR

DIR is what the study wrote (scale.json, scale.csv). This script draws charts/scale (PNG and SVG):
each pass's time against the light count on log-log axes, one panel a method, with the fitted
slopes, and the peak memory and the sampled error against the count; and writes report.html with
the slopes and every row. A missing or malformed scale.json is a one-line error and exit status 1.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import report  # noqa: E402  (the bench report's chart style and HTML helpers)
from report import ReportError, esc, fmt, warn  # noqa: E402

SCHEMA_VERSION = 1
PASSES = ["gbuffer", "culling", "light_tree_build", "light_cut", "lighting"]


def number(d: dict, key: str) -> float | None:
    v = d.get(key) if isinstance(d, dict) else None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        return None
    return float(v)


def load_study(out_dir: Path) -> dict:
    path = out_dir / "scale.json"
    data = report.load_json_object(path, "shadelab bench --scenes scale", "shadelab_scale_study", SCHEMA_VERSION)
    rows = data.get("rows")
    if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
        raise ReportError(f"{path}: malformed (no rows array of objects)")
    for k, r in enumerate(rows):
        if not isinstance(r.get("method"), str):
            raise ReportError(f"{path}: malformed (rows[{k}].method is not a string)")
        if number(r, "lights") is None or number(r, "lights") <= 0:
            raise ReportError(f"{path}: malformed (rows[{k}].lights is not a positive number)")
        if not isinstance(r.get("passes_ms"), dict):
            raise ReportError(f"{path}: malformed (rows[{k}].passes_ms is not an object)")
    for key in ("machine", "slopes"):
        if not isinstance(data.get(key), dict):
            warn(f"{path}: {key} is not an object; left out")
            data[key] = {}
    return data


def methods_of(rows: list[dict]) -> list[str]:
    out: list[str] = []
    for r in rows:
        if r["method"] not in out:
            out.append(r["method"])
    return out


def slope_of(data: dict, method: str, series: str):
    s = data["slopes"].get(method)
    return number(s, series) if isinstance(s, dict) else None


def chart(plt, out_dir: Path, data: dict) -> list[str]:
    rows = data["rows"]
    methods = methods_of(rows)
    fig, axes = plt.subplots(1, len(methods) + 1, figsize=(5.0 * (len(methods) + 1), 4.4), squeeze=False,
                             layout="constrained")
    series = PASSES + ["frame"]
    for k, method in enumerate(methods):
        ax = axes[0][k]
        mine = sorted((r for r in rows if r["method"] == method), key=lambda r: r["lights"])
        for name in series:
            pts = [(number(r, "lights"), number(r, "lighting_ms") if name == "frame" else number(r["passes_ms"], name))
                   for r in mine]
            pts = [p for p in pts if p[1] is not None and p[1] > 0]
            if not pts:
                continue
            slope = slope_of(data, method, name)
            label = ("every pass but the G-buffer" if name == "frame" else name) + \
                (f" (slope {slope:.2f})" if slope is not None else "")
            st = report.line_style(series, name)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=label, **st)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(method, fontsize=9)
        ax.set_xlabel("point lights")
        ax.set_ylabel("median ms")
        ax.legend(fontsize=7)
    ax = axes[0][-1]
    for method in methods:
        mine = sorted((r for r in rows if r["method"] == method), key=lambda r: r["lights"])
        pts = [(number(r, "lights"), number(r, "peak_rss_mb")) for r in mine]
        pts = [p for p in pts if p[1] is not None and p[1] > 0]
        if pts:
            st = report.line_style(methods, method)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=method, **st)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_title("peak resident memory (the process's, so far)", fontsize=9)
    ax.set_xlabel("point lights")
    ax.set_ylabel("MB")
    ax.legend(fontsize=7)
    report.suptitle(fig, "The light count's cost: each pass's time and the memory, log-log")
    return report.finish(plt, fig, out_dir, "scale", [])


ROW_COLUMNS = [("lights", "lights"), ("method", "method"), ("gbuffer", "gbuffer ms"), ("light_cut", "light_cut ms"),
               ("culling", "culling ms"), ("light_tree_build", "tree refit ms"), ("lighting", "lighting ms"), ("light_tree_host_ms", "tree build on the host ms"),
               ("evaluations", "light evaluations"), ("peak_rss_mb", "peak RSS MB"),
               ("sampled_max_relative", "sampled max relative"), ("sampled_mean_relative", "sampled mean relative"),
               ("error_bound_max", "proven bound max"), ("sampled_over_bound", "sampled pixels over the bound")]


def rows_table(rows: list[dict]) -> str:
    head = "".join(f"<th>{esc(label)}</th>" for _, label in ROW_COLUMNS)
    body = ""
    for r in rows:
        cells = []
        for key, _ in ROW_COLUMNS:
            source = r["passes_ms"] if key in PASSES else r
            v = source.get(key)
            cells.append(f"<td>{esc(v)}</td>" if isinstance(v, str) else
                         f'<td class="n">{fmt(number(source, key)) if number(source, key) is not None else "—"}</td>')
        body += "<tr>" + "".join(cells) + "</tr>"
    return f'<div class="scroll"><table class="results"><tr>{head}</tr>{body}</table></div>'


def slopes_table(data: dict) -> str:
    methods = methods_of(data["rows"])
    head = "".join(f"<th>{esc(p)}</th>" for p in PASSES + ["frame"])
    body = ""
    for m in methods:
        cells = "".join(f'<td class="n">{fmt(slope_of(data, m, p)) if slope_of(data, m, p) is not None else "—"}</td>'
                        for p in PASSES + ["frame"])
        body += f"<tr><td>{esc(m)}</td>{cells}</tr>"
    return f'<table class="rec"><tr><th>method</th>{head}</tr>{body}</table>'


def write_html(out_dir: Path, data: dict, charts: list[str]) -> Path:
    machine = {k: v for k, v in data["machine"].items() if not isinstance(v, (dict, list))}
    parts = ["<h1>The light count's cost</h1>",
             f"<p>{esc(data.get('scene'))} with every light at full reach, {esc(data.get('width'))}x"
             f"{esc(data.get('height'))}, {esc(data.get('frames'))} timed frames after a warm-up, medians. Each "
             f"image's error is measured at {esc(data.get('check_pixels'))} sampled pixels against the CPU double "
             "model (every light at full reach). Peak memory is the process's resident peak so far: the counts run "
             "in increasing order.</p>",
             "<h2>Log-log slopes of time against the light count</h2>", slopes_table(data),
             "<p>0 is a cost that does not grow with the lights, 1 one that grows as they do ('frame': every pass "
             "but the G-buffer).</p>"]
    chart_png = next((c for c in charts if c.endswith(".png")), None)
    if chart_png:
        parts.append(f'<figure><img class="chart" src="{report.href(out_dir, chart_png)}" alt="time against the '
                     'light count"></figure>')
    parts += ["<h2>Rows</h2>", rows_table(data["rows"]), "<h2>Machine</h2>", report.kv_table(machine)]
    return report.write_page(out_dir, "shadelab: the light count's cost", "".join(parts))


def run(out_dir: Path) -> int:
    if not out_dir.is_dir():
        raise ReportError(f"{out_dir}: not a directory")
    data = load_study(out_dir)
    report.require_packages("scale_report.py", "matplotlib")
    plt = report.chart_style()
    try:
        charts = chart(plt, out_dir, data)
    except Exception as e:  # the chart must not cost the rest of the report
        plt.close("all")
        warn(f"chart scale failed: {e.__class__.__name__}: {e}")
        charts = []
    page = write_html(out_dir, data, charts)
    print(f"scale_report: {page.resolve()}")
    return 0


def main(argv: list[str]) -> int:
    return report.main_of("scale_report", "scale_report.py DIR   (DIR: the output folder of shadelab bench --scenes scale)", run, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
