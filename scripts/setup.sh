#!/usr/bin/env bash
# Installs every Debian package that Meadow's build, tests and Blender scripts need.
# Idempotent: when everything is present it only asks dpkg and returns in well under a second.
# Must run as root (or with sudo available) on Debian 12.
set -euo pipefail

# Grouped so a reader can see why each package is here.
build=(build-essential cmake ninja-build pkg-config git ca-certificates)
pack=(libxxhash-dev libmeshoptimizer-dev)
cook=(libassimp-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libsquish-dev)
viewer=(libglfw3-dev libglm-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libpng-dev
        python3-glad glslang-tools
        libopenal-dev   # OpenAL Soft: the storms' thunder (viewer/src/audio.cpp)
        libimgui-dev)   # Dear ImGui and its GLFW and OpenGL 3 backends: the window's panel (viewer/src/panel.cpp)
cli=(libcli11-dev)  # the three programs' command lines (pipeline/cli)
tests=(libgtest-dev libgmock-dev libbenchmark-dev assimp-testmodels gltfpack assimp-utils
       xvfb xauth universal-ctags)  # ctags: scripts/check_sizes.py measures functions
blender=(blender python3-numpy)
fuzz=(clang-14 libclang-rt-14-dev)  # libFuzzer (scripts/fuzz.sh)

want=("${build[@]}" "${pack[@]}" "${cli[@]}" "${cook[@]}" "${viewer[@]}" "${tests[@]}" "${blender[@]}" "${fuzz[@]}")

missing=()
for p in "${want[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#want[@]} packages present"
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: error: run as root to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
