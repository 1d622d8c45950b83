#!/usr/bin/python3
"""Dense forests (scripts/bench.sh forest): the default scene with its trees repeated around each
tree, 1x, 10x and 50x, each cooked and viewed headless from the default camera. Prints a table
and writes it as JSON. Figures, not assertions: the frame figures are medians over rounds that
alternate the scenes, and every ratio is against the 1x scene of the same run.

Each scene is viewed with the thinning of dense forests on and (unless `--modes on`) off, the
viewer's `--thinning off` standing for the forest as drawn before it.

The peak RSS is also given against the packs plus the context (what the 1x scene's viewer
holds besides its packs).

The copies stand within `--spread` metres of their tree (a seeded scatter, the same every run),
turned as it is and on its height (on a slope a copy stands up to spread x slope above or below
the ground): the same world with a denser forest. The cook time is one cook of each scene,
1x first.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_load_bench import dir_bytes, mirror, run  # noqa: E402


def denser(base, k, spread):
    """The scene description with each tree repeated k times (the tree itself first)."""
    scene = json.loads(json.dumps(base))
    trees = base["groups"]["trees"]["instances"]
    out = []
    seed = 12345

    def rand():
        nonlocal seed
        seed = (seed * 1103515245 + 12345) & 0x7FFFFFFF
        return seed / 0x7FFFFFFF

    for t in trees:
        out.append(t)
        for _ in range(k - 1):
            # Uniform over a disc of radius `spread`.
            r, a = spread * math.sqrt(rand()), 2 * math.pi * rand()
            c = dict(t)
            p = t["position"]
            c["position"] = [p[0] + r * math.cos(a), p[1], p[2] + r * math.sin(a)]
            out.append(c)
    scene["groups"]["trees"]["instances"] = out
    return scene


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="folder with meadow-view and meadow-cook")
    ap.add_argument("--scene", required=True, help="the default scene's exported folder (scene.json)")
    ap.add_argument("--work", required=True, help="scratch folder")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--factors", default="1,10,50")
    ap.add_argument("--spread", type=float, default=6.0, help="metres around each tree")
    ap.add_argument("--size", default="960x540")
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--view", help="another meadow-view to measure (default: --bin's)")
    ap.add_argument("--json", help="where to write the table")
    ap.add_argument("--modes", choices=("on", "both"), default="both",
                    help="thinning on only, or on and off alternating (the forest before thinning)")
    a = ap.parse_args()
    view = a.view or os.path.join(a.bin, "meadow-view")
    cook = os.path.join(a.bin, "meadow-cook")
    os.makedirs(a.work, exist_ok=True)
    with open(os.path.join(a.scene, "scene.json")) as f:
        base = json.load(f)

    factors = [int(x) for x in a.factors.split(",")]
    modes = {"thinning on": [], "thinning off": ["--thinning", "off"]}
    # A viewer from before the thinning (MEADOW_VIEW) has no --thinning: it is measured as it is.
    knows = "--thinning" in subprocess.run([view, "--help"], capture_output=True, text=True).stdout
    if a.modes == "on" or not knows:
        modes = {"thinning on" if knows else "as built": []}
    scenes = {}
    for k in factors:
        d = os.path.join(a.work, f"forest_{k}x")
        mirror(a.scene, d, except_names=("scene.json",))
        scene = denser(base, k, a.spread)
        with open(os.path.join(d, "scene.json"), "w") as f:
            json.dump(scene, f)
        packs = os.path.join(a.work, f"forest_{k}x_packs")
        cook_s, _ = run([cook, os.path.join(d, "scene.json"), "-o", packs, "-q", "--force"])
        for m in modes:
            scenes[(k, m)] = {"trees": len(scene["groups"]["trees"]["instances"]), "packs": packs, "cook_s": cook_s,
                              "frame": [], "first": [], "rss": []}

    stats_path = os.path.join(a.work, "stats.json")
    for round_index in range(a.rounds):
        for k in factors:
            # The modes' order turns round by round, so neither always runs first.
            order = list(modes.items())
            for m, extra in order if round_index % 2 == 0 else order[::-1]:
                s = scenes[(k, m)]
                _, rss = run([view, s["packs"], "--headless", "--size", a.size, "--frames", str(a.frames),
                              "--stats", stats_path] + extra)
                with open(stats_path) as f:
                    st = json.load(f)
                s["frame"].append(st["cpu_frame_ms"]["median"])
                s["first"].append(st["time_to_first_frame_ms"])
                s["rss"].append(st["peak_rss_bytes"])
                for key, name in (("triangles", "triangles"), ("draw_calls", "draw_calls")):
                    s[key] = st[name]["last"]
                s["instances"] = st["instances_drawn"]
                s["thinned"] = st.get("thinned", 0)
                s["gpu_ms"] = st["gpu_ms"]
                s["pass_fragments"] = st["pass_fragments"]

    out = {"size": a.size, "rounds": a.rounds, "spread": a.spread, "modes": {}}
    for m in modes:
        rows = table(scenes, factors, m)
        out["modes"][m] = rows
        print(f"dense forests, {m}: {a.size}, --frames {a.frames}, default camera, medians of {a.rounds} "
              f"rounds alternating scenes and modes; ratios against the 1x scene of the same mode")
        print_rows(rows)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


def table(scenes, factors, mode):
    rows = []
    for k in factors:
        s = scenes[(k, mode)]
        frame, first, rss = (statistics.median(s[n]) for n in ("frame", "first", "rss"))
        rows.append({"factor": k, "trees": s["trees"], "triangles": s["triangles"], "instances": s["instances"],
                     "thinned": s["thinned"], "draw_calls": s["draw_calls"], "frame_ms": round(frame, 1),
                     "first_frame_ms": round(first, 1), "peak_rss": rss, "pack_bytes": dir_bytes(s["packs"]),
                     "cook_s": round(s["cook_s"], 3), "gpu_ms": {p: round(v, 1) for p, v in s["gpu_ms"].items()},
                     "pass_fragments": s["pass_fragments"]})
    one = rows[0]
    # The context: what the viewer holds besides its packs, taken from the 1x scene.
    context = one["peak_rss"] - one["pack_bytes"]
    for row in rows:
        row["frame_over_1x"] = round(row["frame_ms"] / one["frame_ms"], 3)
        row["first_over_1x"] = round(row["first_frame_ms"] / one["first_frame_ms"], 3)
        row["rss_over_1x"] = round(row["peak_rss"] / one["peak_rss"], 3)
        row["rss_over_packs_and_context"] = round(row["peak_rss"] / (row["pack_bytes"] + context), 3)
        row["cook_over_1x"] = round(row["cook_s"] / one["cook_s"], 3)
    return rows


def print_rows(rows):
    print(f"{'trees':>8} {'triangles':>10} {'instances':>9} {'thinned':>7} {'calls':>5} {'median frame':>18} "
          f"{'peak RSS (x 1x, x packs+context)':>33} {'packs':>8} {'first frame':>17} {'cook':>13}")
    for r in rows:
        print(f"{r['trees']:>8} {r['triangles']:>10} {r['instances']:>9} {r['thinned']:>7} {r['draw_calls']:>5} "
              f"{r['frame_ms']:>9.1f} ms {r['frame_over_1x']:>5.2f}x "
              f"{r['peak_rss'] / 1e6:>10.0f} MB {r['rss_over_1x']:>5.2f}x {r['rss_over_packs_and_context']:>5.2f}x "
              f"{r['pack_bytes'] / 1e6:>12.1f} MB "
              f"{r['first_frame_ms'] / 1000:>6.2f} s {r['first_over_1x']:>5.2f}x "
              f"{r['cook_s']:>5.2f} s {r['cook_over_1x']:>4.2f}x")
    print("per pass, the last round's last frame (GPU ms):")
    for r in rows:
        print(f"  {r['trees']:>6} trees: " + ", ".join(f"{p} {v}" for p, v in r["gpu_ms"].items()))


if __name__ == "__main__":
    main()
