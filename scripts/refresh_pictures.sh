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
# One counted frame each where possible: with four samples a frame takes seconds on llvmpipe.
# The changes that take time (dusk, rain) are stepped to their moment in that one frame.
shot --screenshot docs/images/day.png
# The valley in its landscape, from near the ceiling at a corner of the camera's box.
shot --camera 44,70,44:-300,20,-300 --screenshot docs/images/landscape.png
shot --press N --fixed-dt 2.5 --screenshot docs/images/dusk.png   # half-way through the 5 s change
shot --press N --fixed-dt 6 --screenshot docs/images/night.png
# Rain after 8 s of it: streaks, splashes, wet ground, a grey sky.
shot --camera 20,4,8:2,2,-2 --press P --fixed-dt 8 --screenshot docs/images/rain.png
# Shadows close up: the house, the lamps, the fence and the trees.
shot --camera 22,3,10:10,2,-2 --screenshot docs/images/shadows.png
shot --camera -2,7,-22:-14,3,2 --press "F 7 7" --frames 3 --screenshot docs/images/fog.png
shot --press M --screenshot docs/images/shadow_maps.png
shot --press 1 --screenshot docs/images/wireframe.png
# The lake from its shore, mirroring the barn, the house and the trees; the valley from above.
shot --camera -2,1.2,24:-4,1.5,5 --screenshot docs/images/lake.png
shot --camera -2,60,40:-2,0,10 --screenshot docs/images/above.png
# Two rowing boats rounding the lake, 6 s into their loop, bobbing on the water.
shot --camera 4,1.6,24:-2,-0.6,16 --fixed-dt 6 --screenshot docs/images/boats.png
# Snow after 21 s of it (K): settled on the roofs, the meadow and the crowns, still falling.
shot --press K --fixed-dt 7 --frames 3 --screenshot docs/images/snow.png
# A storm's first strike (seed 1: 3.07 s in, 1.1 km off, in front of the mountains), in its
# flash, looking its way.
shot --seed 1 --press T --fixed-dt 0.05 --frames 62 --camera 27,8,-3.5:-40,40,71.5 --screenshot docs/images/lightning.png
# The window's panel (F1) at dusk, in a window under Xvfb, the only place it is drawn. A window
# counts its frames from the first, while the packs stream in: 40 of them, 3 s into the dusk.
xvfb-run -a -s "-screen 0 1280x720x24" $view $scene --size 960x540 --seed 3 --press N --fixed-dt 0.075 --frames 40 \
  --screenshot docs/images/panel.png
# Smoke from the house's chimney, drifting downwind; the campfire at night: flames, sparks and
# smoke, lit by its flickering light.
shot --camera 24,5,-12:9.5,9,-1.1 --screenshot docs/images/smoke.png
shot --camera -11,2.2,-2:-17,0.8,2 --press N --fixed-dt 6 --screenshot docs/images/campfire.png
cp assets_src/countryside_reference.png docs/images/blender_reference.png
echo "refreshed docs/images/"
