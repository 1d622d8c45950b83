#!/usr/bin/env bash
# The main job on the default scene: set-up, build, cook, view. On a machine without a display
# the viewer renders the tour headless and says where the frames are.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release

bin=build/release/bin
missing=()
[[ -x $bin/meadow-cook ]] || missing+=("meadow-cook (the cooker, issue 3)")
[[ -d assets_src/countryside ]] || missing+=("assets_src/countryside (the default scene, issue 4)")
[[ -x $bin/meadow-view ]] || missing+=("meadow-view (the viewer, issue 5)")

if [[ ${#missing[@]} -gt 0 ]]; then
  echo
  echo "Built: $(ls $bin | tr '\n' ' ')"
  echo "Not there yet, so the scene cannot be cooked or shown:"
  for m in "${missing[@]}"; do echo "  - $m"; done
  echo "What works today: $bin/meadow-pack info|validate|diff on any pack."
  exit 0
fi

cmake --build --preset release --target assets
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
  exec $bin/meadow-view build_assets/countryside
fi
# No display: fly the tour headless, a frame every 1/10 s of tour time.
out=build_assets/frames
rm -rf "$out"
mkdir -p "$out"
$bin/meadow-view build_assets/countryside --headless --size 960x540 --press 0 --fixed-dt 0.1 \
  --frames 400 --capture "$out" --stats "$out/stats.json"
echo "No display: rendered the tour headless; $(ls "$out" | grep -c png) frames are in $out/"
