#!/usr/bin/env python3
"""The Python part of `shadelab bench`: FLIP, charts and report.html for a bench output folder.

usage: tools/.venv/bin/python tools/report.py DIR

DIR is what `shadelab bench` wrote (results.json, results.csv, images/). This script
  1. computes FLIP (LDR, default pixels per degree) of every configuration's image against its
     ground truth, writes flip_mean / flip_p99 back into results.json and results.csv and the FLIP
     map to images/<id>_flip.png;
  2. draws charts/time_vs_error, charts/lighting_vs_lights, charts/error_vs_tessellation and,
     where a scene runs deferred-tree, charts/tree_vs_cutoff (PNG and SVG);
  3. writes the "Where methods fail" gallery's crops (images/gallery-*.png) and report.html
     (relative links only) and prints, on stdout, one recommendation per scene and light count,
     which of deferred and deferred-tree meets each error target cheaper, and the path of
     report.html.
docs/bench-results.md describes every field. Warnings go to stderr; a missing or malformed
results.json is a one-line error and exit status 1.
"""

from __future__ import annotations

import csv
import datetime as _dt
import html
import io
import json
import math
import os
import re
import sys
import urllib.parse
from pathlib import Path

PROG = "report"
SCHEMA_VERSION = 1
DEFAULT_TARGET = 0.05

# results.csv's columns come from its own header, or from results.json's "csv_columns" (which
# shadelab writes from the same table as the CSV): never from a copy kept here.
FLIP_COLUMNS = ["flip_mean", "flip_p99"]


class ReportError(Exception):
    """Fatal: reported as one line on stderr, exit status 1."""


_warned: set[str] = set()


def warn(message: str) -> None:
    if message not in _warned:  # e.g. one missing truth image used by several examples
        _warned.add(message)
        print(f"{PROG}: warning: {message}", file=sys.stderr)


# ----------------------------------------------------------------------------------------------
# Field access that survives nulls, NaN, wrong types and absent keys.


def num(value) -> float | None:
    """A finite float, or None for null, NaN, inf, booleans, strings and everything else."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    v = float(value)
    return v if math.isfinite(v) else None


def median(cfg: dict, key: str) -> float | None:
    """The median of a {"median", "min", "max"} field; a plain number is taken as the median."""
    v = cfg.get(key)
    if isinstance(v, dict):
        return num(v.get("median"))
    return num(v)


def lighting_time(cfg: dict) -> float | None:
    v = median(cfg, "lighting_ms")
    return v if v is not None else median(cfg, "forward_ms")


def text(value, default: str = "n/a") -> str:
    if value is None:
        return default
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and not math.isfinite(value):
        return default
    if isinstance(value, (list, tuple)):
        return ", ".join(text(v, default) for v in value)
    if isinstance(value, dict):
        return json.dumps(value, sort_keys=True)
    return str(value)


def fmt(value, digits: int = 3) -> str:
    """A number for people: 3 significant digits, no exponent for 1e-3 <= |v| < 1e5, 'n/a' if unknown."""
    v = num(value)
    if v is None:
        return "n/a" if not isinstance(value, str) else value
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e5:
        decimals = max(0, digits - 1 - int(math.floor(math.log10(a))))
        return f"{v:.{decimals}f}"
    return f"{v:.{digits - 1}e}"


def fmt_cutoff(value) -> str:
    v = num(value)
    return "n/a" if v is None else f"{v:g}"


def safe_name(identifier: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]", "_", identifier) or "configuration"


# ----------------------------------------------------------------------------------------------
# results.json


def load_json_object(path: Path, command: str, version_key: str, version: int) -> dict:
    """A JSON file shadelab wrote, read as hostile input: missing, unreadable, malformed, not an
    object or of another schema is a ReportError of one line naming the file."""
    if not path.is_file():
        raise ReportError(f"{path}: missing (run `{command}` first)")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as e:
        raise ReportError(f"{path}: cannot read ({e})") from None
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: malformed JSON ({e})") from None
    if not isinstance(data, dict):
        raise ReportError(f"{path}: malformed (the top level is not an object)")
    if data.get(version_key) != version:
        raise ReportError(f"{path}: malformed ({version_key} is {json.dumps(data.get(version_key))}, "
                          f"this report reads {version})")
    return data


def load_results(out_dir: Path) -> dict:
    path = out_dir / "results.json"
    data = load_json_object(path, "shadelab bench", "shadelab_bench", SCHEMA_VERSION)
    configs = data.get("configurations")
    if not isinstance(configs, list):
        raise ReportError(f"{path}: malformed (no configurations array)")
    if not configs:
        raise ReportError(f"{path}: no configurations to report")
    for k, cfg in enumerate(configs):
        if not isinstance(cfg, dict):
            raise ReportError(f"{path}: malformed (configurations[{k}] is not an object)")
    for key in ("machine", "parameters"):
        if data.get(key) is None:
            data[key] = {}
        elif not isinstance(data[key], dict):
            raise ReportError(f"{path}: malformed ({key} is not an object)")
    seen: dict[str, int] = {}
    for k, cfg in enumerate(configs):
        ident = cfg.get("id")
        if not isinstance(ident, str) or not ident:
            ident = f"configuration-{k}"
            warn(f"configurations[{k}] has no id; calling it {ident}")
        if ident in seen:
            warn(f"configurations[{k}]: id {ident!r} also used by configurations[{seen[ident]}]")
        seen.setdefault(ident, k)
        cfg["_id"] = ident
        cfg["_index"] = k
    return data


def finite_or_null(value):
    """results.json stays strict JSON: NaN and infinities become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: finite_or_null(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite_or_null(v) for v in value]
    return value


def write_atomically(path: Path, content: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(content, encoding="utf-8", newline="")
    os.replace(tmp, path)


def save_results(out_dir: Path, data: dict) -> None:
    clean = dict(data)
    clean["configurations"] = [{k: v for k, v in c.items() if not k.startswith("_")} for c in data["configurations"]]
    write_atomically(out_dir / "results.json", json.dumps(finite_or_null(clean), indent=2, allow_nan=False) + "\n")


# ----------------------------------------------------------------------------------------------
# results.csv


def csv_cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, (dict, list)):
        return json.dumps(value)
    return str(value)


def csv_value(cfg: dict, column: str) -> str:
    """A column from the configuration's JSON, flattened as shadelab does: `gbuffer_ms` is the
    median of gbuffer_ms, `total_ms_min` its min; also `key.sub` and `key_sub` in general."""
    if column in cfg:
        v = cfg[column]
        return csv_cell(v.get("median") if isinstance(v, dict) else v)
    for key, v in cfg.items():
        if isinstance(v, dict) and column.startswith(key) and len(column) > len(key) + 1 and column[len(key)] in "._/":
            sub = column[len(key) + 1:]
            if sub in v:
                return csv_cell(v[sub])
    return ""


def rewrite_csv(out_dir: Path, configs: list[dict], schema) -> None:
    path = out_dir / "results.csv"
    header: list[str] = []
    old_rows: list[dict] = []
    if path.is_file():
        try:
            with path.open(newline="", encoding="utf-8") as f:
                reader = csv.reader(f)
                header = next(reader, [])
                old_rows = [dict(zip(header, row)) for row in reader if row]
        except (OSError, UnicodeDecodeError, csv.Error) as e:
            warn(f"{path}: cannot read ({e}); writing it from results.json")
            header, old_rows = [], []
    else:
        warn(f"{path}: missing; writing it from results.json")
    if not header:
        if isinstance(schema, list) and schema and all(isinstance(c, str) for c in schema):
            header = list(schema)
        else:
            warn("results.json has no csv_columns; the CSV's columns follow the configurations' keys")
            keys = [k for c in configs for k in c if not k.startswith("_")]
            header = list(dict.fromkeys(keys))
    for column in FLIP_COLUMNS:
        if column not in header:
            header.append(column)

    # The old cells are kept as shadelab wrote them. Rows are matched by position when the counts
    # (and ids, if any) agree, else by an id that is unique on both sides; other rows come from JSON.
    has_id = "id" in header
    positional = len(old_rows) == len(configs) and (
        not has_id or all(row.get("id") == cfg.get("id") for row, cfg in zip(old_rows, configs)))
    by_id: dict[str, dict] = {}
    if has_id and not positional:
        old_ids = [row.get("id") for row in old_rows]
        new_ids = [cfg.get("id") for cfg in configs]
        by_id = {row["id"]: row for row in old_rows
                 if old_ids.count(row.get("id")) == 1 and new_ids.count(row.get("id")) == 1}

    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    for k, cfg in enumerate(configs):
        old = old_rows[k] if positional else by_id.get(cfg.get("id"))
        row = []
        for column in header:
            if column in FLIP_COLUMNS or old is None or column not in old:
                row.append(csv_value(cfg, column))
            else:
                row.append(old[column])
        writer.writerow(row)
    write_atomically(path, out.getvalue())


# ----------------------------------------------------------------------------------------------
# Images and FLIP


def resolve(out_dir: Path, rel) -> Path | None:
    if not isinstance(rel, str) or not rel:
        return None
    p = Path(rel)
    return p if p.is_absolute() else out_dir / p


def load_rgb(path: Path):
    """HxWx3 float32 in [0, 1] (sRGB as stored), or None with a warning."""
    import matplotlib.image as mpimg
    import numpy as np

    try:
        a = np.asarray(mpimg.imread(str(path)), dtype=np.float32)
    except Exception as e:  # missing, truncated, not an image
        warn(f"{path}: cannot read image ({e.__class__.__name__}: {e})")
        return None
    if a.dtype.kind in "ui":
        a = a / float(np.iinfo(a.dtype).max)
    if a.ndim == 2:
        a = np.repeat(a[:, :, None], 3, axis=2)
    elif a.ndim == 3 and a.shape[2] in (1, 2):
        a = np.repeat(a[:, :, :1], 3, axis=2)
    elif a.ndim == 3 and a.shape[2] >= 3:
        a = a[:, :, :3]
    else:
        warn(f"{path}: unexpected image shape {a.shape}")
        return None
    if a.size == 0:
        warn(f"{path}: empty image")
        return None
    return np.ascontiguousarray(np.clip(np.nan_to_num(a), 0.0, 1.0), dtype=np.float32)


def compute_flip(out_dir: Path, configs: list[dict]) -> dict:
    """Sets flip_mean / flip_p99 on every configuration (None where it cannot be computed),
    writes images/<id>_flip.png, and returns the FLIP parameters used (for the report)."""
    import flip_evaluator
    import matplotlib.pyplot as plt
    import numpy as np

    truths: dict[Path, object] = {}
    used_params: dict = {}
    written: set[str] = set()
    (out_dir / "images").mkdir(exist_ok=True)
    # A map left by an earlier run must not outlive the FLIP values it belonged to.
    for cfg in configs:
        stale = out_dir / "images" / f"{safe_name(cfg['_id'])}_flip.png"
        if stale.is_file():
            try:
                stale.unlink()
            except OSError:
                pass
    for cfg in configs:
        cfg["flip_mean"], cfg["flip_p99"] = None, None
        cfg["_flip_map"] = None
        ident = cfg["_id"]
        image_path = resolve(out_dir, cfg.get("image"))
        truth_path = resolve(out_dir, cfg.get("truth_image"))
        if image_path is None or truth_path is None:
            warn(f"{ident}: no {'image' if image_path is None else 'truth_image'} path; FLIP skipped")
            continue
        if not image_path.is_file() or not truth_path.is_file():
            missing = image_path if not image_path.is_file() else truth_path
            warn(f"{ident}: {missing} missing; FLIP skipped")
            continue
        if truth_path not in truths:
            truths[truth_path] = load_rgb(truth_path)
        truth = truths[truth_path]
        test = load_rgb(image_path)
        if truth is None or test is None:
            warn(f"{ident}: FLIP skipped")
            continue
        if truth.shape != test.shape:
            warn(f"{ident}: image {test.shape[1]}x{test.shape[0]} and truth {truth.shape[1]}x{truth.shape[0]} "
                 "differ in size; FLIP skipped")
            continue
        try:
            error_map, mean, params = flip_evaluator.evaluate(truth, test, "LDR", applyMagma=False)
        except Exception as e:
            warn(f"{ident}: FLIP failed ({e.__class__.__name__}: {str(e).splitlines()[0] if str(e) else ''}); skipped")
            continue
        error_map = np.asarray(error_map, dtype=np.float64).reshape(test.shape[0], test.shape[1])
        used_params = dict(params) if isinstance(params, dict) else used_params
        mean_v, p99_v = num(float(mean)), num(float(np.percentile(error_map, 99)))
        cfg["flip_mean"] = None if mean_v is None else float(f"{mean_v:.6g}")
        cfg["flip_p99"] = None if p99_v is None else float(f"{p99_v:.6g}")
        name = safe_name(ident)
        while name in written:
            name += "_"
        written.add(name)
        rel = f"images/{name}_flip.png"
        try:
            plt.imsave(out_dir / rel, error_map, cmap="magma", vmin=0.0, vmax=1.0)
            cfg["_flip_map"] = rel
        except OSError as e:
            warn(f"{out_dir / rel}: cannot write ({e})")
    return used_params


# ----------------------------------------------------------------------------------------------
# Selections shared by the charts, the table and the recommendations


def method_order(data: dict, configs: list[dict]) -> list[str]:
    listed = data["parameters"].get("methods")
    order = [m for m in listed if isinstance(m, str)] if isinstance(listed, list) else []
    for c in configs:
        m = text(c.get("method"), "?")
        if m not in order:
            order.append(m)
    return [m for m in order if any(text(c.get("method"), "?") == m for c in configs)]


def method_of(cfg: dict) -> str:
    return text(cfg.get("method"), "?")


def sort_key(cfg: dict, methods: list[str]):
    def n(v):
        x = num(v)
        return (x is None, x if x is not None else 0.0)

    m = method_of(cfg)
    return (scene_of(cfg), n(cfg.get("lights")), methods.index(m) if m in methods else len(methods), n(cfg.get("tessellation")),
            n(cfg.get("cutoff")), text(cfg.get("gbuffer_precision"), ""), cfg["_index"])


def scene_of(cfg: dict) -> str:
    return text(cfg.get("scene"), "")


def scene_order(configs: list[dict]) -> list[str]:
    return list(dict.fromkeys(scene_of(c) for c in configs))


def group_key(cfg: dict) -> tuple:
    """Rows are compared within a scene and a light count: each has its own truth and costs."""
    return (scene_of(cfg), num(cfg.get("lights")))


def light_groups(configs: list[dict]) -> list:
    order = scene_order(configs)
    keys = {group_key(c) for c in configs}
    return sorted(keys, key=lambda k: (order.index(k[0]), k[1] is None, k[1] or 0.0))


def lights_label(key) -> str:
    scene, lights = key if isinstance(key, tuple) else ("", key)
    if lights is None:
        label = "unknown light count"
    else:
        n = int(lights) if float(lights).is_integer() else lights
        label = f"{n} light" + ("" if n == 1 else "s")
    return f"{scene}, {label}" if scene else label


def reference_precision(configs: list[dict]):
    """fp32 where a method has it, else the precision most of its configurations use."""
    values = [c.get("gbuffer_precision") for c in configs]
    if "fp32" in values:
        return "fp32"
    return max(set(map(str, values)), key=lambda v: [str(x) for x in values].count(v)) if values else None


def error_metric(configs: list[dict]) -> tuple[str, str]:
    if any(num(c.get("flip_mean")) is not None for c in configs):
        return "flip_mean", "FLIP mean error (LDR, default ppd)"
    return "rmse", "RMSE, relative to the ground-truth peak"


def pareto(points: list[tuple[float, float, dict]]) -> list[tuple[float, float, dict]]:
    """The points no other point beats in both time and error (lower is better), by time."""
    front = []
    for t, e, c in points:
        dominated = any(t2 <= t and e2 <= e and (t2 < t or e2 < e) for t2, e2, _ in points)
        if not dominated:
            front.append((t, e, c))
    return sorted(front, key=lambda p: (p[0], p[1]))


def describe(cfg: dict, configs: list[dict], with_method: bool = True, note: bool = True) -> str:
    """'deferred at tessellation 32, cutoff 0.01': the parameters that vary within its method (and
    with `note`, a deferred-tree row's fall-back, fallback_note)."""
    m = method_of(cfg)
    same = [c for c in configs if method_of(c) == m]
    parts = [f"tessellation {text(cfg.get('tessellation'))}"]
    cutoffs = {num(c.get("cutoff")) for c in same}
    if len(cutoffs) > 1 or (num(cfg.get("cutoff")) or 0) != 0:
        parts.append(f"cutoff {fmt_cutoff(cfg.get('cutoff'))}")
    if len({text(c.get("gbuffer_precision")) for c in same}) > 1:
        parts.append(text(cfg.get("gbuffer_precision")))
    return (f"{m} at " if with_method else "") + ", ".join(parts) + (fallback_note(cfg) if note else "")


def fallback_note(cfg: dict) -> str:
    """' (every light exactly, by deferred-naive's passes)' for a deferred-tree row that fell back
    to another method's passes (docs/methods.md, "When deferred-tree falls back"), whose time is
    theirs within the machine's noise; '' for a cut and the other methods."""
    shading = {"every-light": "every light exactly, by deferred-naive's passes",
               "culled-lists": "the culled lists, exact, by deferred's passes"}.get(cfg.get("tree_shading"))
    return f" ({shading})" if shading else ""


# The two approximations of the exact lighting, each a curve over its own parameter.
CURVES = {"deferred": ("cutoff", "cutoff"), "deferred-tree": ("tree_error", "E")}


def approximation_time(cfg: dict) -> float | None:
    """What deferred and deferred-tree pay a frame: G-buffer + culling or light cut + lighting."""
    if median(cfg, "lighting_ms") is None:
        return None
    return sum(v for v in (median(cfg, k) for k in ("gbuffer_ms", "culling_ms", "light_cut_ms", "lighting_ms"))
               if v is not None)


def curves(group: list[dict]) -> dict:
    """(method, tessellation) -> [(parameter, cfg)] by parameter, for deferred and deferred-tree at
    the origin with an fp32 G-buffer (the precision study is not a curve)."""
    out: dict = {}
    for c in group:
        m = method_of(c)
        if m not in CURVES or (num(c.get("offset")) or 0) != 0 or c.get("gbuffer_precision") not in ("fp32", None):
            continue
        v = num(c.get(CURVES[m][0]))
        if v is not None:
            out.setdefault((m, num(c.get("tessellation"))), []).append((v, c))
    return {k: sorted(v, key=lambda p: p[0]) for k, v in out.items()}


def approximation_recommendations(configs: list[dict]) -> list[str]:
    """Per scene and light count with both curves: for each error target (the E values swept) on
    the max relative error against the exact lighting, which of the two is cheaper."""
    lines = []
    for key in light_groups(configs):
        group = [c for c in configs if group_key(c) == key]
        rows = [c for pts in curves(group).values() for _, c in pts
                if num(c.get("max_relative_vs_exact")) is not None and approximation_time(c) is not None]
        tree = [c for c in rows if method_of(c) == "deferred-tree"]
        cut = [c for c in rows if method_of(c) == "deferred"]
        if not tree or not cut:
            continue
        for target in sorted({num(c.get("tree_error")) for c in tree} - {None}):
            best = {}
            for m, same in (("deferred-tree", tree), ("deferred", cut)):
                ok = [c for c in same if c["max_relative_vs_exact"] <= target]
                if ok:
                    best[m] = min(ok, key=approximation_time)

            def say(c):
                m = method_of(c)
                field, name = CURVES[m]
                return (f"{m} at {name} {fmt_cutoff(c.get(field))}{fallback_note(c)} ({fmt(approximation_time(c))} ms, "
                        f"measured {fmt(c.get('max_relative_vs_exact'))})")

            head = f"max relative error <= {target:g} against the exact lighting at {lights_label(key)}:"
            if len(best) == 2:
                win, other = sorted(best.values(), key=approximation_time)
                ratio = approximation_time(other) / max(approximation_time(win), 1e-9)
                lines.append(f"{head} {say(win)}, {ratio:.1f}x faster than {say(other)}")
            elif best:
                only = next(iter(best.values()))
                lines.append(f"{head} {say(only)}; no {'deferred' if method_of(only) != 'deferred' else 'deferred-tree'} "
                             "configuration reaches it")
            else:
                lines.append(f"{head} neither deferred nor deferred-tree reaches it")
    return lines


def recommendations(data: dict, configs: list[dict]) -> list[str]:
    target = num(data["parameters"].get("error_target_flip"))
    if target is None:
        warn(f"parameters.error_target_flip missing or not a number; using {DEFAULT_TARGET}")
        target = DEFAULT_TARGET
    lines = []
    for lights in light_groups(configs):
        group = [c for c in configs if group_key(c) == lights]
        head = f"FLIP <= {target:g} at {lights_label(lights)}:"
        with_flip = [c for c in group if num(c.get("flip_mean")) is not None]
        if not with_flip:
            lines.append(f"{head} no recommendation, no configuration has a FLIP value (images missing?)")
            continue
        qualifying = [c for c in with_flip if c["flip_mean"] <= target]
        timed = [c for c in qualifying if median(c, "total_ms") is not None]
        if not qualifying:
            best = min(with_flip, key=lambda c: c["flip_mean"])
            lines.append(f"{head} nothing qualifies; the lowest FLIP is {fmt(best['flip_mean'])} "
                         f"({describe(best, configs)})")
            continue
        if not timed:
            lines.append(f"{head} {len(qualifying)} configuration(s) qualify but none has a total_ms median")
            continue
        win = min(timed, key=lambda c: (median(c, "total_ms"), c["flip_mean"]))
        win_ms = median(win, "total_ms")
        line = f"{head} {describe(win, configs)} ({fmt(win_ms)} ms, FLIP {fmt(win['flip_mean'])})"
        deferred_all = [c for c in group if method_of(c) == "deferred"]
        deferred_ok = [c for c in timed if method_of(c) == "deferred"]
        if method_of(win) == "deferred":
            line += ", the cheapest qualifying deferred configuration"
        elif deferred_ok:
            ref = min(deferred_ok, key=lambda c: (median(c, "total_ms"), c["flip_mean"]))
            ref_ms = median(ref, "total_ms")
            if win_ms > 0:
                ratio = ref_ms / win_ms
                line += (f", {ratio:.1f}x faster than deferred at its cheapest qualifying configuration "
                         f"({describe(ref, configs, with_method=False)}: {fmt(ref_ms)} ms, FLIP {fmt(ref['flip_mean'])})")
        elif deferred_all:
            line += "; no deferred configuration qualifies"
        else:
            line += "; no deferred configuration at this light count to compare with"
        lines.append(line)
    return lines


# ----------------------------------------------------------------------------------------------
# Charts


def chart_style():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({
        "figure.dpi": 100, "savefig.dpi": 150, "font.size": 9, "axes.titlesize": 10, "axes.labelsize": 9,
        "legend.fontsize": 8, "axes.grid": True, "grid.alpha": 0.3, "svg.hashsalt": "shadelab",
        "axes.spines.top": False, "axes.spines.right": False,
    })
    return plt


MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">"]
LINESTYLES = ["-", "--", ":", "-."]


def method_style(methods: list[str], m: str) -> dict:
    import matplotlib

    k = methods.index(m) if m in methods else len(methods)
    return {"color": matplotlib.colormaps["tab10"](k % 10), "marker": MARKERS[k % len(MARKERS)]}


def line_style(methods: list[str], m: str) -> dict:
    """For line charts: hollow markers, larger for earlier methods, so series that coincide
    (deferred-naive and deferred at cutoff 0 render the same image) both stay visible."""
    st = method_style(methods, m)
    k = methods.index(m) if m in methods else len(methods)
    return {"color": st["color"], "marker": st["marker"], "markerfacecolor": "white",
            "markersize": max(4.0, 9.0 - 1.5 * k), "markeredgewidth": 1.4, "lw": max(0.9, 2.2 - 0.4 * k)}


def set_scale(ax, axis: str, values: list[float], base: int = 10, ticks: list[float] | None = None) -> None:
    """Log scale when every value is positive and they span at least a decade (base 2: 8x)."""
    import matplotlib.ticker as mticker

    positive = [v for v in values if v is not None]
    span = 8 if base == 2 else 10
    log = bool(positive) and min(positive) > 0 and max(positive) / min(positive) >= span
    target = ax.xaxis if axis == "x" else ax.yaxis
    if log:
        (ax.set_xscale if axis == "x" else ax.set_yscale)("log", base=base)
        if base == 10 and not ticks:
            # 1, 2, 5 steps with plain labels: easier to read than bare powers of ten
            decades = math.log10(max(positive) / min(positive))
            subs = (1.0, 2.0, 5.0) if decades < 4 else (1.0,)
            target.set_major_locator(mticker.LogLocator(base=10, subs=subs))
            target.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"{v:g}"))
            target.set_minor_formatter(mticker.NullFormatter())
    elif positive and min(positive) >= 0 and not ticks:
        # times and errors: a linear axis starts at zero, so a lone point does not look like a trend
        if axis == "x":
            ax.set_xlim(left=0)
        else:
            ax.set_ylim(bottom=0)
    if ticks:
        setter = ax.set_xticks if axis == "x" else ax.set_yticks
        setter(sorted(set(ticks)))
        target.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"{v:g}"))
        target.set_minor_locator(mticker.NullLocator())


def panel_grid(plt, count: int, width: float = 4.6, height: float = 3.5):
    cols = 2 if count == 4 else min(count, 3)
    rows = math.ceil(count / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows + 0.9), squeeze=False,
                             layout="constrained")
    flat = list(axes.flat)
    for ax in flat[count:]:
        ax.set_visible(False)
    return fig, flat[:count]


def suptitle(fig, title: str) -> None:
    """The figure title, wrapped to the figure's width (about 14 characters an inch at 10 pt)."""
    import textwrap

    width = max(30, int(fig.get_figwidth() * 14))
    fig.suptitle("\n".join(textwrap.fill(part, width) for part in title.split("\n")))


def no_data(ax, message: str) -> None:
    ax.text(0.5, 0.5, message, ha="center", va="center", transform=ax.transAxes, wrap=True, color="0.4")
    ax.set_xticks([])
    ax.set_yticks([])


def finish(plt, fig, out_dir: Path, name: str, legend_handles) -> list[str]:
    if legend_handles:
        handles, labels = zip(*legend_handles)
        # As many columns as fit the figure's width (8 pt text: ~4.8 pt a character, ~45 pt of
        # marker and padding an entry), then balanced over the rows that needs.
        entry_pt = 45 + 4.8 * max(len(label) for label in labels)
        fit = max(1, min(len(labels), int(fig.get_figwidth() * 72 / entry_pt)))
        rows = math.ceil(len(labels) / fit)
        fig.legend(handles, labels, loc="outside lower center", ncol=math.ceil(len(labels) / rows), frameon=False)
    charts = out_dir / "charts"
    charts.mkdir(exist_ok=True)
    fig.savefig(charts / f"{name}.png")
    fig.savefig(charts / f"{name}.svg", metadata={"Date": None})
    plt.close(fig)
    return [f"charts/{name}.png", f"charts/{name}.svg"]


def collect_legend(axes) -> list:
    seen: dict[str, object] = {}
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(label, h)
    return [(h, label) for label, h in seen.items()]


def exact_groups(configs: list[dict]) -> list:
    """The (scene, lights) groups whose approximations were measured against the exact image."""
    return [k for k in light_groups(configs)
            if any(num(c.get("max_relative_vs_exact")) is not None for c in configs if group_key(c) == k)]


def chart_speed_vs_accuracy(plt, out_dir: Path, data: dict, configs: list[dict], methods: list[str]) -> dict | None:
    """Per scene and light count measured against the exact image: the time each configuration
    pays (G-buffer + culling or light cut + lighting) against its error, the largest per-pixel
    relative one (top) and FLIP (bottom), with deferred-tree's proven bound beside its measured
    error and the Pareto front of the measured points."""
    import matplotlib.ticker as mticker

    groups = exact_groups(configs)
    if not groups:
        return None
    target = num(data["parameters"].get("error_target_flip"))
    target = DEFAULT_TARGET if target is None else target
    cols = len(groups)
    fig, axes = plt.subplots(2, cols, figsize=(5.2 * cols, 8.2), squeeze=False, layout="constrained")
    fronts = {}
    for k, key in enumerate(groups):
        group = [c for c in configs if group_key(c) == key and approximation_time(c) is not None]
        exact = [c for c in group if method_of(c) == "deferred-naive" and (num(c.get("cutoff")) or 0) == 0]
        for row, (metric, label) in enumerate((("max_relative_vs_exact", "max per-pixel relative error vs exact"),
                                              ("flip_mean", "FLIP mean vs ground truth"))):
            ax = axes[row][k]
            ax.set_title(lights_label(key), fontsize=9)
            points = [(approximation_time(c), num(c.get(metric)), c) for c in group]
            # deferred-naive is the exact image: no error of its own against it (a line below), but
            # a FLIP against the ground truth like every other method.
            points = [p for p in points if p[1] is not None and p[1] > 0 and (row == 1 or method_of(p[2]) != "deferred-naive")]
            ys = [p[1] for p in points]
            for m in methods:
                pts = [p for p in points if method_of(p[2]) == m]
                if not pts:
                    continue
                st = method_style(methods, m)
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=30, color=st["color"], marker=st["marker"],
                           label=m, zorder=3)
                if m == "deferred-tree" and row == 0:
                    bounds = [(p[0], num(p[2].get("error_bound_max")), p) for p in pts]
                    bounds = [b for b in bounds if b[1] is not None and b[1] > 0]
                    labelled = set()
                    for x, b, (_, y, c) in bounds:
                        ax.plot([x, x], [y, b], color=st["color"], lw=0.8, ls=":", zorder=2)
                        tag = f"E {num(c.get('tree_error')):g}"
                        if tag in labelled:  # one label per E: tessellations share it
                            continue
                        labelled.add(tag)
                        ax.annotate(tag, (x, b), fontsize=6, color="0.3", xytext=(4, 0), textcoords="offset points",
                                    va="center")
                    ax.scatter([b[0] for b in bounds], [b[1] for b in bounds], s=36, facecolors="none",
                               edgecolors=st["color"], marker=st["marker"], label="deferred-tree: proven bound",
                               zorder=3)
                    ys += [b[1] for b in bounds]
            if exact:
                t = approximation_time(exact[0])
                ax.axvline(t, color="0.4", lw=0.9, ls="--", label="deferred-naive (the exact image)", zorder=1)
            if row == 1:
                ax.axhline(target, color="tab:green", lw=0.9, ls=":", label=f"target FLIP {target:g}", zorder=1)
                ys.append(target)
            front = pareto(points)
            if front:
                fronts.setdefault(key, {})[metric] = [c for _, _, c in front]
                ax.plot([p[0] for p in front], [p[1] for p in front], color="black", lw=0.8, ls="--", marker="o",
                        markersize=9, markerfacecolor="none", markeredgewidth=0.8, label="Pareto front", zorder=2)
            xs = [p[0] for p in points] + ([approximation_time(exact[0])] if exact else [])
            if not points:
                no_data(ax, f"no configuration with {metric}")
                continue
            ax.set_xscale("log")
            ax.set_yscale("log")
            for axis in (ax.xaxis, ax.yaxis):
                axis.set_major_locator(mticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
                axis.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"{v:g}"))
                axis.set_minor_formatter(mticker.NullFormatter())
            ax.set_xlim(min(xs) / 1.5, max(xs) * 1.5)
            ax.set_ylim(min(ys) / 3, max(ys) * 3)
            ax.set_xlabel("G-buffer + culling or light cut + lighting, median (ms)")
            ax.set_ylabel(label)
    suptitle(fig, "Time against error (lower left is better); hollow: deferred-tree's proven bound")
    files = finish(plt, fig, out_dir, "speed_vs_accuracy", collect_legend(list(axes.flat)))
    return {"files": files, "fronts": fronts}


def chart_time_vs_error(plt, out_dir: Path, data: dict, configs: list[dict], methods: list[str]) -> dict:
    metric, metric_label = error_metric(configs)
    target = num(data["parameters"].get("error_target_flip"))
    target = DEFAULT_TARGET if target is None else target
    groups = light_groups(configs)
    fig, axes = panel_grid(plt, len(groups))
    fronts = {}
    skipped = 0
    for ax, lights in zip(axes, groups):
        group = [c for c in configs if group_key(c) == lights]
        points = [(median(c, "total_ms"), num(c.get(metric)), c) for c in group]
        skipped += sum(1 for t, e, _ in points if t is None or e is None)
        points = [p for p in points if p[0] is not None and p[1] is not None]
        ax.set_title(lights_label(lights))
        if not points:
            no_data(ax, f"no configuration has both total_ms and {metric}")
            continue
        for m in methods:
            pts = [p for p in points if method_of(p[2]) == m]
            if pts:
                st = method_style(methods, m)
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=28, color=st["color"], marker=st["marker"],
                           label=m, zorder=3, alpha=0.9)
        # deferred over its cutoff, deferred-tree over E: one line each (per tessellation).
        for (m, _), pts in curves(group).items():
            xy = [(median(c, "total_ms"), num(c.get(metric)), v) for v, c in pts]
            xy = [p for p in xy if p[0] is not None and p[1] is not None]
            if len(xy) > 1:
                ax.plot([p[0] for p in xy], [p[1] for p in xy], color=method_style(methods, m)["color"], lw=0.8,
                        alpha=0.7, zorder=2)
                for x, y, v in xy:
                    ax.annotate(f"{CURVES[m][1]} {v:g}", (x, y), fontsize=6, color="0.3", xytext=(3, 3),
                                textcoords="offset points")
        front = pareto(points)
        fronts[lights] = [c for _, _, c in front]
        ax.plot([p[0] for p in front], [p[1] for p in front], color="black", lw=1, ls="--", zorder=2,
                marker="o", markersize=10, markerfacecolor="none", markeredgewidth=1, label="Pareto front")
        if metric == "flip_mean":
            ax.axhline(target, color="tab:green", lw=1, ls=":", label=f"target FLIP {target:g}", zorder=1)
        set_scale(ax, "x", [p[0] for p in points])
        set_scale(ax, "y", [p[1] for p in points] + ([target] if metric == "flip_mean" else []))
        ax.set_xlabel("total frame time, median (ms)")
        ax.set_ylabel(metric_label)
    suptitle(fig, "Frame time against image error (lower left is better)")
    if skipped:
        warn(f"time_vs_error: {skipped} configuration(s) without total_ms or {metric} left out")
    files = finish(plt, fig, out_dir, "time_vs_error", collect_legend(axes))
    return {"files": files, "metric": metric, "fronts": fronts, "skipped": skipped}


def chart_lighting_vs_lights(plt, out_dir: Path, configs: list[dict], methods: list[str]) -> dict:
    scenes = scene_order(configs)
    fig, axes = panel_grid(plt, len(scenes), width=6.4 if len(scenes) == 1 else 4.6,
                           height=4.2 if len(scenes) == 1 else 3.5)
    tess_used, precisions = set(), set()
    for ax, scene in zip(axes, scenes):
        xs, ys = [], []
        if scene:
            ax.set_title(scene)
        for m in methods:
            same = [c for c in configs if scene_of(c) == scene and method_of(c) == m and lighting_time(c) is not None
                    and num(c.get("lights")) is not None and (num(c.get("offset")) or 0) == 0]
            if not same:
                continue
            prec = reference_precision(same)
            same = [c for c in same if str(c.get("gbuffer_precision")) == str(prec)]
            if prec not in (None, "None"):
                precisions.add(text(prec))
            # one line per cutoff for deferred, per E for deferred-tree
            field, name = CURVES.get(m, ("cutoff", "cutoff"))
            values = sorted({num(c.get(field)) for c in same}, key=lambda v: (v is None, v or 0.0))
            st = line_style(methods, m)
            for k, value in enumerate(values):
                series = {}
                for c in same:
                    if num(c.get(field)) != value:
                        continue
                    lights = num(c.get("lights"))
                    t = num(c.get("tessellation"))
                    best = series.get(lights)
                    if best is None or (t or -1) > (num(best.get("tessellation")) or -1):
                        series[lights] = c  # the finest tessellation at each light count
                pts = sorted((lights, lighting_time(c)) for lights, c in series.items())
                tess_used.update(text(c.get("tessellation")) for c in series.values())
                label = m if len(values) == 1 and not value else f"{m}, {name} {fmt_cutoff(value)}"
                ax.plot([p[0] for p in pts], [p[1] for p in pts], ls=LINESTYLES[k % len(LINESTYLES)], label=label, **st)
                xs += [p[0] for p in pts]
                ys += [p[1] for p in pts]
        if not xs:
            no_data(ax, "no configuration has a lighting or forward pass time")
            continue
        set_scale(ax, "x", xs, base=2, ticks=xs)
        set_scale(ax, "y", ys)
        ax.set_xlabel("point lights")
        ax.set_ylabel("lighting pass time, median (ms)\n(forward pass for forward methods)")
    detail = f"tessellation {next(iter(tess_used))}" if len(tess_used) == 1 else "finest tessellation of each series"
    prec_note = f"; {', '.join(sorted(precisions))} G-buffer" if precisions else ""
    suptitle(fig, f"Lighting time against light count ({detail}{prec_note}; "
             "one line per cutoff for deferred, per E for deferred-tree)")
    files = finish(plt, fig, out_dir, "lighting_vs_lights", collect_legend(axes))
    return {"files": files}


def chart_tree_vs_cutoff(plt, out_dir: Path, configs: list[dict], methods: list[str]) -> dict | None:
    """deferred over cutoff and deferred-tree over E, against the exact lighting on the same
    G-buffer: time (G-buffer + culling or light cut + lighting) against RMSE (top) and max
    relative error (bottom), one column per scene and light count that has both."""
    keys = []
    for key in light_groups(configs):
        methods_here = {m for (m, _) in curves([c for c in configs if group_key(c) == key])}
        if "deferred-tree" in methods_here:
            keys.append(key)
    if not keys:
        return None
    fig, axes = plt.subplots(2, len(keys), figsize=(4.6 * len(keys), 7.0 + 0.9), squeeze=False, layout="constrained")
    for col, key in enumerate(keys):
        group = [c for c in configs if group_key(c) == key]
        for row, (field, label) in enumerate((("rmse_vs_exact", "RMSE against the exact lighting"),
                                              ("max_relative_vs_exact", "max relative error against the exact lighting"))):
            ax = axes[row][col]
            xs, ys = [], []
            for (m, t), pts in sorted(curves(group).items(), key=lambda kv: (methods.index(kv[0][0]) if kv[0][0] in methods else 99, kv[0][1] or 0)):
                xy = [(approximation_time(c), num(c.get(field)), v) for v, c in pts]
                xy = [p for p in xy if p[0] is not None and p[1] is not None]
                if not xy:
                    continue
                st = method_style(methods, m)
                name = CURVES[m][1]
                ax.plot([p[0] for p in xy], [p[1] for p in xy], color=st["color"], marker=st["marker"], lw=1.2,
                        label=f"{m} over {name}")
                for x, y, v in xy:
                    ax.annotate(f"{name} {v:g}", (x, y), fontsize=6.5, color="0.3", xytext=(3, 3), textcoords="offset points")
                xs += [p[0] for p in xy]
                ys += [p[1] for p in xy]
            if row == 0:
                ax.set_title(lights_label(key))
            if not xs:
                no_data(ax, f"no configuration has {field}")
                continue
            # a zero error (cutoff 0 is exact) cannot sit on a log axis: floor it for the scale
            set_scale(ax, "x", xs)
            positive = [y for y in ys if y > 0]
            if positive and max(positive) / min(positive) >= 10:
                ax.set_yscale("symlog", linthresh=min(positive))
            ax.set_ylim(bottom=0)
            ax.set_xlabel("G-buffer + culling or light cut + lighting, median (ms)")
            ax.set_ylabel(label)
    suptitle(fig, "deferred over its cutoff and deferred-tree over E, against deferred-naive at cutoff 0 on the same "
             "G-buffer (lower left is better)")
    files = finish(plt, fig, out_dir, "tree_vs_cutoff", collect_legend(list(axes.flat)))
    return {"files": files}


def chart_error_vs_tessellation(plt, out_dir: Path, configs: list[dict], methods: list[str]) -> dict:
    groups = light_groups(configs)
    fig, axes = panel_grid(plt, len(groups))
    cut_note = set()
    for ax, lights in zip(axes, groups):
        group = [c for c in configs if group_key(c) == lights]
        ax.set_title(lights_label(lights))
        xs, ys = [], []
        for m in methods:
            same = [c for c in group if method_of(c) == m and num(c.get("rmse")) is not None
                    and num(c.get("tessellation")) is not None]
            if not same:
                continue
            prec = reference_precision(same)
            same = [c for c in same if str(c.get("gbuffer_precision")) == str(prec)]
            same = [c for c in same if (num(c.get("offset")) or 0) == 0]
            cut = min((num(c.get("cutoff")) for c in same), key=lambda v: (v is None, v or 0.0))
            cut_note.add(fmt_cutoff(cut))
            same = [c for c in same if num(c.get("cutoff")) == cut]
            if m == "deferred-tree":  # its lowest E, as the others' lowest cutoff
                e = min(num(c.get("tree_error")) or 0.0 for c in same)
                same = [c for c in same if (num(c.get("tree_error")) or 0.0) == e]
            pts = sorted((num(c.get("tessellation")), num(c.get("rmse"))) for c in same)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=m, **line_style(methods, m))
            xs += [p[0] for p in pts]
            ys += [p[1] for p in pts]
        if not xs:
            no_data(ax, "no configuration has rmse and tessellation")
            continue
        set_scale(ax, "x", xs, base=2, ticks=xs)
        set_scale(ax, "y", ys)
        ax.set_xlabel("tessellation (sphere segments, plane quads per edge)")
        ax.set_ylabel("RMSE, relative to the ground-truth peak")
    cuts = ", ".join(sorted(cut_note)) or "n/a"
    suptitle(fig, f"Image error against tessellation (each method at its lowest cutoff: {cuts}; "
             "fp32 G-buffer where run)")
    files = finish(plt, fig, out_dir, "error_vs_tessellation", collect_legend(axes))
    return {"files": files}


# ----------------------------------------------------------------------------------------------
# report.html

CSS = """
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:1.5em auto;max-width:1500px;padding:0 1em;color:#222}
h1{margin-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;font-size:12.5px}
td,th{border:1px solid #ddd;padding:3px 7px}td{white-space:nowrap}
.scroll{overflow-x:auto;max-width:100%}th{background:#f4f4f4;position:sticky;top:0}
table.kv th{text-align:left;position:static}
table.results td.n{text-align:right;font-variant-numeric:tabular-nums}
table.results th{cursor:pointer;user-select:none}
table.results tr:nth-child(even){background:#fafafa}
td.ok{background:#e3f5e1}td.na{color:#999}
tr.group td{border-top:2px solid #999}
figure{margin:1em 0}figcaption{color:#555;font-size:13px;max-width:1000px}
img.chart{max-width:100%;border:1px solid #eee}
.examples{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
.examples figure{margin:0}
.examples img{width:320px;image-rendering:pixelated;border:1px solid #ddd}
.gallery img{width:192px}.gallery figure{max-width:200px}img.scale{width:420px;vertical-align:middle}
.missing{width:320px;height:180px;display:flex;align-items:center;justify-content:center;background:#f4f4f4;color:#999;border:1px dashed #ccc}
ul.rec li{margin:.3em 0}
table.rec th,table.scenes th{position:static;text-align:left}table.scenes td{white-space:normal}
code{background:#f4f4f4;padding:0 3px}
"""

SORT_JS = """
document.querySelectorAll('table.results th').forEach(function(th, col){
  th.title = 'click to sort';
  th.addEventListener('click', function(){
    var tbody = th.closest('table').tBodies[0];
    var rows = Array.from(tbody.rows);
    var asc = th.dataset.dir !== 'asc';
    th.closest('tr').querySelectorAll('th').forEach(function(h){ delete h.dataset.dir; });
    th.dataset.dir = asc ? 'asc' : 'desc';
    function key(r){ var c = r.cells[col]; var v = c.dataset.v;
      if (v === undefined) return c.textContent; return v === '' ? null : parseFloat(v); }
    rows.sort(function(a, b){
      var x = key(a), y = key(b);
      if (x === null) return y === null ? 0 : 1;
      if (y === null) return -1;
      var d = (typeof x === 'number' && typeof y === 'number') ? x - y : String(x).localeCompare(String(y));
      return asc ? d : -d;
    });
    rows.forEach(function(r){ r.classList.remove('group'); tbody.appendChild(r); });
  });
});
"""


def esc(value) -> str:
    return html.escape(text(value), quote=True)


def href(out_dir: Path, path: Path | str) -> str:
    p = Path(path)
    if p.is_absolute():
        try:
            p = Path(os.path.relpath(p, out_dir))
        except ValueError:
            pass
    return urllib.parse.quote(p.as_posix())


def parameters_table(params: dict) -> str:
    """The sweep's parameters: the scalars as rows, the scenes as a table of their own."""
    scalars = {k: v for k, v in params.items() if k != "scenes"}
    scenes = params.get("scenes") if isinstance(params.get("scenes"), list) else []
    scenes = [s for s in scenes if isinstance(s, dict)]
    keys = []
    for sc in scenes:
        keys += [k for k in sc if k not in keys]

    def cell(v) -> str:
        if isinstance(v, list):
            return ", ".join(text(x) for x in v)
        return text(v, "—") if v is not None else "—"

    head = "".join(f"<th>{esc(k)}</th>" for k in keys)
    rows = "".join("<tr>" + "".join(f"<td>{esc(cell(sc.get(k)))}</td>" for k in keys) + "</tr>" for sc in scenes)
    table = f'<table class="scenes"><tr>{head}</tr>{rows}</table>' if scenes else ""
    return kv_table(scalars) + (f"<h3>Scenes</h3>{table}" if table else "")


def recommendation_tables(data: dict, configs: list[dict]) -> str:
    """Per scene and light count, one table: for each target (FLIP, and the max relative error at
    each E swept), the cheapest configuration that meets it, its time, its speed-up over
    deferred-naive and its measured errors."""
    target = num(data["parameters"].get("error_target_flip"))
    target = DEFAULT_TARGET if target is None else target
    out = []
    for key in light_groups(configs):
        group = [c for c in configs if group_key(c) == key and approximation_time(c) is not None]
        if not group:
            continue
        naive = [c for c in group if method_of(c) == "deferred-naive" and (num(c.get("cutoff")) or 0) == 0]

        def naive_ms(c):
            """deferred-naive's time at c's tessellation (the same G-buffer), else its first row's."""
            same = [n for n in naive if num(n.get("tessellation")) == num(c.get("tessellation"))] or naive
            return approximation_time(same[0]) if same else None
        targets = [("FLIP", "flip_mean", target)]
        targets += [("max relative", "max_relative_vs_exact", e)
                    for e in sorted({num(c.get("tree_error")) for c in group} - {None}) if e > 0]
        rows = []
        for name, field, value in targets:
            ok = [c for c in group if num(c.get(field)) is not None and c[field] <= value]
            if field == "max_relative_vs_exact":
                ok += [c for c in naive if c not in ok]  # the exact image meets every such target
            if not ok:
                rows.append(f"<tr><td>{esc(name)} ≤ {value:g}</td><td colspan=\"5\">nothing meets it</td></tr>")
                continue
            win = min(ok, key=approximation_time)
            setting = describe(win, configs, with_method=False, note=False)
            if method_of(win) == "deferred-tree":
                setting += f", E {num(win.get('tree_error')):g}"
                setting += fallback_note(win)
            t = approximation_time(win)
            base = naive_ms(win)
            speed = f"{base / t:.1f}x" if base and t and t > 0 else "n/a"
            relative = "exact" if win in naive else fmt(win.get("max_relative_vs_exact"))
            rows.append(f"<tr><td>{esc(name)} ≤ {value:g}</td><td>{esc(method_of(win))}</td><td>{esc(setting)}</td>"
                        f"<td>{esc(fmt(t))}</td><td>{esc(speed)}</td>"
                        f"<td>{esc(relative)} / {esc(fmt(win.get('flip_mean')))}</td></tr>")
        out.append(f"<h3>{esc(lights_label(key))}</h3><table class=\"rec\"><tr><th>target</th><th>method</th>"
                   "<th>setting</th><th>time (ms)</th><th>speed-up over deferred-naive (same tessellation)</th>"
                   "<th>measured max relative / FLIP</th></tr>" + "".join(rows) + "</table>")
    return "".join(out) or "<p>No configuration has its lighting timed.</p>"


def kv_table(d: dict) -> str:
    if not d:
        return "<p>n/a</p>"
    rows = "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in d.items())
    return f'<table class="kv">{rows}</table>'


def img_or_missing(out_dir: Path, rel, caption: str) -> str:
    path = resolve(out_dir, rel)
    if path is None or not path.is_file():
        if path is not None:
            warn(f"{path}: missing; left out of report.html")
        return f'<figure><div class="missing">missing</div><figcaption>{esc(caption)}</figcaption></figure>'
    return (f'<figure><a href="{href(out_dir, path)}"><img src="{href(out_dir, path)}" alt="{esc(caption)}"></a>'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


TABLE_COLUMNS = [
    # header, value getter, numeric, formatter
    ("scene", lambda c: c.get("scene"), False),
    ("method", lambda c: method_of(c), False),
    ("lights", lambda c: c.get("lights"), True),
    ("tessellation", lambda c: c.get("tessellation"), True),
    ("cutoff", lambda c: c.get("cutoff"), True),
    ("E", lambda c: c.get("tree_error"), True),
    ("tree shading", lambda c: c.get("tree_shading"), False),
    ("G-buffer", lambda c: c.get("gbuffer_precision"), False),
    ("total ms", lambda c: median(c, "total_ms"), True),
    ("G-buffer ms", lambda c: median(c, "gbuffer_ms"), True),
    ("culling ms", lambda c: median(c, "culling_ms"), True),
    ("light cut ms", lambda c: median(c, "light_cut_ms"), True),
    ("lighting ms", lambda c: median(c, "lighting_ms"), True),
    ("forward ms", lambda c: median(c, "forward_ms"), True),
    ("wall ms", lambda c: num(c.get("wall_ms")), True),
    ("RMSE", lambda c: c.get("rmse"), True),
    ("max abs error", lambda c: c.get("max_abs_error"), True),
    ("RMSE vs exact lighting", lambda c: c.get("rmse_vs_exact"), True),
    ("max rel. vs exact lighting", lambda c: c.get("max_relative_vs_exact"), True),
    ("PSNR dB", lambda c: c.get("psnr_db"), True),
    ("FLIP mean", lambda c: c.get("flip_mean"), True),
    ("FLIP p99", lambda c: c.get("flip_p99"), True),
    ("non-finite", lambda c: c.get("non_finite"), True),
    ("G-buffer max error", lambda c: c.get("gbuffer_max_error"), True),
    ("culling efficiency", lambda c: c.get("culling_efficiency"), True),
    ("of ceiling", lambda c: c.get("ceiling_fraction"), True),
    ("lights / tile", lambda c: c.get("mean_lights_per_tile"), True),
    ("coarse-list tiles", lambda c: c.get("coarse_list_tiles"), True),
    ("overflow tiles", lambda c: c.get("overflow_tiles"), True),
]


def results_table(configs: list[dict], methods: list[str], target: float, pareto_ids: set) -> str:
    head = "".join(f"<th>{esc(h)}</th>" for h, _, _ in TABLE_COLUMNS)
    body = []
    previous: object = "start"
    for c in sorted(configs, key=lambda c: sort_key(c, methods)):
        cells = []
        for header, get, numeric in TABLE_COLUMNS:
            v = get(c)
            if numeric:
                x = num(v)
                cls = "n" + (" na" if x is None else "")
                if header == "FLIP mean" and x is not None and x <= target:
                    cls += " ok"
                shown = fmt(v) if header not in ("cutoff", "E") else fmt_cutoff(v)
                cells.append(f'<td class="{cls}" data-v="{"" if x is None else repr(x)}">{esc(shown)}</td>')
            else:
                label = text(v)
                if header == "method" and c["_id"] in pareto_ids:
                    label += " \u2605"
                cells.append(f'<td title="{esc(c["_id"])}">{esc(label)}</td>' if header == "method"
                             else f'<td class="{"na" if v is None else ""}">{esc(label)}</td>')
        lights = group_key(c)
        cls = ' class="group"' if lights != previous and previous != "start" else ""
        previous = lights
        body.append(f"<tr{cls}>{''.join(cells)}</tr>")
    return (f'<div class="scroll"><table class="results"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(body)}</tbody></table></div>')


# ----------------------------------------------------------------------------------------------
# Where methods fail: per scene, crops of the exact image beside each method's


def heat_colours(x):
    """The error maps' ramp (src/bench/metrics.cpp), x in [0, 1] = log10(error) from -6 to 0."""
    import numpy as np

    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    blue = np.where(x < 0.35, 3.0 * x, np.where(x > 0.75, 4.0 * (x - 0.75), 1.05 - 3.0 * (x - 0.35)))
    return np.clip(np.stack([1.6 * x - 0.3, 2.0 * x - 1.0, blue], axis=-1), 0.0, 1.0)


def error_scale(plt, out_dir: Path) -> str:
    """charts/error_scale.png: the error maps' colour bar, 1e-6 to 1 of the truth's peak."""
    import numpy as np

    fig, ax = plt.subplots(figsize=(4.2, 0.75), layout="constrained")
    ax.imshow(heat_colours(np.linspace(0, 1, 256))[None, :, :], aspect="auto", extent=(-6, 0, 0, 1))
    ax.set_yticks([])
    ax.set_xticks(range(-6, 1))
    ax.set_xticklabels([f"1e{k}" if k else "1" for k in range(-6, 1)])
    ax.set_xlabel("|image - exact| / peak of the exact image (max over RGB)", fontsize=7)
    ax.grid(False)
    (out_dir / "charts").mkdir(exist_ok=True)
    fig.savefig(out_dir / "charts" / "error_scale.png")
    plt.close(fig)
    return "charts/error_scale.png"


def image_error(cfg: dict) -> float:
    """FLIP mean where computed, else RMSE: how a gallery case ranks its methods."""
    v = num(cfg.get("flip_mean"))
    return v if v is not None else (num(cfg.get("rmse")) or 0.0)


def gallery_cases(configs: list[dict], methods: list[str]) -> list[tuple]:
    """Per scene, at its most lights, each method at its coarsest approximation (the largest
    cutoff, the largest E), at the tessellation where the worst method's error is the largest
    multiple of the best's: where one method fails while another does not."""
    cases = []
    for scene in scene_order(configs):
        rows = [c for c in configs if scene_of(c) == scene and (num(c.get("offset")) or 0) == 0
                and c.get("gbuffer_precision") in ("fp32", None) and isinstance(c.get("image"), str)]
        lights = max((num(c.get("lights")) for c in rows if num(c.get("lights")) is not None), default=None)
        rows = [c for c in rows if num(c.get("lights")) == lights]
        best_case = None
        for tess in sorted({num(c.get("tessellation")) for c in rows} - {None}):
            picked = []
            for m in methods:
                same = [c for c in rows if method_of(c) == m and num(c.get("tessellation")) == tess]
                if same:
                    field = CURVES.get(m, ("cutoff",))[0]
                    picked.append(max(same, key=lambda c: num(c.get(field)) or 0.0))
            if not picked:
                continue
            errors = [image_error(c) for c in picked]
            score = max(errors) / max(min(errors), 1e-9)
            if best_case is None or score > best_case[0]:
                best_case = (score, tess, picked)
        if best_case:
            cases.append((scene, lights, best_case[1], best_case[2]))
    return cases


def save_crop(out_dir: Path, image, box, name: str) -> str:
    import matplotlib.pyplot as plt
    import numpy as np

    y0, x0, size = box
    crop = image[y0:y0 + size, x0:x0 + size]
    zoom = max(1, 192 // size)  # nearest-neighbour, so pixels and facets stay visible
    crop = np.repeat(np.repeat(crop, zoom, axis=0), zoom, axis=1)
    rel = f"images/gallery-{safe_name(name)}.png"
    plt.imsave(out_dir / rel, np.clip(crop, 0, 1))
    return rel


def failure_gallery(plt, out_dir: Path, configs: list[dict], methods: list[str]) -> str:
    import numpy as np

    sections = []
    for stale in (out_dir / "images").glob("gallery-*.png"):  # a rerun's cases may differ
        stale.unlink(missing_ok=True)
    scale = error_scale(plt, out_dir)
    for scene, lights, tess, picked in gallery_cases(configs, methods):
        truth_path = resolve(out_dir, picked[0].get("truth_image"))
        truth = load_rgb(truth_path) if truth_path and truth_path.is_file() else None
        if truth is None:
            warn(f"gallery {scene}: no exact image; left out")
            continue
        h, w = truth.shape[:2]
        size = max(8, min(h, w) // 3)
        images = {}
        for c in picked:
            p = resolve(out_dir, c.get("image"))
            img = load_rgb(p) if p and p.is_file() else None
            if img is not None and img.shape == truth.shape:
                images[c["_id"]] = img
        if not images:
            continue
        # The crop: where the worst method (by FLIP, else RMSE) differs most from the exact image
        # beyond what the best one does (the tessellated silhouette, say, is every method's).
        shown = [c for c in picked if c["_id"] in images]
        worst, best = max(shown, key=image_error), min(shown, key=image_error)
        diff = np.clip(np.abs(images[worst["_id"]] - truth).max(axis=2) - np.abs(images[best["_id"]] - truth).max(axis=2),
                       0.0, None)
        box_sums = np.pad(diff, ((1, 0), (1, 0))).cumsum(0).cumsum(1)
        window = box_sums[size:, size:] - box_sums[:-size, size:] - box_sums[size:, :-size] + box_sums[:-size, :-size]
        y0, x0 = np.unravel_index(int(np.argmax(window)), window.shape)
        box = (int(y0), int(x0), size)
        where = truth.copy()
        where[y0:y0 + size, [x0, min(w - 1, x0 + size - 1)]] = (0.2, 1.0, 0.2)
        where[[y0, min(h - 1, y0 + size - 1)], x0:x0 + size] = (0.2, 1.0, 0.2)
        rel_where = f"images/gallery-{safe_name(scene or 'scene')}-where.png"
        plt.imsave(out_dir / rel_where, where)
        cells = [img_or_missing(out_dir, rel_where, f"exact image, the crop framed ({w}x{h})"),
                 img_or_missing(out_dir, save_crop(out_dir, truth, box, f"{scene}-exact"), "exact (crop)")]
        for c in picked:
            if c["_id"] not in images:
                continue
            m = method_of(c)
            field, name = CURVES.get(m, (None, None))
            detail = f", {name} {fmt_cutoff(c.get(field))}" if field and (num(c.get(field)) or 0) != 0 else ""
            figures = (f"{m}{detail}: FLIP {fmt(c.get('flip_mean'))}, RMSE {fmt(c.get('rmse'))}, "
                       f"max {fmt(c.get('max_abs_error'))} of the peak")
            if num(c.get("max_relative_vs_exact")) is not None:
                figures += f", max relative vs exact lighting {fmt(c.get('max_relative_vs_exact'))}"
            crop = save_crop(out_dir, images[c["_id"]], box, f"{c['_id']}-crop")
            cells.append(img_or_missing(out_dir, crop, figures))
            err_path = resolve(out_dir, c.get("error_map"))
            err = load_rgb(err_path) if err_path and err_path.is_file() else None
            if err is not None and err.shape == truth.shape:
                cells.append(img_or_missing(out_dir, save_crop(out_dir, err, box, f"{c['_id']}-errcrop"),
                                            f"{m}{detail}: error map (crop)"))
        sections.append(f"<h3>{esc(scene or 'scene')}: {esc(lights_label((scene, lights)))}, tessellation "
                        f"{esc(fmt(tess))}</h3><div class=\"examples gallery\">{''.join(cells)}</div>")
    if not sections:
        return "<p>No case to show (images missing?).</p>"
    return (f'<p>Error maps: <img class="scale" src="{href(out_dir, scale)}" alt="error scale"></p>'
            + "".join(sections))


def example_for(configs: list[dict], method: str) -> dict | None:
    """The hardest case run: most lights, finest tessellation, lowest cutoff, fp32."""
    same = [c for c in configs if method_of(c) == method]
    if not same:
        return None

    def key(c):
        return (isinstance(c.get("image"), str), num(c.get("lights")) or -1, num(c.get("tessellation")) or -1,
                -(num(c.get("cutoff")) or 0), c.get("gbuffer_precision") == "fp32", -c["_index"])

    return max(same, key=key)


def write_html(out_dir: Path, data: dict, configs: list[dict], methods: list[str], charts: dict, recs: list[str],
               flip_params: dict, gallery: str, approx: list[str]) -> Path:
    target = num(data["parameters"].get("error_target_flip"))
    target = DEFAULT_TARGET if target is None else target
    tve = charts.get("time_vs_error", {})
    pareto_ids = {c["_id"] for front in tve.get("fronts", {}).values() for c in front}
    metric = tve.get("metric", "flip_mean")
    machine = data["machine"]
    generated = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    ppd = num(flip_params.get("ppd")) if flip_params else None

    def figure(name: str, caption: str) -> str:
        files = charts.get(name, {}).get("files")
        if not files:
            return f"<p>The chart {esc(name)} could not be drawn (see the warnings of report.py).</p>"
        png, svg = files
        return (f'<figure><img class="chart" src="{href(out_dir, png)}" alt="{esc(name)}">'
                f'<figcaption>{caption} <a href="{href(out_dir, svg)}">SVG</a></figcaption></figure>')

    front_items = []
    for lights, front in tve.get("fronts", {}).items():
        items = ", ".join(f"{esc(method_of(c))} t{esc(c.get('tessellation'))}"
                          f"{'' if (num(c.get('cutoff')) or 0) == 0 else ' c' + esc(fmt_cutoff(c.get('cutoff')))}"
                          f" ({esc(fmt(median(c, 'total_ms')))} ms, {esc(fmt(c.get(metric)))})" for c in front)
        front_items.append(f"<li>{esc(lights_label(lights))}: {items}</li>")
    metric_name = "FLIP mean" if metric == "flip_mean" else "RMSE (FLIP unavailable)"

    examples = []
    for m in methods:
        c = example_for(configs, m)
        if c is None:
            continue
        precision = "" if c.get("gbuffer_precision") is None else f", {text(c.get('gbuffer_precision'))} G-buffer"
        caption = (f"{m}: {lights_label(num(c.get('lights')))}, tessellation {text(c.get('tessellation'))}, "
                   f"cutoff {fmt_cutoff(c.get('cutoff'))}{precision} — "
                   f"RMSE {fmt(c.get('rmse'))}, FLIP {fmt(c.get('flip_mean'))}")
        examples.append(
            f"<h3>{esc(m)}</h3><p>{esc(caption)}</p><div class=\"examples\">"
            + img_or_missing(out_dir, c.get("image"), "rendered image")
            + img_or_missing(out_dir, c.get("truth_image"), "ground truth")
            + img_or_missing(out_dir, c.get("error_map"), "|error| / peak, log 1e-6 (black) to 1 (white)")
            + img_or_missing(out_dir, c.get("_flip_map"), "FLIP map, magma 0 (black) to 1 (yellow)")
            + "</div>")

    params = dict(data["parameters"])
    # Shards merged from different machines: their timings are not comparable, said first.
    differs = f'<p><strong>Warning:</strong> {esc(machine["differs"])}</p>' if machine.get("differs") else ""
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>shadelab bench: {esc(machine.get('device'))}</title>
<style>{CSS}</style></head><body>
<h1>shadelab bench</h1>
<p>{len(configs)} configurations on {esc(machine.get('device'))}, commit {esc(machine.get('commit'))}, {esc(machine.get('date'))}.
Report generated {generated} from <a href="results.json">results.json</a> (also <a href="results.csv">results.csv</a>).</p>
{differs}<h2>Speed against accuracy</h2>
{figure("speed_vs_accuracy", "Each method's time (G-buffer + culling or light cut + lighting) against its error "
        "per scene and light count where the sweep has the exact image (deferred-naive at cutoff 0 on the same "
        "G-buffer): the largest per-pixel relative error against it on top, FLIP against the ground truth (the "
        "ray-cast scene, as everywhere in this report) below. deferred-tree's hollow "
        "markers, joined to its measured error, are the bound it proves at every pixel (error_bound_max); the dashed "
        "line through circles is the Pareto front of the measured points.") if "speed_vs_accuracy" in charts else
        "<p>No scene was measured against the exact image.</p>"}
<h2>Recommendation</h2>
<p>Per scene and light count, the cheapest configuration (G-buffer + culling or light cut + lighting) that meets each
target: FLIP mean at most parameters.error_target_flip = {target:g}, and the largest relative error against the
exact image at most each E swept.</p>
{recommendation_tables(data, configs)}
<h2>Machine</h2>{kv_table(machine)}
<h2>Parameters</h2>{parameters_table(params)}
<h2>Charts</h2>
{figure("time_vs_error", f"Median total frame time against {esc(metric_name)}, one panel per light count. "
        "Circled points joined by the dashed line are the Pareto front: no other configuration at that light count is "
        "both faster and more accurate." + (" The dotted line is the FLIP target." if metric == "flip_mean" else ""))}
<ul>{"".join(front_items)}</ul>
{figure("lighting_vs_lights", "Median lighting pass time (the forward pass for forward methods) against light count. "
        "Each method at its finest tessellation; methods run at several cutoffs have one line per cutoff. "
        "For deferred, the culling pass is not included (see the table).")}
{figure("error_vs_tessellation", "RMSE relative to the peak of the ground truth against tessellation, one panel per "
        "light count; each method at its lowest cutoff, so the error is the geometry's (and the method's), not the cutoff's.")}
{figure("tree_vs_cutoff", "deferred over its cutoff and deferred-tree over its bound E at equal light counts: "
        "G-buffer + culling (or light cut) + lighting time against the error relative to deferred-naive at cutoff 0 "
        "on the same G-buffer (RMSE on top, max relative error below).") if "tree_vs_cutoff" in charts else ""}
<h2>Where methods fail</h2>
<p>Per scene, at its most lights, each method at its coarsest approximation (largest cutoff, largest E), at the
tessellation where the worst method's error is the largest multiple of the best's: a crop of the exact image beside
each method's, where the worst differs most from the exact image beyond the best, with the error map of the same crop
and the figures of the whole image.</p>
{gallery}
<h2>All configurations</h2>
<p>Sorted by light count, method, tessellation, cutoff; click a column header to sort by it.
Times are medians of GPU timestamps in ms (wall ms: host time of the whole render); errors are relative to the peak of
the ground truth; FLIP cells at or under the target are green; \u2605 marks the Pareto front of the first chart.
n/a: not measured or not applicable.</p>
{results_table(configs, methods, target, pareto_ids)}
<h2>Examples</h2>
<p>Per method, its hardest configuration: the most lights, the finest tessellation, the lowest cutoff.</p>
{"".join(examples)}
<h2>How FLIP is computed</h2>
<p>NVIDIA's FLIP (package flip-evaluator), LDR mode, on the 8-bit sRGB PNGs: reference = the configuration's
truth_image, test = its image; {f"{ppd:.2f} pixels per degree (the default)" if ppd else "the default pixels per degree"}.
flip_mean is the mean of the per-pixel FLIP map, flip_p99 its 99th percentile; the maps are images/&lt;id&gt;_flip.png.
See docs/bench-results.md.</p>
<script>{SORT_JS}</script>
</body></html>
"""
    path = out_dir / "report.html"
    write_atomically(path, page)
    return path


# ----------------------------------------------------------------------------------------------


def run(out_dir: Path) -> int:
    if not out_dir.is_dir():
        raise ReportError(f"{out_dir}: not a directory")
    data = load_results(out_dir)
    configs = data["configurations"]
    try:
        import flip_evaluator  # noqa: F401
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        raise ReportError(f"{e.name or e}: not installed (bash tools/setup_report.sh, then run "
                          "tools/.venv/bin/python tools/report.py)") from None

    plt = chart_style()
    flip_params = compute_flip(out_dir, configs)
    try:
        save_results(out_dir, data)
        rewrite_csv(out_dir, configs, data.get("csv_columns"))
    except OSError as e:
        raise ReportError(f"{out_dir}: cannot write results ({e})") from None

    methods = method_order(data, configs)
    charts = {}
    for name, draw in (("speed_vs_accuracy", lambda: chart_speed_vs_accuracy(plt, out_dir, data, configs, methods)),
                       ("time_vs_error", lambda: chart_time_vs_error(plt, out_dir, data, configs, methods)),
                       ("lighting_vs_lights", lambda: chart_lighting_vs_lights(plt, out_dir, configs, methods)),
                       ("error_vs_tessellation", lambda: chart_error_vs_tessellation(plt, out_dir, configs, methods)),
                       ("tree_vs_cutoff", lambda: chart_tree_vs_cutoff(plt, out_dir, configs, methods))):
        try:
            drawn = draw()
            if drawn:
                charts[name] = drawn
        except Exception as e:  # a chart must not cost the rest of the report
            plt.close("all")
            warn(f"chart {name} failed: {e.__class__.__name__}: {e}")

    recs = recommendations(data, configs)
    approx = approximation_recommendations(configs)
    try:
        gallery = failure_gallery(plt, out_dir, configs, methods)
    except Exception as e:  # the gallery must not cost the rest of the report
        plt.close("all")
        warn(f"gallery failed: {e.__class__.__name__}: {e}")
        gallery = "<p>The gallery could not be drawn (see the warnings of report.py).</p>"
    page = write_html(out_dir, data, configs, methods, charts, recs, flip_params, gallery, approx)
    for line in recs + approx:
        print(line)
    print(f"report: {page.resolve()}")
    return 0


def require_packages(script: str, *names: str) -> None:
    """A ReportError naming the first of the packages that is not installed."""
    import importlib

    for name in names:
        try:
            importlib.import_module(name)
        except ImportError as e:
            raise ReportError(f"{e.name or name}: not installed (bash tools/setup_report.sh, then run "
                              f"tools/.venv/bin/python tools/{script})") from None


def write_page(out_dir: Path, title: str, body: str) -> Path:
    """DIR/report.html of a study: its title, the bench report's style, `body`."""
    page = out_dir / "report.html"
    write_atomically(page, f'<!doctype html><html><head><meta charset="utf-8"><title>{html.escape(title)}</title>'
                           f"<style>{CSS}</style></head><body>{body}</body></html>\n")
    return page


def main_of(prog: str, usage: str, run_dir, argv: list[str]) -> int:
    """The command line of report.py and of the studies' reports: DIR, or --help; a ReportError is
    one line on stderr and exit status 1."""
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(f"usage: {usage}", file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    try:
        return run_dir(Path(argv[1]))
    except ReportError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


def main(argv: list[str]) -> int:
    return main_of(PROG, "report.py DIR   (DIR: the output folder of shadelab bench, holding results.json)", run, argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
