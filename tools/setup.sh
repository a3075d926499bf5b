#!/usr/bin/env bash
# Installs exactly the Debian 12 packages that build, run and test shadelab need.
# Idempotent: prints nothing and installs nothing when everything is already there.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libvulkan-dev vulkan-validationlayers mesa-vulkan-drivers  # loader, validation layers, lavapipe
  glslang-tools                                              # glslangValidator, shaders compile at build time
  libglm-dev nlohmann-json3-dev libtinygltf-dev libstb-dev   # header libraries
  libopenexr-dev                                             # EXR output
  libglfw3-dev libimgui-dev                                  # the viewer: window, overlay
  libgtest-dev python3 xvfb xauth xdotool                    # tests (python3 reads JSON in the CLI tests; the viewer's under Xvfb, keys sent by xdotool)
  clang-format                                               # tools/test.sh checks the C++ against .clang-format
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
