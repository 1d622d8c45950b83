#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: set-up, the dev build and its tests,
# then the same tests under ASan + UBSan. Output ends with ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh

for preset in asan dev; do
  echo "== $preset: configure and build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
done

echo "== asan: tests"
ctest --preset asan
echo "== dev: tests"
ctest --preset dev
