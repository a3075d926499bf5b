#!/usr/bin/env bash
# The pictures of docs/failure-cases.md: each a `shadelab render` of a scene of tests/scenes/, on
# lavapipe with validation on, its color.png copied to docs/failure-cases/. Regenerate after a
# change to a scene or a method:  bash tools/failure_gallery.sh [path/to/shadelab]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shadelab=${1:-$root/build/shadelab}
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}
scenes=$root/tests/scenes
gallery=$root/docs/failure-cases
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$gallery"

# picture NAME SCENE METHOD SIZE [more shadelab flags]
picture() {
    local name=$1 scene=$2 method=$3 size=$4
    shift 4
    "$shadelab" render --scene "$scenes/$scene" --method "$method" --size "$size" --validate --out "$work/$name" "$@" >/dev/null
    cp "$work/$name/color.png" "$gallery/$name.png"
    echo "$gallery/$name.png"
}

picture gouraud-highlight-gouraud failure_gouraud_highlight.json gouraud 96x96
picture gouraud-highlight-phong failure_gouraud_highlight.json forward-phong 96x96
picture floor-flat failure_mach_bands.json flat 160x90
picture floor-gouraud failure_mach_bands.json gouraud 160x90
picture floor-phong failure_mach_bands.json forward-phong 160x90
picture terminator-gouraud failure_terminator.json gouraud 160x90 --exposure 3
picture terminator-phong failure_terminator.json forward-phong 160x90 --exposure 3
picture light-inside failure_light_inside.json deferred 144x96
picture fog-step-gouraud failure_fog_step.json gouraud 144x96
picture grazing-floor failure_grazing_floor.json deferred 160x90 --exposure 20
# Area lights as point lights: the samples, and the integrals they converge to, at one exposure.
picture area-near-emitter-samples failure_area_near_emitter.json deferred-naive 128x128 --exposure 0.4
picture area-near-emitter-integral failure_area_near_emitter.json reference 128x128 --exposure 0.4 --area-lights integrals
picture area-strip-samples failure_area_strip.json deferred-naive 128x128 --exposure 2.5
picture area-strip-integral failure_area_strip.json reference 128x128 --exposure 2.5 --area-lights integrals
