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
shot() { $view $scene --headless --size 960x540 --seed 3 "$@"; }
shot --screenshot docs/images/day.png
# Dusk: 2.5 s into the 5 s change that N starts; night: after it.
shot --press N --fixed-dt 0.25 --frames 11 --screenshot docs/images/dusk.png
shot --press N --fixed-dt 1 --frames 7 --screenshot docs/images/night.png
# Rain after 6 s of it: streaks, splashes, wet ground, a grey sky.
shot --camera 20,4,8:2,2,-2 --press P --fixed-dt 0.25 --frames 24 --screenshot docs/images/rain.png
# Shadows close up: the house, the lamps and the trees behind it, late in the afternoon (5 5 5).
shot --camera 22,3,10:10,2,-2 --press "5 5 5 5" --frames 5 --screenshot docs/images/shadows.png
shot --camera -2,7,-22:-14,3,2 --press "F 7 7" --frames 4 --screenshot docs/images/fog.png
shot --press M --frames 2 --screenshot docs/images/shadow_maps.png
shot --press 1 --frames 2 --screenshot docs/images/wireframe.png
cp assets_src/countryside_reference.png docs/images/blender_reference.png
echo "refreshed docs/images/"
