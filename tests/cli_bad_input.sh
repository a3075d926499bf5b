#!/usr/bin/env bash
# Bad input to `shadelab render` (the README: one line naming the file and field): each case must exit non-zero without
# a crash, print exactly one line on stderr naming the file and the field (or the flag), and leave
# no output folder behind, complete or staged (OUT.shadelab-partial-*), nor its lock file.
#
# usage: cli_bad_input.sh SHADELAB SCENES_DIR
set -u

if [ $# -ne 2 ]; then
    echo "usage: $0 SHADELAB SCENES_DIR" >&2
    exit 2
fi
shadelab=$1
scenes=$2

work=$(mktemp -d "${TMPDIR:-/tmp}/shadelab_cli_bad_input.XXXXXX") || exit 2
trap 'rm -rf "$work"' EXIT

passed=0
failed=0
case_no=0

# expect_failure NAME OUT NEEDLE... -- COMMAND...
# Runs COMMAND and checks the failure contract: exit status in 1..127, stderr exactly one line,
# that line contains every NEEDLE, and nothing named OUT.shadelab-* exists afterwards, nor OUT unless
# it existed before the run.
expect_failure() {
    local name=$1 out=$2
    shift 2
    local needles=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do
        needles+=("$1")
        shift
    done
    shift # the "--"

    local out_existed=0
    [ -e "$out" ] && out_existed=1

    local err="$work/stderr.txt"
    timeout -k 10 120 "$@" >/dev/null 2>"$err" </dev/null
    local rc=$?

    local lines=()
    mapfile -t lines <"$err"
    local reasons=()
    if [ $rc -eq 0 ]; then
        reasons+=("exit status 0, expected non-zero")
    elif [ $rc -eq 124 ]; then
        reasons+=("timed out")
    elif [ $rc -ge 128 ]; then
        reasons+=("crashed (exit status $rc)")
    fi
    if [ ${#lines[@]} -ne 1 ] || [ -z "${lines[0]}" ]; then
        reasons+=("stderr has ${#lines[@]} lines, expected exactly one: $(paste -sd'|' "$err")")
    else
        local needle
        for needle in "${needles[@]}"; do
            [[ "${lines[0]}" == *"$needle"* ]] || reasons+=("stderr does not name '$needle': ${lines[0]}")
        done
    fi
    local left
    left=$(compgen -G "$out.shadelab-*") && reasons+=("left behind: $left")
    [ $out_existed -eq 0 ] && [ -e "$out" ] && reasons+=("$out was created")

    if [ ${#reasons[@]} -eq 0 ]; then
        echo "ok - $name"
        passed=$((passed + 1))
    else
        local joined
        joined=$(printf '%s; ' "${reasons[@]}")
        echo "not ok - $name: ${joined%; }"
        failed=$((failed + 1))
    fi
}

# bad NAME NEEDLE... -- RENDER_ARGS...
# `shadelab render RENDER_ARGS --out $work/outN`, a fresh N per case, checked by expect_failure;
# run through the command in render_prefix, if any (no_vulkan's).
render_prefix=()
bad() {
    local name=$1
    shift
    local needles=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do
        needles+=("$1")
        shift
    done
    shift
    case_no=$((case_no + 1))
    local out="$work/out$case_no"
    expect_failure "$name" "$out" "${needles[@]}" -- "${render_prefix[@]}" "$shadelab" render "$@" --out "$out"
}

# Scene files: the line names the file and the field.
bad "missing scene file" bad_does_not_exist.json -- --scene "$scenes/bad_does_not_exist.json"
mkdir "$work/bad_dir_scene.json"
bad "unreadable scene (a directory)" bad_dir_scene.json -- --scene "$work/bad_dir_scene.json"
bad "malformed JSON" bad_malformed.json "line 2" -- --scene "$scenes/bad_malformed.json"
bad "unknown top-level key" bad_unknown_key.json shinyness -- --scene "$scenes/bad_unknown_key.json"
bad "unknown nested key" bad_unknown_nested_key.json "objects[0].material.shinyness" -- \
    --scene "$scenes/bad_unknown_nested_key.json"
bad "wrong type (string for image.width)" bad_wrong_type.json image.width -- \
    --scene "$scenes/bad_wrong_type.json"
bad "negative shininess" bad_negative_shininess.json "objects[1].material.shininess" -- \
    --scene "$scenes/bad_negative_shininess.json"
bad "fog end < start" bad_fog_end_before_start.json fog.end -- \
    --scene "$scenes/bad_fog_end_before_start.json"
bad "zero-size image (image.width 0)" bad_zero_width.json image.width -- \
    --scene "$scenes/bad_zero_width.json"
bad "number 1e999 (inf)" bad_inf_number.json "lights[0].intensity" -- --scene "$scenes/bad_inf_number.json"

# glTF: a truncated file, and a scene file whose glTF reference is missing.
head -c 300 "$scenes/../gltf/textured_quad.gltf" > "$work/bad_truncated.gltf"
bad "truncated glTF" bad_truncated.gltf -- --scene "$work/bad_truncated.gltf"
printf '{"gltf": "bad_missing.gltf"}\n' > "$work/bad_gltf_ref.json"
bad "missing glTF referenced by a scene: the scene file, its key, the glTF" "bad_gltf_ref.json: gltf: " bad_missing.gltf \
    -- --scene "$work/bad_gltf_ref.json"

# Flags: the line names the flag.
bad "--size 0x10" --size -- --size 0x10
bad "--frames 0" --frames -- --frames 0
bad "--frames abc" --frames -- --frames abc
bad "--method bogus" --method -- --method bogus
bad "unknown flag --bogus" --bogus -- --bogus
bad "--lights -1" --lights -- --lights -1
# A flag given twice, and numbers with anything around them, are refused, never half-read
# (catches: the last value silently winning; strtol's "3" taken from "3x"). --size 16x16 keeps the
# render short where a bug lets it run.
bad "--frames given twice" --frames twice -- --frames 2 --frames 3 --size 16x16
bad "--validate given twice" --validate twice -- --validate --validate --size 16x16
bad "--frames 3x" --frames 3x -- --frames 3x --size 16x16
bad "--frames ' 3' (leading space)" --frames -- --frames " 3" --size 16x16
bad "--lights 7.5" --lights -- --lights 7.5 --size 16x16
bad "--tree-min-lights -1" --tree-min-lights -- --tree-min-lights -1 --size 16x16
bad "--tree-min-lights 1.5" --tree-min-lights -- --tree-min-lights 1.5 --size 16x16
bad "--exposure 2x" --exposure 2x -- --exposure 2x --size 16x16
bad "--cutoff 0.1.2" --cutoff -- --cutoff 0.1.2 --size 16x16
bad "--check-pixels on a forward method" --check-pixels "no G-buffer" -- --check-pixels 16 --method flat --size 16x16
bad "--check-pixels -1" --check-pixels -- --check-pixels -1 --size 16x16
bad "--size 16x16x" --size -- --size 16x16x
bad "--size '16x 16' (inner space)" --size -- --size "16x 16"
# The bench parses its flags and lists the same way.
case_no=$((case_no + 1))
expect_failure "bench --frames 2x" "$work/out$case_no" --frames 2x -- \
    "$shadelab" bench --quick --size 16x16 --frames 2x --out "$work/out$case_no"
case_no=$((case_no + 1))
expect_failure "bench --lights given twice" "$work/out$case_no" --lights twice -- \
    "$shadelab" bench --quick --size 16x16 --lights 4 --lights 8 --out "$work/out$case_no"
case_no=$((case_no + 1))
expect_failure "bench --lights 16,32x" "$work/out$case_no" --lights 32x -- \
    "$shadelab" bench --quick --size 16x16 --lights 16,32x --out "$work/out$case_no"
case_no=$((case_no + 1))
expect_failure "bench --lights 16, (trailing comma)" "$work/out$case_no" --lights -- \
    "$shadelab" bench --quick --size 16x16 --lights 16, --out "$work/out$case_no"

# Bounded resources (docs/scene-format.md, "Limits"): refused before the device opens, so these
# cases run without a Vulkan driver and fail in seconds.
no_vulkan() {
    render_prefix=(env -u VK_INSTANCE_LAYERS VK_DRIVER_FILES=/nonexistent/icd.json)
    bad "$@"
    render_prefix=()
}
no_vulkan "endless scene file (/dev/zero)" /dev/zero "64 MiB" -- --scene /dev/zero
gen='{"count": 1000000}'
printf '{"light_generators": [%s, %s, %s, %s, %s, %s, %s, %s, %s, %s]}\n' "$gen" "$gen" "$gen" "$gen" "$gen" "$gen" \
    "$gen" "$gen" "$gen" "$gen" > "$work/bad_ten_generators.json"
no_vulkan "ten generators of 1e6 lights" bad_ten_generators.json "light_generators[1].count" "1000000" -- \
    --scene "$work/bad_ten_generators.json"
sphere='{"type": "sphere", "tessellation": 4096}'
{
    printf '{"objects": [%s' "$sphere"
    for _ in $(seq 19); do printf ', %s' "$sphere"; done
    printf ']}\n'
} > "$work/bad_fine_spheres.json"
no_vulkan "twenty spheres at tessellation 4096" bad_fine_spheres.json "objects[0].tessellation" "memory budget of 4 GiB" \
    "--max-memory 4G" -- --scene "$work/bad_fine_spheres.json" --max-memory 4G
printf '{"asset": {"version": "2.0"}, "accessors": [{"componentType": 5126, "count": 67108864, "type": "VEC3"}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]}\n' \
    > "$work/bad_huge_accessor.gltf"
no_vulkan "1 KB glTF accessor of 2^26 elements" bad_huge_accessor.gltf "accessors[0]" "memory budget of 1 GiB" -- \
    --scene "$work/bad_huge_accessor.gltf" --max-memory 1G
no_vulkan "--size over 4096x4096 pixels" --size 16777216 -- --size 8192x4096
no_vulkan "--max-memory 2X" --max-memory "2X" -- --max-memory 2X

case_no=$((case_no + 1))
expect_failure "bench: the largest configuration over --max-memory" "$work/out$case_no" "objects[0].tessellation" \
    "--max-memory 1G" -- env -u VK_INSTANCE_LAYERS VK_DRIVER_FILES=/nonexistent/icd.json \
    "$shadelab" bench --tessellation 8,4096 --max-memory 1G --no-report --out "$work/out$case_no"

# Messages: numbers as people write them, raw bytes escaped, -0 as given.
bad "--cutoff 1e31" --cutoff "[0, 1e+30]" -- --cutoff 1e31
bad "--exposure -0" "--exposure: -0 is out of range [1e-06, 1e+06]" -- --exposure -0
case_no=$((case_no + 1))
expect_failure "bench --cutoff 1e31" "$work/out$case_no" "--cutoff" "[0, 1e+30]" -- \
    "$shadelab" bench --cutoff 1e31 --out "$work/out$case_no"
bad "--method with raw bytes" --method '\xFF\x01' -- --method $'\xff\x01'

# Found once the device is open, but still named: a texture wider than the device allows
# (lavapipe: 16384), from a PNG of 16385x1 in place of textured_quad.gltf's texture.
python3 - "$scenes/../gltf/textured_quad.gltf" "$work" <<'PY'
import json, struct, sys, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
width = 16385
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, 1, 8, 6, 0, 0, 0)) +
       chunk(b"IDAT", zlib.compress(b"\x00" + b"\xff" * 4 * width)) + chunk(b"IEND", b""))
open(sys.argv[2] + "/wide.png", "wb").write(png)
doc = json.load(open(sys.argv[1]))
doc["images"] = [{"uri": "wide.png"}]
json.dump(doc, open(sys.argv[2] + "/bad_wide_texture.gltf", "w"))
PY
bad "texture wider than the device allows" bad_wide_texture.gltf 'texture "wide.png"' 16385x1 -- \
    --scene "$work/bad_wide_texture.gltf" --size 16x16

# A dangling symbolic link as --out: refused before rendering, not after.
ln -s "$work/no_such_folder/out" "$work/dangling_out"
expect_failure "--out is a dangling symbolic link" "$work/dangling_out" dangling_out "does not exist" -- \
    env -u VK_INSTANCE_LAYERS VK_DRIVER_FILES=/nonexistent/icd.json "$shadelab" render --out "$work/dangling_out"

# The machine: no driver at all, or no device of that name.
case_no=$((case_no + 1))
expect_failure "no Vulkan device" "$work/out$case_no" Vulkan -- \
    env -u VK_INSTANCE_LAYERS VK_DRIVER_FILES=/nonexistent/icd.json \
    "$shadelab" render --size 16x16 --out "$work/out$case_no"
bad "--device no-such-gpu" no-such-gpu -- --size 16x16 --device no-such-gpu

# An --out folder holding a file shadelab did not write is refused, and the file kept.
keep="$work/keep_out"
mkdir "$keep"
echo "not shadelab's" >"$keep/keep.txt"
expect_failure "--out is a non-empty folder shadelab did not write" "$keep" "$keep" keep.txt -- \
    "$shadelab" render --size 16x16 --out "$keep"
if [ "$(cat "$keep/keep.txt" 2>/dev/null)" = "not shadelab's" ] && [ "$(ls -A "$keep")" = keep.txt ]; then
    echo "ok - --out folder still holds only keep.txt, intact"
    passed=$((passed + 1))
else
    echo "not ok - --out folder still holds only keep.txt, intact: it holds: $(ls -A "$keep" 2>&1 | paste -sd' ')"
    failed=$((failed + 1))
fi

# Only plain files of the contract's names may be replaced: a folder or a link under such a name
# is the user's, and refused with everything in it kept.
named_dir="$work/named_dir_out"
mkdir -p "$named_dir/color.exr"
echo "my thesis" >"$named_dir/color.exr/thesis.txt"
expect_failure "--out holds a folder named color.exr" "$named_dir" "$named_dir" color.exr -- \
    "$shadelab" render --size 16x16 --out "$named_dir"
if [ "$(cat "$named_dir/color.exr/thesis.txt" 2>/dev/null)" = "my thesis" ]; then
    echo "ok - color.exr/thesis.txt intact"
    passed=$((passed + 1))
else
    echo "not ok - color.exr/thesis.txt intact: $named_dir holds: $(ls -AR "$named_dir" 2>&1 | paste -sd' ')"
    failed=$((failed + 1))
fi
linked="$work/linked_out"
mkdir "$linked"
echo "my picture" >"$work/picture.png"
ln -s "$work/picture.png" "$linked/color.png"
expect_failure "--out holds a link named color.png" "$linked" "$linked" color.png -- \
    "$shadelab" render --size 16x16 --out "$linked"
if [ -L "$linked/color.png" ] && [ "$(cat "$work/picture.png")" = "my picture" ]; then
    echo "ok - the link color.png and its target intact"
    passed=$((passed + 1))
else
    echo "not ok - the link color.png and its target intact: $(ls -l "$linked" 2>&1 | paste -sd' ')"
    failed=$((failed + 1))
fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
