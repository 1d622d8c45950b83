#!/usr/bin/env bash
# Viewer benchmark, on an optimized build: renders the default scene headless from each of
# the tour's waypoints and prints, per view, the fragments shaded per pixel (the budget: under
# 2), the fragment shader invocations per pixel as the driver counts them, and the median CPU
# frame time. Figures, not assertions.
#   bash scripts/view_bench.sh [--size WxH] [--frames N] [--msaa N]
set -euo pipefail
cd "$(dirname "$0")/.."
size=960x540 frames=8 msaa=auto
while [[ $# -gt 0 ]]; do
  case "$1" in
    --size) size=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --msaa) msaa=$2; shift 2 ;;
    *) echo "usage: view_bench.sh [--size WxH] [--frames N] [--msaa N]" >&2; exit 2 ;;
  esac
done
bash scripts/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release --target meadow-view meadow-cook assets >/dev/null
out=build/bench/view
mkdir -p "$out"
/usr/bin/python3 - "$size" "$frames" "$msaa" "$out" <<'PY'
import json, subprocess, sys
size, frames, msaa, out = sys.argv[1:]
w, h = map(int, size.split("x"))
tour = json.load(open("assets_src/countryside/scene.json"))["tour"]["waypoints"]
print(f"{'waypoint':>8} {'shaded/px':>9} {'invocations/px':>14} {'of which prepass':>16} {'draws':>5} {'cpu ms':>7}")
shaded, cpu = [], []
for i, wp in enumerate(tour):
    cam = ",".join(map(str, wp["position"])) + ":" + ",".join(map(str, wp["target"]))
    stats = f"{out}/waypoint{i + 1}.json"
    subprocess.run(["build/release/bin/meadow-view", "build_assets/countryside", "--headless", "--size", size,
                    "--frames", frames, "--msaa", msaa, "--camera", cam, "--stats", stats], check=True)
    j = json.load(open(stats))
    f = j["fragments"]
    s, inv = f["shaded"]["per_pixel"], f["invocations"]["per_pixel"]
    pre = f["invocations"]["prepass"] / (w * h)
    shaded.append(s)
    cpu.append(j["cpu_frame_ms"]["median"])
    print(f"{i + 1:>8} {s:>9.2f} {inv:>14.2f} {pre:>16.2f} {j['draw_calls']['last']:>5} {cpu[-1]:>7.1f}")
print(f"max shaded/px {max(shaded):.2f} (budget 2.00); mean cpu frame {sum(cpu) / len(cpu):.1f} ms; "
      f"{j['renderer']}, {size}, {j['samples']} sample(s)")
PY
