#!/usr/bin/env bash
# `shadelab view` in a real window under Xvfb (ctest runs this script inside xvfb-run with a
# 24-bit screen), lavapipe, validation and synchronization validation on:
# - without a display: one line saying so, non-zero exit;
# - a screenshot equals `shadelab render` of the same scene, camera and method (the same passes),
#   and what the window presented equals color.png to 1/255;
# - scripted input: an orbit by 90 degrees moves the camera where the rotation puts it (computed
#   here from first principles) and the image equals `render` from there;
# - every key, 50 resizes (1x1 and 0x0 among them) and 50 method switches: no validation message;
# - a resize beyond the memory budget is refused with one line and the size kept;
# - a flight 1e5 units away: the window shows render's image from there (the GPU origin followed);
# - --view, --fullscreen, and GLFW's reason when it cannot start;
# - the overlay: F1 hides it, and after a resize to 1x1 and back it is inside the window;
# - a frame of seconds: its progress said, and Escape during it closes the window within a second;
# - --benchmark: its line and its file; a heat map's colour bar; the panel's settings, by script
#   and by the mouse and keyboard.
#
# usage: cli_view.sh SHADELAB SOURCE_DIR [K/N]   (K/N: every N-th check from the K-th; ctest runs
# the script in two halves side by side, cli_view_1 and cli_view_2)
set -u

if [ $# -ne 2 ] && [ $# -ne 3 ]; then
    echo "usage: $0 SHADELAB SOURCE_DIR [K/N]" >&2
    exit 2
fi
shadelab=$1
source_dir=$2
compare="python3 $source_dir/tests/png_compare.py"

work=$(mktemp -d "${TMPDIR:-/tmp}/shadelab_cli_view.XXXXXX") || exit 2
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/cli_common.sh"  # check, check_part, finish
[ $# -eq 3 ] && check_part "$3"

# view LOG ARGS...: shadelab view ARGS with validation on; fails on a non-zero exit or any
# validation message (leaks at shutdown included: the layer reports them when the device goes).
view() {
    local log=$1
    shift
    timeout -k 10 300 "$shadelab" view --validate "$@" >"$log" 2>&1 </dev/null
    local rc=$?
    if [ $rc -ne 0 ]; then
        echo "exit status $rc: $(tail -n 1 "$log")"
        return 1
    fi
    if grep -q "^vulkan \(error\|warning\)" "$log"; then
        echo "validation: $(grep -m1 "^vulkan" "$log")"
        return 1
    fi
}

render() {
    timeout -k 10 300 "$shadelab" render "$@" >"$work/render.log" 2>&1 </dev/null || {
        echo "render: $(tail -n 1 "$work/render.log")"
        return 1
    }
}

no_display() {
    local out
    out=$(env -u DISPLAY -u WAYLAND_DISPLAY "$shadelab" view 2>&1)
    local rc=$?
    [ $rc -ne 0 ] || { echo "exit status 0 without a display"; return 1; }
    [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || { echo "more than one line: $out"; return 1; }
    printf '%s\n' "$out" | grep -q "needs a display" || { echo "unexpected message: $out"; return 1; }
}
check "without a display: one line, non-zero exit" no_display

if [ -z "${DISPLAY:-}" ]; then
    echo "# no DISPLAY: the window tests need Xvfb (ctest runs this script under xvfb-run)"
    finish
fi

size=160x90
screenshot_equals_render() {
    view "$work/view.log" --size $size --frames 3 --exposure 1 --screenshot "$work/shot" || return 1
    for f in color.exr aov.exr color.png scene.json timings.json presented.png window.png; do
        [ -f "$work/shot/$f" ] || { echo "missing $f"; return 1; }
    done
    render --size $size --exposure 1 --out "$work/render" || return 1
    cmp -s "$work/shot/color.exr" "$work/render/color.exr" || { echo "color.exr differs from render's"; return 1; }
    $compare "$work/shot/color.png" "$work/render/color.png" 0 || return 1
    $compare "$work/shot/presented.png" "$work/render/color.png" 1
}
check "screenshot equals render; the presented image equals color.png to 1/255" screenshot_equals_render

# A drag of half the window's height across orbits by 90 degrees about the up vector (+y):
# (x, y, z) - target turns into (z, y, -x).
orbit_by_90_degrees() {
    printf '0 drag left -45 0\n' >"$work/orbit.txt"
    view "$work/orbit.log" --size $size --frames 2 --exposure 1 --script "$work/orbit.txt" --screenshot "$work/orbit" || return 1
    python3 - "$source_dir/assets/default_scene.json" "$work/orbit/scene.json" <<'PY' || return 1
import json, sys
scene = json.load(open(sys.argv[1]))
shot = json.load(open(sys.argv[2]))
p, t = scene["camera"]["position"], scene["camera"]["target"]
o = [p[i] - t[i] for i in range(3)]
expected = [t[0] + o[2], t[1] + o[1], t[2] - o[0]]
got = shot["camera"]["position"]
if max(abs(a - b) for a, b in zip(got, expected)) > 1e-9:
    sys.exit(f"camera at {got}, expected {expected}")
PY
    # The screenshot's scene.json is a scene: render reproduces the image from it, bit for bit.
    render --scene "$work/orbit/scene.json" --exposure 1 --out "$work/orbit_render" || return 1
    cmp -s "$work/orbit/color.exr" "$work/orbit_render/color.exr" || { echo "render --scene scene.json differs"; return 1; }
}
check "an orbit by 90 degrees: the camera where the rotation puts it; render --scene DIR/scene.json gives the same image" orbit_by_90_degrees

# A screenshot at the viewer's automatic exposure: scene.json records it, and render --scene of it
# (no --exposure) makes the same color.png, bit for bit.
screenshot_png_reproduced() {
    view "$work/auto.log" --size $size --frames 3 --screenshot "$work/auto" || return 1
    python3 - "$work/auto/scene.json" <<'PY' || return 1
import json, sys
e = json.load(open(sys.argv[1]))["image"].get("exposure")
if not isinstance(e, float) or e == 1.0:
    sys.exit(f"scene.json's image.exposure is {e!r}, not the automatic one")
PY
    render --scene "$work/auto/scene.json" --out "$work/auto_render" || return 1
    cmp -s "$work/auto/color.exr" "$work/auto_render/color.exr" || { echo "color.exr differs"; return 1; }
    cmp -s "$work/auto/color.png" "$work/auto_render/color.png" || { echo "color.png differs"; return 1; }
}
check "a screenshot at automatic exposure: render --scene DIR/scene.json makes the same color.png" screenshot_png_reproduced

# With the automatic exposure, the first frame's picture is held black until a frame has been
# measured (not shown at exposure 1, where many lights make it white); a later one shows it.
# Catches: the first frames presented at exposure 1, or the picture held for good.
held_until_measured() {
    printf '0 screenshot %s\n6 screenshot %s\n' "$work/held_first" "$work/held_later" >"$work/held.txt"
    view "$work/held.log" --size $size --frames 8 --script "$work/held.txt" || return 1
    python3 - "$source_dir/tests/png_compare.py" "$work" <<'PY'
import importlib.util, sys
spec = importlib.util.spec_from_file_location("png_compare", sys.argv[1])
png = importlib.util.module_from_spec(spec)
spec.loader.exec_module(png)
_, _, first = png.read_png(f"{sys.argv[2]}/held_first/presented.png")
_, _, later = png.read_png(f"{sys.argv[2]}/held_later/presented.png")
if max(first) != 0:
    sys.exit(f"the first frame's picture is not held: its brightest byte is {max(first)}")
if max(later) == 0:
    sys.exit("a later frame's picture is still black")
PY
}
check "auto exposure: the first frame's picture held black until measured, a later one shown" held_until_measured

# Key 6: the CPU model shades each frame; what the window shows is render --method reference's color.png.
reference_method() {
    printf '1 key 6\n4 screenshot %s\n' "$work/reference" >"$work/reference.txt"
    view "$work/reference.log" --size $size --frames 6 --exposure 1 --script "$work/reference.txt" || return 1
    render --method reference --size $size --exposure 1 --out "$work/reference_render" || return 1
    $compare "$work/reference/presented.png" "$work/reference_render/color.png" 0
}
check "the reference method (key 6): the window shows render --method reference's image" reference_method

# Key 7: deferred-tree, its light tree built when the method is first chosen; the window's image is
# render --method deferred-tree's, and its screenshot's scene.json reproduces it with the same E.
tree_method() {
    printf '1 key 7\n4 screenshot %s\n' "$work/tree" >"$work/tree.txt"
    view "$work/tree.log" --size $size --frames 6 --exposure 1 --error 0.1 --tree-min-lights 0 --script "$work/tree.txt" ||
        return 1
    render --method deferred-tree --error 0.1 --tree-min-lights 0 --size $size --exposure 1 --out "$work/tree_render" ||
        return 1
    $compare "$work/tree/presented.png" "$work/tree_render/color.png" 1 || return 1
    grep -q '"tree_error": 0.1' "$work/tree/scene.json" || { echo "scene.json lacks tree_error 0.1"; return 1; }
}
check "deferred-tree (key 7): the window shows render --method deferred-tree's image" tree_method

# Lights that move (assets/moving_lights.json): the scene's time runs 1/60 s a scripted frame, the
# window shows the lights where that time puts them (render --scene of the screenshot's scene.json),
# and SPACE pauses them: a later screenshot the same instant, the same image.
moving_lights() {
    printf '2 screenshot %s
6 screenshot %s
7 key SPACE
10 screenshot %s
' \
        "$work/moving_2" "$work/moving_6" "$work/moving_10" >"$work/moving.txt"
    view "$work/moving.log" --scene "$source_dir/assets/moving_lights.json" --lights 256 --method deferred-tree \
        --tree-min-lights 0 --size 96x54 --frames 12 --exposure 1 --script "$work/moving.txt" || return 1
    python3 - "$work" <<'PY' || return 1
import json, sys
t = [json.load(open(f"{sys.argv[1]}/moving_{k}/scene.json"))["time"] for k in (2, 6, 10)]
want = [3 / 60, 7 / 60, 7 / 60]
if any(abs(a - b) > 1e-12 for a, b in zip(t, want)): sys.exit(f"times {t}, not {want}")
PY
    ! cmp -s "$work/moving_2/color.exr" "$work/moving_6/color.exr" || { echo "the lights did not move"; return 1; }
    cmp -s "$work/moving_6/color.exr" "$work/moving_10/color.exr" || { echo "paused lights moved"; return 1; }
    render --scene "$work/moving_6/scene.json" --method deferred-tree --exposure 1 --out "$work/moving_render" || return 1
    cmp -s "$work/moving_6/color.exr" "$work/moving_render/color.exr" || { echo "render --scene scene.json differs"; return 1; }
    $compare "$work/moving_6/presented.png" "$work/moving_render/color.png" 1
}
check "moving lights: the window shows them at the scene's time; SPACE pauses them" moving_lights

# heat_map_check PNG CONDITION: CONDITION (Python) over `colours`, the set of the picture's RGB
# byte triples, with `black`, `bottom` (heat(0) = (0.05, 0.05, 0.45) as bytes) and `magenta` (a
# NaN) at hand; it exits with a message where the picture is wrong.
heat_map_check() {
    python3 - "$source_dir/tests/png_compare.py" "$1" "$2" <<'PY'
import importlib.util, sys
spec = importlib.util.spec_from_file_location("png_compare", sys.argv[1])
png = importlib.util.module_from_spec(spec)
spec.loader.exec_module(png)
w, h, rgb = png.read_png(sys.argv[2])
colours = {rgb[i:i + 3] for i in range(0, len(rgb), 3)}
black, bottom, magenta = bytes(3), bytes([13, 13, 115]), bytes([255, 0, 255])
exec(sys.argv[3])
PY
}

# The difference view of deferred against deferred-naive, every light at full reach: the tiled
# method equals the naive one bit for bit, so every covered pixel shows the heat map's bottom.
difference_view() {
    {
        for v in 1 2 3 4 5 6 7 8; do echo "$v key V"; done
        echo "10 screenshot $work/difference"
    } >"$work/difference.txt"
    view "$work/difference.log" --size $size --frames 12 --script "$work/difference.txt" || return 1
    heat_map_check "$work/difference/presented.png" '
if not colours <= {black, bottom} or bottom not in colours:
    sys.exit(f"expected only black and {tuple(bottom)}, got {sorted(colours)[:6]}")'
}
check "the difference view: deferred against deferred-naive is zero everywhere" difference_view

# deferred-tree's difference view is in the units of its own bound: at E = 0.3 the error uses some
# of the bound somewhere (above the map's bottom), never more than all of it (white) and is never
# NaN (magenta). Catches: the bound not held, the view on the absolute scale, a NaN from 0 / 0.
tree_difference_view() {
    printf '%s\n' "1 set method deferred-tree" "2 set view difference" "6 screenshot $work/tree_difference" \
        >"$work/tree_difference.txt"
    view "$work/tree_difference.log" --size $size --frames 8 --error 0.3 --tree-min-lights 0 \
        --script "$work/tree_difference.txt" || return 1
    heat_map_check "$work/tree_difference/presented.png" '
white = bytes([255, 255, 255])
if magenta in colours or white in colours:
    sys.exit("a pixel beyond its bound (white) or NaN (magenta)")
if not colours - {black, bottom}:
    sys.exit(f"only black and the map bottom: no error shown ({sorted(colours)[:4]})")'
}
check "deferred-tree's difference view: the error in its bound's units, within it everywhere" tree_difference_view

# deferred-tree's error bound view (the 9th after lit): a heat map of each pixel's proven bound,
# which at E = 0.3 reaches above the map's bottom somewhere, and is never NaN (magenta).
error_bound_view() {
    {
        echo "1 key 7"
        for v in 2 3 4 5 6 7 8 9 10; do echo "$v key V"; done
        echo "12 screenshot $work/bound"
    } >"$work/bound.txt"
    view "$work/bound.log" --size $size --frames 14 --error 0.3 --tree-min-lights 0 --script "$work/bound.txt" || return 1
    heat_map_check "$work/bound/presented.png" '
if magenta in colours:
    sys.exit("a NaN or negative bound (magenta)")
if not colours - {black, bottom}:
    sys.exit(f"only black and the map bottom: no bound shown ({sorted(colours)[:4]})")'
}
check "deferred-tree's error bound view: each pixel's proven bound as a heat map" error_bound_view

every_key() {
    local f=0
    {
        for k in 6 7 1 2 3 4 5; do echo "$((f++)) key $k"; done  # ends on deferred, which has every view
        for v in 1 2 3 4 5 6 7 8 9; do echo "$((f++)) key V"; done
        echo "$((f++)) key F"; echo "$((f++)) hold W 3"; f=$((f + 3)); echo "$((f++)) drag left 10 5"
        echo "$((f++)) wheel 2"; echo "$((f++)) key F"; echo "$((f++)) drag middle 5 5"; echo "$((f++)) drag left 4 4 shift"
        echo "$((f++)) wheel -1"; echo "$((f++)) key R"; echo "$((f++)) key HOME"
        for k in E PLUS MINUS E L K C X C G B T Y H H G; do echo "$((f++)) key $k"; done
        echo "$((f++)) screenshot $work/keys"
    } >"$work/keys.txt"
    view "$work/keys.log" --size $size --frames $((f + 2)) --script "$work/keys.txt" || return 1
    [ -f "$work/keys/color.png" ] || { echo "no screenshot"; return 1; }
}
check "every key (methods, views, fly, camera, exposure, lights, cutoff, fog, shading, tessellation, precision)" every_key

# More lights than the memory budget allows: the key is undone with a message, the window stays,
# and the settings are as before it: K then halves the lights last taken.
budget_refuses() {
    { for i in $(seq 1 16); do echo "$i key L"; done
      echo "17 screenshot $work/budget_most"; echo "19 key K"; echo "21 screenshot $work/budget_half"; } >"$work/budget.txt"
    view "$work/budget.log" --size $size --frames 23 --max-memory 256M --script "$work/budget.txt" || return 1
    grep -q "not changed: .*memory budget" "$work/budget.log" || { echo "no refusal: $(tail -n 1 "$work/budget.log")"; return 1; }
    python3 - "$work" <<'PY'
import json, re, sys
work = sys.argv[1]
# Generated lights, the default scene's parallel light apart; each refusal names the lights it
# would have made, parallel light included: one doubling past those taken, every time.
most, half = (json.load(open(f"{work}/budget_{n}/timings.json"))["lights"] - 1 for n in ("most", "half"))
refused = {int(n) for n in re.findall(r"not changed: .*the largest part: (\d+) lights", open(f"{work}/budget.log").read())}
if refused != {2 * most + 1} or half * 2 != most:
    sys.exit(f"generated lights: {most} at the refusals, which asked for {sorted(refused)}; {half} after K")
PY
}
check "a key that would pass the memory budget is undone, with a message; the next key acts on the settings before it" budget_refuses

# A resize whose targets would pass the memory budget is refused in one line and the window keeps
# its size (1200x700 needs about 226 MiB, against 64 MiB); a resize within it (200x120) is taken.
resize_beyond_budget() {
    printf '2 resize 1200 700\n6 screenshot %s\n8 resize 200 120\n12 screenshot %s\n' "$work/kept" "$work/taken" >"$work/kept.txt"
    view "$work/kept.log" --size $size --frames 14 --exposure 1 --max-memory 64M --script "$work/kept.txt" || return 1
    local refusals
    refusals=$(grep -c "^shadelab view: resize to 1200x700 refused, keeping 160x90: .*memory budget of 64 MiB" "$work/kept.log")
    [ "$refusals" -eq 1 ] || { echo "expected one refusal line, got $refusals: $(head -n 3 "$work/kept.log")"; return 1; }
    python3 - "$source_dir/tests/png_compare.py" "$work" <<'PY'
import importlib.util, sys
spec = importlib.util.spec_from_file_location("png_compare", sys.argv[1])
png = importlib.util.module_from_spec(spec)
spec.loader.exec_module(png)
for shot, size in (("kept", (160, 90)), ("taken", (200, 120))):
    for name in ("presented.png", "color.png"):
        w, h, _ = png.read_png(f"{sys.argv[2]}/{shot}/{name}")
        if (w, h) != size:
            sys.exit(f"{shot}/{name} is {w}x{h}, expected {size[0]}x{size[1]}")
PY
}
check "a resize beyond the memory budget is refused in one line, the size kept; one within it is taken" resize_beyond_budget

# The camera flies 99259 units along -z in 34 frames (F, the wheel 50 steps: 2.5 * 1.25^50 units a
# second, W held for 34/60 s) to a group of objects there. Coordinates made relative to the
# starting camera would be 1e5 in float there (steps of 2^-7 units): the viewer uploads the scene
# again about the camera as it goes, and the window shows render's image from where it stopped.
far_flight() {
    python3 - "$work/far.json" <<'PY' || return 1
import json, sys
speed = 0.5 * 5.0 * 1.25 ** 50   # the fly speed: half the distance to the target, times 1.25 per wheel step
zf = 5.0 - speed * 34 / 60 - 2.0  # 2 units ahead of where the flight ends
def sphere(name, r, t, albedo, m):
    return {"name": name, "type": "sphere", "radius": r, "tessellation": 48, "translation": t,
            "material": {"albedo": albedo, "specular": [0.6, 0.6, 0.6], "shininess": m}}
json.dump({
    "image": {"width": 160, "height": 90},
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "near": 0.05, "far": 100},
    "objects": [
        sphere("near", 1.0, [0, 0, 0], [0.8, 0.2, 0.1], 16),
        sphere("far-a", 0.35, [-0.25, 0.0, zf], [0.2, 0.6, 0.9], 64),
        sphere("far-b", 0.2, [0.35, -0.1, zf + 0.3], [0.9, 0.8, 0.2], 256),
        {"name": "far-floor", "type": "plane", "size": 3, "tessellation": 8, "translation": [0, -0.35, zf],
         "material": {"albedo": [0.6, 0.6, 0.6], "shininess": 8}},
    ],
    "lights": [
        {"type": "point", "position": [0.8, 0.9, zf + 1.2], "color": [1, 0.9, 0.8], "intensity": 1.5},
        {"type": "point", "position": [-0.9, 0.4, zf + 0.6], "color": [0.5, 0.7, 1], "intensity": 0.8},
        {"type": "point", "position": [0, 1, 1.5], "color": [1, 1, 1], "intensity": 2},
    ],
}, open(sys.argv[1], "w"))
PY
    printf '1 key F\n2 wheel 50\n3 hold W 34\n40 screenshot %s\n' "$work/far" >"$work/far.txt"
    view "$work/far.log" --scene "$work/far.json" --frames 42 --exposure 1 --script "$work/far.txt" || return 1
    grep -q "uploaded again about the camera" "$work/far.log" || { echo "the origin never moved: $(tail -n 1 "$work/far.log")"; return 1; }
    python3 - "$work/far/scene.json" <<'PY' || return 1
import json, sys
z = json.load(open(sys.argv[1]))["camera"]["position"][2]
if not -1.0e5 < z < -0.99e5:
    sys.exit(f"the camera ended at z = {z}, not about 1e5 units away")
PY
    render --scene "$work/far/scene.json" --exposure 1 --out "$work/far_render" || return 1
    # What the window showed (the viewer's own frame) against render from that camera, to 1/255
    # as the first check: without the new origin the silhouettes move (measured: 120/255).
    $compare "$work/far/presented.png" "$work/far_render/color.png" 1
}
check "a flight 1e5 units away: the window shows render's image from there (the GPU origin follows the camera)" far_flight

resizes_and_switches() {
    local f=0
    {
        # One round first: every method's pipelines are built once and kept (as every size's).
        for i in $(seq 1 10) memory $(seq 1 50); do
            if [ "$i" = memory ]; then
                echo "$f memory"
                continue
            fi
            case $((i % 5)) in
                0) echo "$f resize 1 1" ;;
                1) echo "$f resize 0 0" ;;
                2) echo "$f resize 200 120" ;;
                3) echo "$f resize 97 61" ;;
                4) echo "$f resize 160 90" ;;
            esac
            echo "$f key $((i % 5 + 1))"
            f=$((f + 2))
        done
        echo "$f memory"
    } >"$work/resize.txt"
    view "$work/resize.log" --size $size --frames $((f + 2)) --script "$work/resize.txt" || return 1
    # Resident memory after the loop within a few MiB of before it: nothing kept per resize or switch.
    # (Not under AddressSanitizer, whose quarantine holds freed memory.)
    [ -n "${SHADELAB_SANITIZED:-}" ] && return 0
    python3 - "$work/resize.log" <<'PY'
import re, sys
mib = [float(m) for m in re.findall(r"resident ([0-9.]+) MiB", open(sys.argv[1]).read())]
if len(mib) != 2:
    sys.exit(f"expected two memory reports, got {mib}")
print(f"resident {mib[0]:.1f} MiB after the first round, {mib[1]:.1f} MiB after 50 more")
if mib[1] - mib[0] > 8:
    sys.exit(f"resident memory grew by {mib[1] - mib[0]:.1f} MiB over 50 resizes and switches")
PY
}
check "50 resizes (1x1 and 0x0 among them) and 50 method switches: no validation message, no memory growth" resizes_and_switches

# A screenshot refused (DIR holds a user's file): said, and the exit status is non-zero, with
# --screenshot as with a script.
screenshot_refused() {
    mkdir -p "$work/users"
    echo "my notes" >"$work/users/notes.txt"
    if timeout -k 10 120 "$shadelab" view --size 64x36 --frames 2 --screenshot "$work/users" >"$work/refused.log" 2>&1 </dev/null; then
        echo "exit status 0 though the screenshot was refused"
        return 1
    fi
    grep -q "screenshot failed: .*will not replace a folder holding 'notes.txt'" "$work/refused.log" ||
        { echo "no reason given: $(tail -n 1 "$work/refused.log")"; return 1; }
    [ "$(cat "$work/users/notes.txt")" = "my notes" ] || { echo "the user's file changed"; return 1; }
}
check "--screenshot into a user's folder: refused, non-zero exit, the folder intact" screenshot_refused

# script_refused NEEDLE SCRIPT-FILE: view --script refuses it before a window opens, in one line.
script_refused() {
    local needle=$1 script=$2
    local out
    out=$(timeout -k 10 60 "$shadelab" view --size 64x36 --frames 2 --script "$script" 2>&1 </dev/null)
    local rc=$?
    [ $rc -ne 0 ] && [ $rc -lt 124 ] || { echo "exit status $rc"; return 1; }
    [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || { echo "more than one line: $out"; return 1; }
    printf '%s\n' "$out" | grep -q -- "$needle" || { echo "unexpected message: $out"; return 1; }
}
check "--script /dev/zero: refused at its size limit" script_refused "is larger than the 1 MiB a script may have" /dev/zero
for line in "0 wheel 1e308" "0 wheel nan" "0 drag left 1e6 0" "0 drag middle 0 inf" "0 hold W 0" "0 hold W 99999999" \
    "99999999 key P" "-1 key P"; do
    printf '%s\n' "$line" >"$work/bounded.txt"
    check "script line '$line' refused with its bounds" script_refused "bounded.txt:1: " "$work/bounded.txt"
done

# The camera pushed to every limit (the farthest dolly, the largest drags): the screenshot's
# scene.json is still a scene file, finite, that render takes.
camera_at_its_limits() {
    {
        echo "0 wheel -1000"
        # One drag a frame: drags within a frame add up, with the last one's button.
        for f in 1 3 5 7 9; do echo "$f drag middle 100000 -100000"; echo "$((f + 1)) drag left 100000 100000"; done
        echo "11 screenshot $work/limits"
    } >"$work/limits.txt"
    view "$work/limits.log" --size 64x36 --frames 13 --script "$work/limits.txt" || return 1
    python3 - "$work/limits/scene.json" <<'PY' || return 1
import json, math, sys
camera = json.load(open(sys.argv[1]))["camera"]
values = camera["position"] + camera["target"] + [v for row in camera["view_matrix"] for v in row]
if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
    sys.exit(f"camera not finite: {camera}")
if max(abs(v) for v in camera["position"] + camera["target"]) > 1e9:
    sys.exit(f"camera beyond a scene file's 1e9: {camera['position']}")
PY
    render --scene "$work/limits/scene.json" --size 16x16 --out "$work/limits_render"
}
check "the camera at its limits: scene.json stays a scene file that render takes" camera_at_its_limits

# --view NAME starts in that view: the normal view's picture is far from the lit image. An unknown
# name, or a view the method lacks, is refused with one line before a window opens.
first_view() {
    view "$work/first_view.log" --size 96x60 --view normal --frames 3 --screenshot "$work/first_view" || return 1
    # The frame times' spread and the frame rate, printed at exit (the overlay shows them too).
    grep -q "frame (GPU) p50 [0-9.]*, p95 [0-9.]*, p99 [0-9.]* ms; CPU frame p50 [0-9.]* ms ([0-9.]* fps)" \
        "$work/first_view.log" || { echo "no frame-time percentiles: $(tail -n 1 "$work/first_view.log")"; return 1; }
    if $compare "$work/first_view/presented.png" "$work/first_view/color.png" 32 >/dev/null; then
        echo "the normal view presented the lit image"
        return 1
    fi
    local out rc
    out=$("$shadelab" view --view bogus 2>&1)
    rc=$?
    [ $rc -eq 2 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] &&
        printf '%s\n' "$out" | grep -q "is not one of lit, position, .*, error-bound$" ||
        { echo "an unknown view: exit $rc, $out"; return 1; }
    out=$("$shadelab" view --view error-bound 2>&1)
    rc=$?
    [ $rc -eq 2 ] && printf '%s\n' "$out" | grep -q "deferred has no error-bound view" ||
        { echo "a view the method lacks: exit $rc, $out"; return 1; }
}
check "--view NAME: the first frame shows it; an unknown one, or one the method lacks, refused; frame-time percentiles at exit" first_view

# --fullscreen fills Xvfb's screen (1280x800, as ctest starts it): the screenshot is that size.
fullscreen() {
    view "$work/fullscreen.log" --fullscreen --frames 2 --screenshot "$work/fullscreen" || return 1
    python3 - "$work/fullscreen/timings.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
if (t["width"], t["height"]) != (1280, 800):
    sys.exit(f"fullscreen at {t['width']}x{t['height']}, not the screen's 1280x800")
PY
}
check "--fullscreen: the window is the screen's size" fullscreen

# The overlay: F1 hides it (what the window showed, window.png, is then the picture alone); after a
# resize to 1x1 and back it is drawn, and its panel starts at the window's top left corner (kept
# inside the window, not left above it where the 1x1 window pushed it).
overlay_bounds() {  # A.png B.png: the box where they differ, as "x0 y0 x1 y1", or "none"
    python3 - "$1" "$2" <<PY
import sys
sys.path.insert(0, "$source_dir/tests")
from png_compare import read_png
(w, h, a), (_, _, b) = read_png(sys.argv[1]), read_png(sys.argv[2])
xs, ys = [], []
for i in range(w * h):
    if max(abs(a[3 * i + c] - b[3 * i + c]) for c in range(3)) > 8:
        xs.append(i % w), ys.append(i // w)
print(f"{min(xs)} {min(ys)} {max(xs)} {max(ys)}" if xs else "none")
PY
}
overlay_toggle() {
    printf '1 key F1\n3 screenshot %s\n' "$work/overlay_hidden" >"$work/overlay_hidden.txt"
    view "$work/overlay_hidden.log" --size 320x200 --frames 5 --script "$work/overlay_hidden.txt" || return 1
    local box
    box=$(overlay_bounds "$work/overlay_hidden/window.png" "$work/overlay_hidden/presented.png") || return 1
    [ "$box" = none ] || { echo "F1 left the overlay drawn at $box"; return 1; }
    printf '1 resize 1 1\n3 resize 320 200\n6 screenshot %s\n' "$work/overlay_back" >"$work/overlay_back.txt"
    view "$work/overlay_back.log" --size 320x200 --frames 8 --script "$work/overlay_back.txt" || return 1
    box=$(overlay_bounds "$work/overlay_back/window.png" "$work/overlay_back/presented.png") || return 1
    read -r x0 y0 x1 y1 <<<"$box"
    [ "$box" != none ] && [ "$x0" -le 16 ] && [ "$y0" -le 16 ] ||
        { echo "after 1x1 and back the overlay is at $box, not from the top left"; return 1; }
}
check "the overlay: F1 hides it; after a resize to 1x1 and back it is inside the window" overlay_toggle

# A frame that holds the GPU for seconds (deferred-naive, 65 536 lights, about 5 s a frame here)
# does not hold the window: after a second the title and stderr say how long it has been on the
# GPU, and Escape, sent by xdotool while it runs, closes the window within a second, not waiting
# for the frame. Catches: the loop blocked on the frame's fence or in presentation, the exit
# waiting for the device, no word of the slow frame.
slow_frame_escape() {
    command -v xdotool >/dev/null || { echo "xdotool is not installed (tools/setup.sh installs it)"; return 1; }
    local log=$work/slow.log
    "$shadelab" view --validate --scene "$source_dir/assets/many_lights.json" --lights 65536 --cutoff 0 \
        --method deferred-naive --size 160x90 >"$log" 2>&1 </dev/null &
    local pid=$! i
    for i in $(seq 1 600); do  # up to a minute for the window and its first second on the GPU
        grep -q "frame 0 on the GPU for" "$log" && break
        kill -0 $pid 2>/dev/null || { echo "the viewer ended first: $(tail -n 1 "$log")"; return 1; }
        sleep 0.1
    done
    local window title
    window=$(xdotool search --pid $pid | head -n 1)
    [ -n "$window" ] || { kill $pid; echo "no window of the viewer's found"; return 1; }
    title=$(xdotool getwindowname "$window")
    [[ $title == *"frame 0 on the GPU for"* ]] || { kill $pid; echo "title during the slow frame: $title"; return 1; }
    # Timed to the viewer's closing line, not to the process's end: the kernel frees the process's
    # memory in its last thread to exit, which is Mesa's shader-cache writer, at SCHED_IDLE; on a busy
    # machine that takes seconds after the viewer is done (measured: 2-8 s beside three busy loops).
    local start=$(date +%s%N) ms=-1
    xdotool windowfocus --sync "$window" key Escape
    for i in $(seq 1 500); do
        grep -q "closed with 1 frame still on the GPU" "$log" && { ms=$((($(date +%s%N) - start) / 1000000)); break; }
        kill -0 $pid 2>/dev/null || break
        sleep 0.01
    done
    wait $pid
    local rc=$?
    [ $rc -eq 0 ] || { echo "exit status $rc: $(tail -n 1 "$log")"; return 1; }
    [ $ms -ge 0 ] || { echo "the exit did not say it left a frame on the GPU: $(tail -n 1 "$log")"; return 1; }
    [ $ms -le 1000 ] || { echo "Escape took $ms ms to close the window"; return 1; }
    ! grep -q "^vulkan \(error\|warning\)" "$log" || { echo "validation: $(grep -m1 "^vulkan" "$log")"; return 1; }
}
check "a slow frame: its progress in the title and on stderr; Escape during it closes within a second" slow_frame_escape

# --benchmark S: S seconds on the fixed path, then one line and a file whose numbers are finite and
# agree with each other (the frames counted, the passes the method's and the presentation, its
# share its median over the frame's). Combined with --frames, or --benchmark-out alone: refused.
benchmark_file() {
    local log=$work/benchmark.log out=$work/benchmark.json
    view "$log" --size $size --benchmark 2 --benchmark-out "$out" || return 1
    grep -q "^shadelab view: benchmark 2 s, [0-9]* frames measured, .* fps; GPU frame p50 .*; wrote $out" "$log" ||
        { echo "no benchmark line: $(tail -n 1 "$log")"; return 1; }
    [ ! -e "$out.partial" ] || { echo "$out.partial left behind"; return 1; }
    python3 - "$out" <<'PY' || return 1
import json, math, sys
r = json.load(open(sys.argv[1]))
def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)
each = r["gpu_frame_ms_each"]
if r["benchmark"]["frames"] != len(each) or len(each) < 1:
    sys.exit(f"frames {r['benchmark']['frames']} against {len(each)} frame times")
if not all(finite(v) and v > 0 for v in each):
    sys.exit("a frame time not finite and positive")
g = r["gpu_frame_ms"]
if not (g["min"] <= g["median"] <= g["p95"] <= g["p99"] <= g["max"]):
    sys.exit(f"the GPU frame's quantiles out of order: {g}")
names = [p["name"] for p in r["passes"]]
if sorted(names) != sorted(["culling", "gbuffer", "lighting", "present"]):
    sys.exit(f"passes {names}")
present = next(p for p in r["passes"] if p["name"] == "present")["median"]
if abs(r["present_share"] - present / g["median"]) > 1e-12:
    sys.exit(f"present_share {r['present_share']} is not {present} / {g['median']}")
if (r["width"], r["height"], r["method"]) != (160, 90, "deferred") or not finite(r["fps"]) or r["fps"] <= 0:
    sys.exit(f"{r['width']}x{r['height']} {r['method']} fps {r['fps']}")
PY
    local msg rc
    msg=$("$shadelab" view --benchmark 1 --frames 3 2>&1)
    rc=$?
    [ $rc -eq 2 ] && [[ $msg == *"not with --frames or --script"* ]] || { echo "--benchmark with --frames: exit $rc, $msg"; return 1; }
    msg=$("$shadelab" view --benchmark-out "$work/x.json" 2>&1)
    rc=$?
    [ $rc -eq 2 ] && [[ $msg == *"--benchmark-out needs --benchmark"* ]] || { echo "--benchmark-out alone: exit $rc, $msg"; return 1; }
}
check "--benchmark: one line, and a file of consistent frame and pass times; wrong combinations refused" benchmark_file

# A heat map view draws its colour bar in the overlay: where window.png differs from the picture
# (presented.png), the bar's dark blue (heat 0) and green (heat 1/2) appear, colours the picture,
# every tile red at cutoff 0, does not have. Catches: no bar, or a bar in other colours than the map's.
colour_bar() {
    view "$work/bar.log" --size 640x360 --view evaluations --cutoff 0 --frames 6 --screenshot "$work/bar" || return 1
    python3 - "$work/bar/window.png" "$work/bar/presented.png" <<PY
import sys
sys.path.insert(0, "$source_dir/tests")
from png_compare import read_png
(w, h, win), (_, _, pic) = read_png(sys.argv[1]), read_png(sys.argv[2])
stops = {"heat 0": (13, 13, 115), "heat 1/2": (26, 217, 51)}  # shared.h's HEAT_STOP_0 and _2, as bytes
found = {name: 0 for name in stops}
for i in range(w * h):
    a, b = win[3 * i:3 * i + 3], pic[3 * i:3 * i + 3]
    if max(abs(a[c] - b[c]) for c in range(3)) <= 8:
        continue
    for name, rgb in stops.items():
        if max(abs(a[c] - rgb[c]) for c in range(3)) <= 3:
            found[name] += 1
if min(found.values()) < 4:
    sys.exit(f"the overlay's colour bar: pixels of each stop {found}")
PY
}
check "a heat map view's colour bar, in the map's colours, in the overlay" colour_bar

# The panel's settings, as a script's `set` lines change them (the same path as the widgets): the
# screenshot's scene.json holds them and render --scene of it gives the same color.exr. An edit
# past the memory budget is undone and said; one out of bounds is refused before a window opens.
set_lines() {
    printf '%s\n' "1 set method deferred-tree" "1 set error 0.25" "2 set lights 64" "2 set cutoff 0.001" \
        "3 set exposure 2" "3 set view error-bound" "7 screenshot $work/set" >"$work/set.txt"
    view "$work/set.log" --size $size --frames 9 --script "$work/set.txt" || return 1
    python3 - "$work/set" <<'PY' || return 1
import json, sys
s, t = json.load(open(sys.argv[1] + "/scene.json")), json.load(open(sys.argv[1] + "/timings.json"))
got = (t["method"], s["attenuation"]["tree_error"], s["attenuation"]["cutoff"], s["image"]["exposure"], t["lights"])
if got != ("deferred-tree", 0.25, 0.001, 2.0, 65):  # 64 generated, and the default scene's parallel light
    sys.exit(f"method, E, cutoff, exposure, lights: {got}")
PY
    render --scene "$work/set/scene.json" --method deferred-tree --out "$work/set_render" || return 1
    cmp -s "$work/set/color.exr" "$work/set_render/color.exr" || { echo "color.exr differs from render's"; return 1; }
    printf '1 set lights 1000000\n' >"$work/set_big.txt"
    view "$work/set_big.log" --size $size --frames 3 --max-memory 64M --script "$work/set_big.txt" || return 1
    grep -q "shadelab view: not changed: " "$work/set_big.log" || { echo "the edit past the budget was not said"; return 1; }
    printf '1 set cutoff 2\n' >"$work/set_bad.txt"
    local msg rc
    msg=$("$shadelab" view --script "$work/set_bad.txt" 2>&1)
    rc=$?
    [ $rc -eq 2 ] && [[ $msg == *"set_bad.txt:1: set cutoff: '2' is not a number in 0..1"* ]] ||
        { echo "a cutoff of 2: exit $rc, $msg"; return 1; }
}
check "set lines: the settings reach the frame and its screenshot; past the budget undone; out of bounds refused" set_lines

# frames_later WINDOW N: waits until the frame number in the window's title ("... - frame K: T ms",
# the last finished frame) has grown by N, so that what was sent before has been through a frame.
frames_later() {
    local start="" now i
    for i in $(seq 1 900); do
        now=$(xdotool getwindowname "$1" 2>/dev/null | sed -n 's/.* - frame \([0-9]*\): .*/\1/p')
        [ -z "$start" ] && start=$now
        [ -n "$now" ] && [ "$now" -ge $((start + $2)) ] && return 0
        sleep 0.1
    done
    echo "the title's frame number did not grow by $2 in 90 s: $(xdotool getwindowname "$1" 2>/dev/null)"
    return 1
}

# The widgets themselves, by the mouse and keyboard (xdotool): the settings header opened, the
# cutoff field clicked, 0.01 typed and Enter, then a left drag at the window's centre, which must
# orbit, then P; each step waits for frames to pass. The positions are the panel's at text scale
# 0.75 (windows up to 540 rows high): a change of the panel's layout moves them. Catches: widgets
# that show but do not apply, a panel that takes the mouse away from the picture, keys typed into
# a field taken as viewer keys ('0', '1': methods), Enter lost in a frame longer than the key
# press (ImGui 1.86 sees only what is down when a frame starts).
panel_widgets() {
    command -v xdotool >/dev/null || { echo "xdotool is not installed (tools/setup.sh installs it)"; return 1; }
    local log=$work/widgets.log
    "$shadelab" view --validate --size 960x540 --screenshot "$work/widgets" >"$log" 2>&1 </dev/null &
    local pid=$! window i
    # Up to a minute: CI runs this beside the sanitizer build, on both cores.
    for i in $(seq 1 600); do
        window=$(xdotool search --pid $pid 2>/dev/null | head -n 1)
        [ -n "$window" ] && break
        kill -0 $pid 2>/dev/null || { echo "the viewer ended first: $(tail -n 1 "$log")"; return 1; }
        sleep 0.1
    done
    [ -n "$window" ] || { kill $pid; echo "no window within a minute: $(tail -n 1 "$log")"; return 1; }
    # The first frames (pipelines compiled, the panel at its size), then each step through frames.
    frames_later "$window" 3 || { kill $pid; return 1; }
    xdotool windowfocus --sync "$window"
    xdotool mousemove --window "$window" 60 50 click 1
    frames_later "$window" 4 || { kill $pid; return 1; }
    xdotool mousemove --window "$window" 60 108 click 1
    frames_later "$window" 4 || { kill $pid; return 1; }
    xdotool type --delay 150 "0.01"
    xdotool key Return
    frames_later "$window" 4 || { kill $pid; return 1; }
    # A left drag at the window's centre orbits the camera (the panel takes the mouse only over itself).
    xdotool mousemove --window "$window" 480 270 mousedown 1
    for i in 1 2 3 4 5; do xdotool mousemove_relative 20 0; sleep 0.05; done
    xdotool mouseup 1
    frames_later "$window" 4 || { kill $pid; return 1; }
    xdotool mousemove --window "$window" 900 500 key P
    for i in $(seq 1 300); do [ -f "$work/widgets/scene.json" ] && break; sleep 0.1; done
    xdotool key Escape
    wait $pid || { echo "exit status $?: $(tail -n 1 "$log")"; return 1; }
    ! grep -q "^vulkan \(error\|warning\)" "$log" || { echo "validation: $(grep -m1 "^vulkan" "$log")"; return 1; }
    python3 - "$work/widgets" <<'PY'
import json, sys
s, t = json.load(open(sys.argv[1] + "/scene.json")), json.load(open(sys.argv[1] + "/timings.json"))
if (s["attenuation"]["cutoff"], t["method"]) != (0.01, "deferred"):
    sys.exit(f"cutoff {s['attenuation']['cutoff']}, method {t['method']}: not the 0.01 typed, or a typed key taken")
# The default scene's camera sits at x = 0, as its target does; a drag of 100 px of 540 turns it
# by 33 degrees about the target, so its x moves by more than half its distance to the target.
eye, target = s["camera"]["position"], s["camera"]["target"]
if abs(eye[0] - target[0]) < 1.0:
    sys.exit(f"the drag at the centre did not orbit: eye {eye}, target {target}")
PY
}
check "the panel's widgets: a cutoff typed into its field and Enter reach the frame; a drag at the centre orbits" panel_widgets

# GLFW's own words when it cannot start (a display that is not there).
glfw_words() {
    local out rc
    out=$(DISPLAY=:4242 "$shadelab" view 2>&1)
    rc=$?
    [ $rc -ne 0 ] && printf '%s\n' "$out" | grep -q "cannot initialise GLFW: ..*" ||
        { echo "exit $rc: $out"; return 1; }
}
check "GLFW's reason in 'cannot initialise GLFW'" glfw_words

finish
