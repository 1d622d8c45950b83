#!/usr/bin/env bash
# The md5 of deterministic frames of the default scene, for a restructure that must draw the
# same: run it with the viewer before and after, and compare (the goldens allow 5/255 off; this
# wants every byte). Day, night, rain, fog, wireframe, points, the shadow view, the valley's east
# side, 4x MSAA, flying, the tour and the overlay (whose frame-time line always differs).
#   bash scripts/frame_digests.sh [VIEWER] [OUT_DIR]   (default build/release/bin/meadow-view, build/frame_digests)
set -euo pipefail
cd "$(dirname "$0")/.."
V=${1:-build/release/bin/meadow-view}
D=${2:-build/frame_digests}
S=build_assets/countryside
rm -rf "$D" && mkdir -p "$D"
C=(--headless --size 480x270 --msaa 1 --shadow-size 1024 --seed 1 --time 0 --fixed-dt 0.5)
shot() { local name=$1; shift; "$V" "$S" "$@" --screenshot "$D/$name.png" >/dev/null 2>&1; }
shot default "${C[@]}" --frames 3
shot night "${C[@]}" --frames 12 --press N
shot rain "${C[@]}" --frames 6 --press P
shot wireframe "${C[@]}" --frames 2 --press 1
shot points "${C[@]}" --frames 2 --press 2
shot shadow_view "${C[@]}" --frames 2 --press M
shot fog "${C[@]}" --frames 3 --press "F 7 7"
shot east "${C[@]}" --frames 3 --camera 37.08,10.58,-16.9:36.11,10.37,-16.78
shot msaa4 --headless --size 640x360 --msaa 4 --frames 2
shot flying "${C[@]}" --frames 8 --hold "W E" --press 5
shot tour "${C[@]}" --frames 6 --press 0
shot overlay "${C[@]}" --frames 4 --press H
(cd "$D" && md5sum ./*.png)
