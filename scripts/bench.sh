#!/usr/bin/env bash
# Benchmarks, on an optimized build. Prints figures as ratios against baselines measured in the
# same run (gltfpack for cooking). Pass model files to measure others (the default scene's GLB
# export once it exists, for instance).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release --target cook_bench meadow-cook >/dev/null
models=("$@")
if [[ ${#models[@]} -eq 0 ]]; then
  models=(/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
          /usr/share/assimp/models/OBJ/spider.obj
          /usr/share/assimp/models/OBJ/WusonOBJ.obj)
  # The default scene: its GLB export (the same geometry gltfpack can read), and the whole
  # scene.json for the full-cook / re-cook ratio.
  if command -v blender >/dev/null && [[ -f assets_src/countryside.blend ]]; then
    glb=build/bench/countryside_glb
    rm -rf "$glb"
    blender -b assets_src/countryside.blend --python blender/export.py -- --out "$glb" --format glb >/dev/null 2>&1
    models+=("$glb/static.glb" "$glb/trees.glb")
  fi
  [[ -f assets_src/countryside/scene.json ]] && models+=(assets_src/countryside/scene.json)
fi
echo "== meadow-cook --jobs 1 (as gltfpack: one thread)"
build/release/bin/cook_bench --runs 5 --jobs 1 "${models[@]}"
echo "== meadow-cook --jobs $(nproc) (its default: one per core)"
build/release/bin/cook_bench --runs 5 --jobs "$(nproc)" "${models[@]}"
echo "== meadow-cook --jobs 1 --overdraw-threshold 1 (cache order kept)"
build/release/bin/cook_bench --runs 5 --jobs 1 --overdraw-threshold 1 "${models[@]}"
