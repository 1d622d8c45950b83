#!/usr/bin/env bash
# The look from every view: renders each view of assets_src/look/views.json with VIEWER from the
# packs in PACKDIR (640x360, 4 samples) and prints a line a view, SSIM(1/4) and the mean absolute
# difference against Blender's render, with what the view asserts, then the mean. The figures are
# the Look test's own (build/dev/bin/view_golden_tests, built if missing; MEADOW_LOOK_TESTS names
# another), so before/after tables are comparable with it: measure a change by running this with
# the old build's viewer and the new one's.
#   bash scripts/look_views.sh [VIEWER] [PACKDIR]
# VIEWER: default build/dev/bin/meadow-view; PACKDIR: default build_assets/countryside.
# MEADOW_LOOK_ARGS adds viewer options to every view, e.g. "--shadow-size 2048": the shadow maps
# a GPU gets by default (a software renderer gets 1024, which the Look test measures).
# Exit 0 when every view holds what it asserts (the goal or its floor), 1 when one does not.
set -euo pipefail
cd "$(dirname "$0")/.."
viewer=$(realpath "${1:-build/dev/bin/meadow-view}")
packs=$(realpath "${2:-build_assets/countryside}")
tests=${MEADOW_LOOK_TESTS:-build/dev/bin/view_golden_tests}
[[ -x $viewer ]] || { echo "look_views.sh: no viewer at $viewer" >&2; exit 2; }
[[ -f $packs/scene.mpk ]] || { echo "look_views.sh: no scene.mpk in $packs" >&2; exit 2; }
[[ -x $tests ]] || cmake --build --preset dev --target view_golden_tests >/dev/null
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
MEADOW_LOOK_VIEWER=$viewer MEADOW_LOOK_PACKS=$packs "$tests" --gtest_filter='Look.*' >"$log" 2>&1 || status=1
if ! grep -q '^look: mean' "$log"; then
  cat "$log" >&2
  echo "look_views.sh: the Look test did not measure every view (above)" >&2
  exit 2
fi
echo "viewer $viewer, packs $packs${MEADOW_LOOK_ARGS:+, options $MEADOW_LOOK_ARGS}"
sed -n 's/^look: //p' "$log"
if [[ $status -ne 0 ]]; then
  echo "some views fall below what they assert:"
  grep -E "drifted" "$log" | sed 's/^/  /'
fi
exit $status
