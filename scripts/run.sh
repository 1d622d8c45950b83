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

$bin/meadow-cook assets_src/countryside/scene.json -o build_assets/countryside
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
  exec $bin/meadow-view build_assets/countryside
fi
out=build_assets/frames
mkdir -p "$out"
$bin/meadow-view build_assets/countryside --headless --press 0 --capture "$out" \
  --stats "$out/stats.json"
echo "No display: rendered the tour headless; frames are in $out/"
