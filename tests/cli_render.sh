#!/usr/bin/env bash
# `shadelab render` on the embedded default scene, small and fast, against the README's output
# contract: the five files, timings.json and scene.json keys, replacing an earlier --out, the
# reference method, and the fp16 G-buffer's fallback.
#
# usage: cli_render.sh SHADELAB
set -u

if [ $# -ne 1 ]; then
    echo "usage: $0 SHADELAB" >&2
    exit 2
fi
shadelab=$1

work=$(mktemp -d "${TMPDIR:-/tmp}/shadelab_cli_render.XXXXXX") || exit 2
trap 'rm -rf "$work"' EXIT
out="$work/out"
log="$work/log.txt"
all_files="color.exr aov.exr color.png scene.json timings.json"

. "$(dirname "$0")/cli_common.sh"  # check, finish

# render ARGS...: shadelab render ARGS, output in $log; fails with the log's last line.
render() {
    timeout -k 10 300 "$shadelab" render "$@" >"$log" 2>&1 </dev/null
    local rc=$?
    [ $rc -eq 0 ] && return 0
    echo "exit status $rc: $(tail -n 1 "$log")"
    return 1
}

# json FILE EXPR: succeeds when the Python expression EXPR is true, with d the parsed FILE;
# num(x) is "x is a number (not a bool)".
json() {
    python3 - "$1" "$2" <<'EOF'
import json, sys
path, expr = sys.argv[1], sys.argv[2]
def num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)
def vec3(x):
    return isinstance(x, list) and len(x) == 3 and all(num(c) for c in x)
try:
    with open(path) as f:
        d = json.load(f)
    ok = eval(f"({expr})")
except Exception as e:
    sys.exit(f"{path}: {type(e).__name__}: {e}")
if not ok:
    sys.exit(f"{path}: false: {expr}")
EOF
}

# exr_channels FILE NAME...: the EXR's header lists exactly these channels, each FLOAT (type 2).
exr_channels() {
    python3 - "$@" <<'EXR'
import struct, sys
path, want = sys.argv[1], sorted(sys.argv[2:])
data = open(path, "rb").read()
if data[:4] != b"\x76\x2f\x31\x01":
    sys.exit(f"{path}: not an OpenEXR file")
key = b"channels\0chlist\0"
at = data.index(key) + len(key)
size = struct.unpack_from("<i", data, at)[0]
chlist, got = data[at + 4:at + 4 + size], []
while chlist and chlist[0] != 0:
    name, chlist = chlist.split(b"\0", 1)
    pixel_type = struct.unpack_from("<i", chlist, 0)[0]
    chlist = chlist[16:]
    if pixel_type != 2:
        sys.exit(f"{path}: channel {name.decode()} is not FLOAT")
    got.append(name.decode())
if sorted(got) != want:
    sys.exit(f"{path}: channels {sorted(got)}, expected {want}")
EXR
}

# files_written DIR FILE...: each FILE is in DIR and non-empty, and nothing named DIR.shadelab-*
# (staging folder, old output, lock file) is left.
files_written() {
    local dir=$1 f missing=()
    shift
    for f in "$@"; do
        [ -s "$dir/$f" ] || missing+=("$f")
    done
    if [ ${#missing[@]} -ne 0 ]; then
        echo "missing or empty in $dir: ${missing[*]}"
        return 1
    fi
    local left
    if left=$(compgen -G "$dir.shadelab-*"); then
        echo "left behind: $left"
        return 1
    fi
}

check "render default scene (--size 160x90 --validate --frames 2)" \
    render --size 160x90 --validate --frames 2 --out "$out"
check "five output files, non-empty, no .partial left" files_written "$out" $all_files

t="$out/timings.json"
check "timings.json parses" json "$t" 'isinstance(d, dict)'
check "timings: device and driver" json "$t" \
    'all(isinstance(d[k], str) and d[k] for k in ("device", "driver"))'
check "timings: method is deferred" json "$t" 'd["method"] == "deferred"'
check "timings: width 160, height 90" json "$t" 'd["width"] == 160 and d["height"] == 90'
check "timings: lights > 0" json "$t" 'num(d["lights"]) and d["lights"] > 0'
check "timings: passes_ms.gbuffer and .lighting > 0" json "$t" \
    'all(num(d["passes_ms"][p]) and d["passes_ms"][p] > 0 for p in ("gbuffer", "lighting"))'
check "timings: total_ms > 0" json "$t" 'num(d["total_ms"]) and d["total_ms"] > 0'
check "timings: validation.errors == 0" json "$t" 'd["validation"]["errors"] == 0'

# The numbers, not just their presence (catches: passes_ms or total_ms from the wrong frame or
# query slot, the efficiency upside down). The passes tile the frame, so per frame they sum to
# the total; over --frames 2 the medians are means, which sum the same way.
check "timings: total_ms is the sum of passes_ms" json "$t" \
    'abs(d["total_ms"] - sum(d["passes_ms"].values())) <= 1e-9 * d["total_ms"]'
check "timings: each pass median between its min and max" json "$t" \
    'all(p["min_ms"] <= d["passes_ms"][p["name"]] <= p["max_ms"] for p in d["passes"])'
check "timings: culling_efficiency = pairs in range / evaluations, in (0, 1]" json "$t" \
    'abs(d["culling_efficiency"] - d["light_pixel_pairs_in_range"] / d["light_pixel_evaluations"]) < 1e-12 and 0 < d["culling_efficiency"] <= 1'

s="$out/scene.json"
check "scene.json parses" json "$s" 'isinstance(d, dict)'
check "scene: camera.position" json "$s" 'vec3(d["camera"]["position"])'
check "scene: shading.specular" json "$s" 'd["shading"]["specular"] in ("phong", "blinn-phong")'
check "scene: attenuation.model" json "$s" \
    'd["attenuation"]["model"] in ("none", "inverse-square", "polynomial")'
check "scene: fog.enabled" json "$s" 'isinstance(d["fog"]["enabled"], bool)'
check "scene: background" json "$s" 'vec3(d["background"])'
check "scene: lights, each with type and color" json "$s" \
    'isinstance(d["lights"], list) and len(d["lights"]) > 0 and
     all(l["type"] in ("point", "directional") and vec3(l["color"]) for l in d["lights"])'
check "scene: point lights with position and range (number or null)" json "$s" \
    'all(vec3(l["position"]) and (l["range"] is None or num(l["range"]))
         for l in d["lights"] if l["type"] == "point")'
check "scene: directional lights with direction" json "$s" \
    'all(vec3(l["direction"]) for l in d["lights"] if l["type"] == "directional")'

check "color.exr: R G B A" exr_channels "$out/color.exr" R G B A
check "aov.exr: P, N, albedo, specular, shininess, A" exr_channels "$out/aov.exr" P.X P.Y P.Z N.X N.Y N.Z \
    albedo.R albedo.G albedo.B specular.R specular.G specular.B shininess A
check "scene: camera matrices and size" json "$s" \
    'len(d["camera"]["view_matrix"]) == 4 and len(d["camera"]["projection_matrix"]) == 4 and d["camera"]["size"] == [160, 90]'
check "scene: shading weights, attenuation and fog parameters" json "$s" \
    'all(num(d["shading"][k]) for k in ("alpha", "beta", "gamma")) and vec3(d["shading"]["ambient"]) and all(num(d["attenuation"][k]) for k in ("kc", "kl", "kq")) and num(d["fog"]["start"]) and num(d["fog"]["end"]) and vec3(d["fog"]["color"])'

# Rendering again into the same --out replaces it: a different size shows the new files are there.
check "re-render into the same --out (--size 80x45)" render --size 80x45 --out "$out"
check "re-render: five files, no .partial left" files_written "$out" $all_files
check "re-render: timings.json is the new one (width 80)" json "$out/timings.json" \
    'd["width"] == 80 and d["height"] == 45'
check "re-render: nothing left beside --out" \
    bash -c '[ "$(ls -A "$1" | grep -vx -e out -e log.txt)" = "" ] || { ls -A "$1"; exit 1; }' _ "$work"

ref="$work/ref"
check "render --method reference" render --size 160x90 --validate --method reference --out "$ref"
# aov.exr is promised for deferred methods only, so it is not asked of the reference here.
check "reference: color, scene and timings files, no .partial left" \
    files_written "$ref" color.exr color.png scene.json timings.json
check "reference: timings method is reference" json "$ref/timings.json" 'd["method"] == "reference"'
check "reference: validation.errors == 0" json "$ref/timings.json" 'd["validation"]["errors"] == 0'

# --gbuffer fp16 where the scene reaches beyond what half floats hold (a sphere 70000 to 76000
# units away): one warning line, an fp32 render, and timings.json says so.
far="$work/far.json"
cat >"$far" <<'JSON'
{
  "image": {"width": 64, "height": 48},
  "camera": {"position": [0, 0, 0], "target": [0, 0, -73000], "fov_y": 6, "near": 100, "far": 200000},
  "objects": [{"type": "sphere", "radius": 3000, "translation": [0, 0, -73000]}],
  "lights": [{"type": "point", "position": [5000, 5000, -68000], "intensity": 1e8}]
}
JSON
check "render a far scene with --gbuffer fp16" render --scene "$far" --gbuffer fp16 --out "$work/far"
check "far scene: one warning line naming the fp16 limit" \
    bash -c '[ "$(grep -c "warning: --gbuffer fp16: .*65504" "$1")" = 1 ]' _ "$log"
check "far scene: timings say fp32, requested fp16, and why" json "$work/far/timings.json" \
    'd["gbuffer_precision"] == "fp32" and d["gbuffer_requested"] == "fp16" and "65504" in d["gbuffer_fallback"]'
check "default scene with --gbuffer fp16 keeps fp16" render --size 80x45 --gbuffer fp16 --out "$work/near"
check "default scene: fp16, no fallback, no warning" json "$work/near/timings.json" \
    'd["gbuffer_precision"] == "fp16" and d["gbuffer_requested"] == "fp16" and d["gbuffer_fallback"] is None'
check "default scene: no fp16 warning" bash -c '! grep -q "warning: --gbuffer" "$1"' _ "$log"

# png FILE EXPR: succeeds when EXPR is true, with px the PNG's bytes (8-bit RGB, filters undone).
png() {
    python3 - "$1" "$2" <<'PNG'
import struct, sys, zlib
path, expr = sys.argv[1], sys.argv[2]
data = open(path, "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit(f"{path}: not a PNG")
at, idat = 8, b""
while at < len(data):
    length, kind = struct.unpack_from(">I4s", data, at)
    body = data[at + 8:at + 8 + length]
    if kind == b"IHDR":
        width, height, depth, colour = struct.unpack_from(">IIBB", body)
    elif kind == b"IDAT":
        idat += body
    at += 12 + length
if (depth, colour) != (8, 2):
    sys.exit(f"{path}: not 8-bit RGB")
raw, stride, px, prev = zlib.decompress(idat), 3 * width, [], [0] * (3 * width)
for y in range(height):
    kind, row = raw[y * (stride + 1)], list(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a, b, c = (row[i - 3] if i >= 3 else 0), prev[i], (prev[i - 3] if i >= 3 else 0)
        p = a + b - c
        pred = [0, a, b, (a + b) // 2, a if abs(p - a) <= min(abs(p - b), abs(p - c)) else b if abs(p - b) <= abs(p - c) else c][kind]
        row[i] = (row[i] + pred) & 255
    px += row
    prev = row
if not eval(expr):
    sys.exit(f"{path}: false: {expr}")
PNG
}

# Without --exposure (and the default scene has no image.exposure) color.png's exposure is the
# automatic one, recorded in timings.json and scene.json alike, and render --scene of that
# scene.json makes the same color.png, bit for bit (catches: the default left at 1, the two files
# disagreeing, the recorded value not the one used). --exposure 1 keeps the raw scale.
check "timings: png_exposure is scene.json's image.exposure, not 1" python3 -c '
import json, sys
t, s = (json.load(open(p)) for p in sys.argv[1:])
e = t.get("png_exposure")
recorded = s["image"].get("exposure")
if not isinstance(e, float) or e != recorded or e == 1.0:
    sys.exit(f"png_exposure {e!r}, image.exposure {recorded!r}")' "$out/timings.json" "$out/scene.json"
again="$work/again"
check "render --scene DIR/scene.json" render --scene "$out/scene.json" --out "$again"
check "  makes the same color.png" cmp "$out/color.png" "$again/color.png"
raw="$work/raw"
check "render --exposure 1" render --size 64x36 --exposure 1 --out "$raw"
check "  png_exposure 1" json "$raw/timings.json" 'd["png_exposure"] == 1'

# --check-pixels: the model at K pixels, reported in timings.json; for deferred-tree with the
# pixels beyond their proven bound (none). Catches: the flag parsed but no check made, or the
# check's numbers not written.
checked="$work/checked"
check "render --method deferred-tree --check-pixels 64" \
    render --size 64x36 --method deferred-tree --lights 300 --cutoff 0 --tree-min-lights 0 --check-pixels 64 \
    --out "$checked"
check "  sampled_reference: 64 pixels, errors within E, none beyond the bound" json "$checked/timings.json" \
    'd["sampled_reference"]["pixels_requested"] == 64 and 0 < d["sampled_reference"]["pixels_compared"] <= 64 and 0 <= d["sampled_reference"]["max_relative"] <= 0.05 and d["sampled_reference"]["pixels_over_bound"] == 0'

# deferred-tree below --tree-min-lights (default 2048) point lights: every light, exactly, by
# deferred-naive's passes, said on stderr and in timings.json, scene.json recording the setting;
# with the cut forced (0), the light_cut pass runs. Catches: the fall-back not taken or taken
# silently, the flag parsed but not applied.
few="$work/few"
check "render --method deferred-tree, 300 lights: every light" \
    render --size 64x36 --method deferred-tree --lights 300 --cutoff 0 --out "$few"
check "  stderr says deferred-naive's passes shade it" grep -q "shades with deferred-naive's passes: fewer than 2048" "$log"
check "  timings.json: the fall-back, deferred-naive's passes, a bound of 0" json "$few/timings.json" \
    '"fewer than 2048 point lights" in d["light_tree"]["fallback"] and sorted(d["passes_ms"]) == ["gbuffer", "lighting"] and d["light_tree"]["error_bound_max"] == 0'
check "  scene.json: tree_min_lights 2048" json "$few/scene.json" 'd["attenuation"]["tree_min_lights"] == 2048'
check "  timings.json with --tree-min-lights 0: the cut" json "$checked/timings.json" \
    'd["light_tree"]["fallback"] is None and "light_cut" in d["passes_ms"] and d["light_tree"]["error_bound_max"] > 0'

# --exposure reaches color.png (catches: the flag parsed but not passed on). Exposure 1e-6 maps
# every radiance below 150 to byte 0 (sRGB: 12.92 x 255 x 1.5e-4 < 0.5); exposure 1 does not.
# --gbuffer fp16 reaches the renderer (catches: the flag parsed but fp32 rendered).
dim="$work/dim"
check "render --exposure 1e-6 --gbuffer fp16" render --size 64x36 --exposure 1e-6 --gbuffer fp16 --out "$dim"
check "color.png at exposure 1e-6 is black" png "$dim/color.png" 'max(px) == 0'
check "color.png at exposure 1 is not" png "$raw/color.png" 'max(px) > 0'
fp32_bytes=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["gbuffer_bytes_per_pixel"])' "$out/timings.json")
check "timings: --gbuffer fp16 rendered fp16, fewer bytes a pixel than fp32" json "$dim/timings.json" \
    "d[\"gbuffer_precision\"] == \"fp16\" and d[\"gbuffer_bytes_per_pixel\"] < ${fp32_bytes:-0}"

finish
