#!/usr/bin/env bash
# Fuzzes the pack reader, the OBJ importer, the glTF importer and the scene.json parser with
# libFuzzer (Debian's clang-14, ASan + UBSan), each for SECONDS (default 60), seeded with real
# packs and sources. CI runs it with the default; run it longer to look harder:
#   bash scripts/fuzz.sh 3600            # an hour each
#   bash scripts/fuzz.sh 600 gltf_import # one target
# A crash stops that target: its input is written to build/fuzz/crashes/, and the script says
# how to keep it as a regression test (tests/fuzz/regressions/TARGET/, replayed by ctest in
# every build). The corpus grown by earlier runs is kept in build/fuzz/corpus/ and reused.
# Exit: 0 no crash, 1 a target crashed (or could not run).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
# CI (the default minute) runs with a fixed seed, so that what it explores is the same each time
# and a finding shows up again; longer runs pick a fresh seed each (MEADOW_FUZZ_SEED overrides).
seed=${MEADOW_FUZZ_SEED:-$([[ $seconds -le 60 ]] && echo 1 || echo 0)}
bash scripts/setup.sh >/dev/null
cmake --preset fuzz >/dev/null
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(pack_reader obj_import gltf_import scene_json)
cmake --build --preset fuzz --target meadow-cook "${targets[@]/#/fuzz_}" >/dev/null

# Real packs to start from, cooked by this build: a model and the default scene's balloon.
seedpacks=build/fuzz/seed_packs
if [[ ! -f $seedpacks/box/model.mpk ]]; then
  build/fuzz/bin/meadow-cook /usr/share/assimp/models/OBJ/box.obj -o "$seedpacks/box" -q
  build/fuzz/bin/meadow-cook assets_src/countryside/scene.json -o "$seedpacks/countryside" --only balloon -q
fi

failed=0
for t in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$t
  crashes=build/fuzz/crashes
  mkdir -p "$corpus" "$crashes"
  while read -r s; do [[ -n $s && -f $s ]] && cp -n "$s" "$corpus/" || true; done < "build/fuzz/fuzz_seeds_$t.txt"
  if [[ $t == pack_reader ]]; then
    cp -n "$seedpacks/box/model.mpk" "$seedpacks/box/scene.mpk" "$seedpacks/countryside/balloon.mpk" "$corpus/"
  fi
  [[ -d tests/fuzz/regressions/$t ]] && cp -n tests/fuzz/regressions/$t/* "$corpus/" 2>/dev/null || true
  echo "== fuzz_$t for ${seconds} s (corpus: $(ls "$corpus" | wc -l) inputs)"
  # assimp leaks the meshes of an OBJ it refuses ("vertex index out of range"), in its own code:
  # fuzzing found three such inputs (tests/fuzz/regressions/obj_import/; the OBJ scan now refuses
  # two of the shapes itself). Leaks are looked for in every other target; memory errors in all.
  leaks=1
  [[ $t == obj_import ]] && leaks=0
  if ASAN_OPTIONS=detect_leaks=$leaks:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "build/fuzz/bin/fuzz_$t" "$corpus" -seed="$seed" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 \
      -max_len=262144 -print_final_stats=1 -artifact_prefix="$crashes/$t-" > "build/fuzz/$t.log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "build/fuzz/$t.log" | tr '\n' ' '
    echo
  else
    failed=1
    tail -40 "build/fuzz/$t.log"
    echo "fuzz_$t: CRASH; input in $crashes/ (see build/fuzz/$t.log). Fix it, then keep the input:"
    echo "  mkdir -p tests/fuzz/regressions/$t && cp $crashes/$t-* tests/fuzz/regressions/$t/"
  fi
done
exit $failed
