#!/usr/bin/env bash
# Re-renders the pictures the README shows, with the project's own programs: the viewer
# headless on the cooked default scene, and Blender's reference render of the same scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release --target meadow-view meadow-cook >/dev/null
cmake --build --preset release --target assets
# Four samples per pixel, as the viewer uses by default on a GPU (llvmpipe's default is one).
view="build/release/bin/meadow-view --msaa 4"
scene=build_assets/countryside
$view $scene --headless --size 960x540 --screenshot docs/images/day.png
$view $scene --headless --size 960x540 --press N --screenshot docs/images/night.png
$view $scene --headless --size 960x540 --camera -2,7,-22:-14,3,2 --press "F 7 7" --screenshot docs/images/fog.png
$view $scene --headless --size 960x540 --press 1 --screenshot docs/images/wireframe.png
cp assets_src/countryside_reference.png docs/images/blender_reference.png
echo "refreshed docs/images/"
