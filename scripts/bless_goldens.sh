#!/usr/bin/env bash
# Re-blesses the golden images (tests/golden/*.png and the GL renderer they were made on) after
# an intended change to what the viewer shows: renders every view of tests/view/golden_test.cpp
# with the dev build and writes them over the old ones. Look at them before committing:
#   git diff --stat tests/golden; then open the PNGs.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset dev >/dev/null
cmake --build --preset dev --target view_golden_tests meadow-view
MEADOW_BLESS_GOLDENS=1 ctest --preset dev -L golden -j"$(nproc)" --output-on-failure | tail -4
cat tests/golden/RENDERER.txt
git status --short tests/golden
