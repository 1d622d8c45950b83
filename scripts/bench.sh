#!/usr/bin/env bash
# Benchmarks, on an optimized build. Prints figures as ratios against baselines measured in the
# same run, never as pass or fail (the machine is shared and noisy).
#
#   scripts/bench.sh [cook|view|loop|world|modes|forest] [--rounds N] [MODEL...]
#
# cook: meadow-cook against Debian's gltfpack on the same models (time, ACMR, bytes, re-cook).
#       Pass model files to measure others.
# view: the packs' load, the headless and window start, memory, 1x/4x/16x the trees, and an
#       incremental cook, as JSON (also written to build/bench/view.json); the baselines are
#       the original program's way (tests/bench/source_load.cpp) and a tiny model.
# loop: the artist's loop (tests/bench/artist_loop_bench.py): a tree moved in Blender and Export
#       & Cook clicked, until an open headless viewer (320x180 and 960x540) shows it, against
#       the loop by hand (headless export.py, then meadow-cook). Needs Blender; JSON, also
#       written to build/bench/loop.json.
# world: the frame time over the tour's ten waypoints at 960x540 (tests/bench/world_bench.py),
#       the default scene against the 100 m valley with 170 trees it was before the world grew
#       (its export at commit 105f990, cooked by today's cooker), one viewer build, alternating.
# modes: wireframe and points against solid (tests/bench/modes_bench.py): the median frame at
#       160x90 from the default camera, the valley's east side and the tour's waypoints, each
#       mode in turn within each round; MEADOW_VIEW=PATH measures another viewer build.
# forest: dense forests (tests/bench/forest_bench.py): the default scene with each tree repeated
#       10 and 50 times within 6 m of it, cooked, and viewed at 960x540 from the default camera:
#       triangles and instances drawn, median frame, peak RSS, first frame and cook time against
#       the scene as it is, the scenes alternating in each round; MEADOW_VIEW=PATH as for modes.
# With none of them, cook and view run.
set -euo pipefail
cd "$(dirname "$0")/.."
what=both
rounds=5
models=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    cook | view | loop | world | modes | forest) what=$1 ;;
    --rounds) rounds=$2; shift ;;
    *) models+=("$1") ;;
  esac
  shift
done
bash scripts/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release --target cook_bench meadow-cook meadow-view source_load >/dev/null
mkdir -p build/bench

glb=build/bench/countryside_glb
if [[ ! -f $glb/static.glb ]] && command -v blender >/dev/null && [[ -f assets_src/countryside.blend ]]; then
  rm -rf "$glb"
  blender -b assets_src/countryside.blend --python blender/export.py -- --out "$glb" --format glb >/dev/null 2>&1 || true
fi

if [[ $what == cook || $what == both ]]; then
  if [[ ${#models[@]} -eq 0 ]]; then
    models=(/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
            /usr/share/assimp/models/OBJ/spider.obj
            /usr/share/assimp/models/OBJ/WusonOBJ.obj)
    # The default scene: its GLB export (the same geometry gltfpack can read), and the whole
    # scene.json for the full-cook / re-cook ratio.
    [[ -f $glb/static.glb ]] && models+=("$glb/static.glb" "$glb/trees.glb")
    [[ -f assets_src/countryside/scene.json ]] && models+=(assets_src/countryside/scene.json)
  fi
  echo "== meadow-cook --jobs 1 (as gltfpack: one thread)"
  build/release/bin/cook_bench --runs "$rounds" --jobs 1 "${models[@]}"
  echo "== meadow-cook --jobs $(nproc) (its default: one per core)"
  build/release/bin/cook_bench --runs "$rounds" --jobs "$(nproc)" "${models[@]}"
  echo "== meadow-cook --jobs 1 --overdraw-threshold 1 (cache order kept)"
  build/release/bin/cook_bench --runs "$rounds" --jobs 1 --overdraw-threshold 1 "${models[@]}"
fi

if [[ $what == view || $what == both ]]; then
  echo "== meadow-view: load, start, memory, scale; meadow-cook: incremental (JSON)"
  glb_arg=()
  [[ -f $glb/static.glb ]] && glb_arg=(--glb "$glb/static.glb")
  # Debian's python: the script uses nothing outside the standard library.
  /usr/bin/python3 tests/bench/view_load_bench.py --bin build/release/bin --scene assets_src/countryside \
    --tiny /usr/share/assimp/models/OBJ/box.obj --work build/bench/view --rounds "$rounds" "${glb_arg[@]}" \
    | tee build/bench/view.json
fi

if [[ $what == loop ]]; then
  echo "== the artist's loop: Export & Cook of a moved tree, until an open viewer shows it (JSON)"
  /usr/bin/python3 tests/bench/artist_loop_bench.py --bin build/release/bin --blend assets_src/countryside.blend \
    --rounds "$rounds" --work build/bench/loop | tee build/bench/loop.json.tmp
  mv build/bench/loop.json.tmp build/bench/loop.json
fi

if [[ $what == world ]]; then
  echo "== the world's cost: the tour's waypoints, the old valley against the default scene"
  base=build/bench/world
  rm -rf "$base/src" && mkdir -p "$base/src"
  git archive 105f990 assets_src/countryside | tar -x -C "$base/src"
  build/release/bin/meadow-cook "$base/src/assets_src/countryside/scene.json" -o "$base/valley" -q
  cmake --build --preset release --target assets >/dev/null
  /usr/bin/python3 tests/bench/world_bench.py "$base/valley" build_assets/countryside --rounds "$rounds" \
    --json build/bench/world.json
fi

if [[ $what == modes ]]; then
  echo "== wireframe and points against solid, 160x90, the default scene"
  cmake --build --preset release --target assets >/dev/null
  /usr/bin/python3 tests/bench/modes_bench.py build_assets/countryside --rounds "$rounds" \
    --view "${MEADOW_VIEW:-build/release/bin/meadow-view}" --json build/bench/modes.json
fi

if [[ $what == forest ]]; then
  echo "== dense forests: the default scene's trees 1x, 10x and 50x, 960x540, the default camera"
  /usr/bin/python3 tests/bench/forest_bench.py --bin build/release/bin --scene assets_src/countryside \
    --work build/bench/forest --rounds "$rounds" --view "${MEADOW_VIEW:-build/release/bin/meadow-view}" \
    --json build/bench/forest.json
fi
