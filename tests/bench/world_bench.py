"""The cost of the world (issue #13): the same viewer build renders, from each of the tour's ten
waypoints, a baseline set of packs (the 100 m valley with 170 trees) and the current default
scene (terrain to the horizon, forests), in alternating runs, at 960x540 on this machine's GL.
Prints per waypoint the median CPU frame time of each (headless, so a frame ends with glFinish:
the whole frame's cost), the draw calls and the trees drawn at each LOD, then the median over the
waypoints as a ratio. Figures, not assertions.

  /usr/bin/python3 tests/bench/world_bench.py BASELINE_PACKS CURRENT_PACKS [--rounds N]
      [--frames N] [--size WxH] [--json OUT.json]

BASELINE_PACKS: a folder of packs cooked from the old scene (scripts/bench.sh world makes one
from git history).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VIEW = os.path.join(ROOT, "build", "release", "bin", "meadow-view")


def run(packs, cam, size, frames, stats):
    subprocess.run([VIEW, packs, "--headless", "--size", size, "--frames", str(frames), "--camera", cam,
                    "--stats", stats], check=True, stdout=subprocess.DEVNULL)
    return json.load(open(stats))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("baseline")
    ap.add_argument("current")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--frames", type=int, default=6)
    ap.add_argument("--size", default="960x540")
    ap.add_argument("--json")
    a = ap.parse_args()
    tour = json.load(open(os.path.join(ROOT, "assets_src", "countryside", "scene.json")))["tour"]["waypoints"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        for i, wp in enumerate(tour):
            cam = ",".join(map(str, wp["position"])) + ":" + ",".join(map(str, wp["target"]))
            base, cur = [], []
            for _ in range(a.rounds):
                base.append(run(a.baseline, cam, a.size, a.frames, stats)["cpu_frame_ms"]["median"])
                j = run(a.current, cam, a.size, a.frames, stats)
                cur.append(j["cpu_frame_ms"]["median"])
            rows.append({"waypoint": i + 1, "baseline_ms": statistics.median(base), "current_ms": statistics.median(cur),
                         "draw_calls": j["draw_calls"]["last"], "instances": j.get("instances_drawn"),
                         "tree_lods": j.get("instance_lods")})
            r = rows[-1]
            print(f"waypoint {i + 1:>2}: {r['baseline_ms']:7.1f} ms -> {r['current_ms']:7.1f} ms "
                  f"({r['current_ms'] / r['baseline_ms']:.2f}x), {r['draw_calls']} draws, trees by LOD {r['tree_lods']}",
                  flush=True)
    b = statistics.median(r["baseline_ms"] for r in rows)
    c = statistics.median(r["current_ms"] for r in rows)
    print(f"median over the waypoints: {b:.1f} ms -> {c:.1f} ms: {c / b:.2f}x (goal <= 1.30x); {a.size}, "
          f"{a.rounds} alternating rounds of {a.frames} frames")
    if a.json:
        json.dump({"rows": rows, "baseline_ms": b, "current_ms": c, "ratio": c / b}, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    sys.exit(main())
