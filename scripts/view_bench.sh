#!/usr/bin/env bash
# Viewer benchmark, on an optimized build: renders the default scene headless from each of
# the tour's waypoints and prints, per view, the fragments shaded per pixel (the budget: under
# 2), the fragment shader invocations per pixel as the driver counts them, and the median CPU
# frame time. Then the cost of the effects: frame time with sun shadows, rain and the lake's
# reflection on against all off, runs alternating, from the same waypoints, with the GPU time
# of each pass. Then the weathers against each other, and smoke and fire on against off.
# Figures, not assertions.
#   bash scripts/view_bench.sh [--size WxH] [--frames N] [--msaa N] [--rounds N]
set -euo pipefail
cd "$(dirname "$0")/.."
size=960x540 frames=8 msaa=auto rounds=3
while [[ $# -gt 0 ]]; do
  case "$1" in
    --size) size=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --msaa) msaa=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    *) echo "usage: view_bench.sh [--size WxH] [--frames N] [--msaa N] [--rounds N]" >&2; exit 2 ;;
  esac
done
bash scripts/setup.sh >/dev/null
cmake --preset release >/dev/null
cmake --build --preset release --target meadow-view meadow-cook assets >/dev/null
out=build/bench/view
mkdir -p "$out"
/usr/bin/python3 - "$size" "$frames" "$msaa" "$out" "$rounds" <<'PY'
import json, statistics, subprocess, sys
size, frames, msaa, out, rounds = sys.argv[1:]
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

# The effects' cost: shadows, rain (P) and the reflection on, against all off (--shadow-size 0,
# --reflections off), alternating runs so that both see the same machine; frames counted after
# the rain has set in.
def run(cam, on):
    stats = f"{out}/effects.json"
    extra = (["--press", "P", "--fixed-dt", "0.05"] if on else
             ["--shadow-size", "0", "--reflections", "off", "--fixed-dt", "0.05"])
    subprocess.run(["build/release/bin/meadow-view", "build_assets/countryside", "--headless", "--size", size,
                    "--frames", str(max(int(frames), 24)), "--msaa", msaa, "--camera", cam, "--stats", stats] + extra,
                   check=True)
    return json.load(open(stats))
views = [0, 3, 6]
off_ms, on_ms, passes = [], [], {}
for r in range(int(rounds)):
    for i in views:
        wp = tour[i]
        cam = ",".join(map(str, wp["position"])) + ":" + ",".join(map(str, wp["target"]))
        off_ms.append(run(cam, False)["cpu_frame_ms"]["median"])
        j = run(cam, True)
        on_ms.append(j["cpu_frame_ms"]["median"])
        for k, v in j["gpu_ms"].items():
            passes.setdefault(k, []).append(v)
off, on = statistics.median(off_ms), statistics.median(on_ms)
print(f"effects: median frame {on:.1f} ms with shadows, rain and reflection, {off:.1f} ms without: {on / off:.2f}x "
      f"(waypoints {', '.join(str(i + 1) for i in views)}, {rounds} alternating rounds)")
print("  gpu ms per pass with all on: " + ", ".join(f"{k} {statistics.median(v):.1f}" for k, v in passes.items()))

# The weathers against each other: rain (P), snow (K, its cover settled) and a storm (T), the
# same views and frames, alternating; the reflection's own cost (rain with it and without); the
# night (N, over after 5 of the frames) with the lamps' shadows and without; and the heaviest
# the valley gets, a storm at night with everything on.
def weather(cam, keys, extra=()):
    stats = f"{out}/weather.json"
    subprocess.run(["build/release/bin/meadow-view", "build_assets/countryside", "--headless", "--size", size,
                    "--frames", str(max(int(frames), 24)), "--msaa", msaa, "--camera", cam, "--stats", stats,
                    "--press", keys, "--fixed-dt", "1.0", *extra], check=True)
    return json.load(open(stats))["cpu_frame_ms"]["median"]
runs = {"rain": [], "snow": [], "storm": [], "rain, no reflection": [], "night": [], "night, no lamp shadows": [],
        "storm at night": [], "rain, no lamp shadows or smoke": []}
for r in range(int(rounds)):
    for i in views:
        wp = tour[i]
        cam = ",".join(map(str, wp["position"])) + ":" + ",".join(map(str, wp["target"]))
        order = [("rain", "P", ()), ("snow", "K", ()), ("storm", "T", ()), ("rain, no reflection", "P", ("--reflections", "off")),
                 ("night", "N", ()), ("night, no lamp shadows", "N", ("--lamp-shadows", "off")), ("storm at night", "T N", ()),
                 ("rain, no lamp shadows or smoke", "P", ("--lamp-shadows", "off", "--smoke", "off"))]
        for name, keys, extra in (order if r % 2 == 0 else order[::-1]):
            runs[name].append(weather(cam, keys, extra))
rain = statistics.median(runs["rain"])
print("weathers: median frame " + ", ".join(f"{k} {statistics.median(v):.1f} ms ({statistics.median(v) / rain:.2f}x rain)"
                                            for k, v in runs.items()))
night = statistics.median(runs["night, no lamp shadows"])
print(f"lamp shadows: night {statistics.median(runs['night']) / night:.2f}x the night without them")
# #27's budget: the heaviest the valley gets (a storm at night, with lamp shadows, smoke and fire
# and the boats) against the frame with sun shadows and rain from before them (the boats' few
# hundred triangles stay in both).
before = statistics.median(runs["rain, no lamp shadows or smoke"])
print(f"heaviest: storm at night {statistics.median(runs['storm at night']) / before:.2f}x rain without lamp shadows "
      f"and smoke (budget 1.30x)")

# Smoke and fire (the chimney's and the campfire's emitters) against the same frames without
# them (--smoke off), alternating: from the default camera, close to the chimney, and at the
# campfire by night.
def smoke(cam, on, night):
    stats = f"{out}/smoke.json"
    extra = ["--press", "N", "--fixed-dt", "6"] if night else ["--fixed-dt", "0.05"]
    subprocess.run(["build/release/bin/meadow-view", "build_assets/countryside", "--headless", "--size", size,
                    "--frames", str(max(int(frames), 24)), "--msaa", msaa, "--camera", cam, "--stats", stats,
                    "--smoke", "on" if on else "off", *extra], check=True)
    j = json.load(open(stats))
    return j["cpu_frame_ms"]["median"], j["gpu_ms"].get("smoke", 0.0)
smoke_views = {"default": ("27,8,-3.5:0,2,0", False), "chimney": ("24,5,-12:9.5,9,-1.1", False),
               "campfire, night": ("-11,2.2,-2:-17,0.8,2", True)}
for name, (cam, night) in smoke_views.items():
    on_ms, off_ms, pass_ms = [], [], []
    for r in range(int(rounds)):
        for on in ((True, False) if r % 2 == 0 else (False, True)):
            ms, gpu = smoke(cam, on, night)
            (on_ms if on else off_ms).append(ms)
            if on:
                pass_ms.append(gpu)
    on, off = statistics.median(on_ms), statistics.median(off_ms)
    print(f"smoke, {name}: median frame {on:.1f} ms with smoke and fire, {off:.1f} ms without: {on / off:.2f}x "
          f"(the smoke pass {statistics.median(pass_ms):.2f} ms gpu; {rounds} alternating rounds)")
PY
