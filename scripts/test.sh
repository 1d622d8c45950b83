#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: set-up; the ASan + UBSan build and the
# dev build, each with every ctest suite (unit, cook of the default scene, Blender, headless
# viewer smoke, golden images, fuzz regressions); then a minute of fuzzing per target
# (MEADOW_FUZZ_SECONDS, default 60; 0 skips it). Ends with one line: "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."

logs=build/test-logs
mkdir -p "$logs"
passed=0
failed=0
summary() {
  echo "== $passed passed, $failed failed"
  [[ $failed -eq 0 && $passed -gt 0 ]]
  exit $?
}

bash scripts/setup.sh || { failed=$((failed + 1)); echo "setup failed"; summary; }

for preset in asan dev; do
  echo "== $preset: configure and build"
  if ! { cmake --preset "$preset" >/dev/null && cmake --build --preset "$preset"; }; then
    echo "== $preset: the build failed"
    failed=$((failed + 1))
    summary
  fi
done

# ctest's own count ("97% tests passed, 3 tests failed out of 120"), added to the total.
count_ctest() {
  local line total bad
  line=$(grep -E "tests passed, [0-9]+ tests? failed out of [0-9]+" "$1" | tail -1)
  if [[ -z $line ]]; then
    failed=$((failed + 1))  # ctest did not get as far as its summary
    return
  fi
  total=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
  bad=$(sed -E 's/.*passed, ([0-9]+) tests? failed.*/\1/' <<<"$line")
  passed=$((passed + total - bad))
  failed=$((failed + bad))
}

for preset in asan dev; do
  echo "== $preset: tests"
  ctest --preset "$preset" 2>&1 | tee "$logs/ctest-$preset.log"
  count_ctest "$logs/ctest-$preset.log"
done

seconds=${MEADOW_FUZZ_SECONDS:-60}
if [[ $seconds -gt 0 ]]; then
  echo "== fuzzing: ${seconds} s per target"
  bash scripts/fuzz.sh "$seconds" 2>&1 | tee "$logs/fuzz.log"
  ran=$(grep -c "^== fuzz_" "$logs/fuzz.log" || true)
  crashed=$(grep -c ": CRASH" "$logs/fuzz.log" || true)
  if [[ $ran -eq 0 ]]; then
    failed=$((failed + 1))  # the fuzz build itself failed
  else
    passed=$((passed + ran - crashed))
    failed=$((failed + crashed))
  fi
fi

summary
