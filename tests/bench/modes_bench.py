"""What wireframe and points cost against solid (issue #28): the same viewer build renders the
default scene from a few cameras (the default one, the valley's east side where the landscape's
big tiles cross the near plane, and the tour's ten waypoints) in each mode, alternating modes
within each round, headless on this machine's GL. Prints per camera the median CPU frame time of
each mode (headless, a frame ends with glFinish: the whole frame's cost) and its ratio to solid,
then the worst and the median ratio. Figures, not assertions.

  /usr/bin/python3 tests/bench/modes_bench.py PACKS [--rounds N] [--frames N] [--size WxH]
      [--view PATH_TO_MEADOW_VIEW] [--json OUT.json]
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODES = (("solid", "3"), ("wireframe", "1"), ("points", "2"))


def frame_ms(view, packs, cam, key, size, frames, stats):
    # The first frame compiles the mode's shader variants; the median of the rest is the figure.
    subprocess.run([view, packs, "--headless", "--size", size, "--frames", str(frames + 1), "--camera", cam,
                    "--press", key, "--stats", stats], check=True, stdout=subprocess.DEVNULL, timeout=900)
    j = json.load(open(stats))
    if "per_frame" not in j:  # a viewer from before per-frame stats (a baseline build)
        return j["cpu_frame_ms"]["median"]
    return statistics.median(f["cpu_ms"] for f in j["per_frame"][1:])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("packs")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--size", default="160x90")
    ap.add_argument("--view", default=os.path.join(ROOT, "build", "release", "bin", "meadow-view"))
    ap.add_argument("--json")
    a = ap.parse_args()
    scene = json.load(open(os.path.join(ROOT, "assets_src", "countryside", "scene.json")))
    cameras = [("default", "27,8,-3.5:0,2,0"), ("east side", "37.08,10.58,-16.9:36.11,10.37,-16.78")]
    for i, wp in enumerate(scene["tour"]["waypoints"]):
        cameras.append((f"waypoint {i}", ",".join(map(str, wp["position"])) + ":" + ",".join(map(str, wp["target"]))))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        print(f"{'camera':<12} {'solid ms':>9} {'wire ms':>9} {'points ms':>9} {'wire/solid':>10} {'points/solid':>12}")
        for name, cam in cameras:
            times = {m: [] for m, _ in MODES}
            for _ in range(a.rounds):
                for m, key in MODES:
                    times[m].append(frame_ms(a.view, a.packs, cam, key, a.size, a.frames, stats))
            med = {m: statistics.median(t) for m, t in times.items()}
            row = {"camera": name, "at": cam, **{m + "_ms": round(v, 1) for m, v in med.items()},
                   "wireframe_ratio": med["wireframe"] / med["solid"], "points_ratio": med["points"] / med["solid"]}
            rows.append(row)
            print(f"{name:<12} {med['solid']:9.1f} {med['wireframe']:9.1f} {med['points']:9.1f} "
                  f"{row['wireframe_ratio']:10.2f} {row['points_ratio']:12.2f}", flush=True)
    for m in ("wireframe", "points"):
        r = [row[m + "_ratio"] for row in rows]
        print(f"{m}: median {statistics.median(r):.2f}x solid, worst {max(r):.2f}x "
              f"({len(rows)} cameras, {a.size}, {a.rounds} rounds)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"size": a.size, "rounds": a.rounds, "cameras": rows}, f, indent=2)


if __name__ == "__main__":
    main()
