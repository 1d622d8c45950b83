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
  [[ -f build_assets/countryside.glb ]] && models+=(build_assets/countryside.glb)
fi
echo "== meadow-cook --jobs 1 (as gltfpack: one thread)"
build/release/bin/cook_bench --runs 5 --jobs 1 "${models[@]}"
echo "== meadow-cook --jobs $(nproc) (its default: one per core)"
build/release/bin/cook_bench --runs 5 --jobs "$(nproc)" "${models[@]}"
echo "== meadow-cook --jobs 1 --overdraw-threshold 1 (cache order kept)"
build/release/bin/cook_bench --runs 5 --jobs 1 --overdraw-threshold 1 "${models[@]}"
