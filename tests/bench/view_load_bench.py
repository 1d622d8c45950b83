#!/usr/bin/python3
"""Load, scale and incremental-cook benchmarks for meadow-view and meadow-cook, as whole
processes, printed as one JSON object (scripts/bench.sh runs it; see docs/performance.md).
Figures, not assertions: every comparison is made within this run, with the commands of a
comparison alternated round by round and medians taken, because the machine is shared.

A figure that cannot be measured is null, with the reason in "skipped".
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run(cmd, env=None):
    """Runs a command; returns (wall seconds, peak RSS bytes). Raises on failure."""
    start = time.perf_counter()
    # stderr goes to a file, not a pipe: a chatty child (f3d's VTK) cannot fill a pipe and stall.
    with tempfile.TemporaryFile() as err_file:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err_file, env=env)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - start
        err_file.seek(0)
        err = err_file.read().decode(errors="replace")
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {err.strip()}")
    return wall, usage.ru_maxrss * 1024


def alternate(commands, rounds):
    """Runs each named command once per round, in turn; returns medians of wall and RSS."""
    walls = {k: [] for k in commands}
    rss = {k: [] for k in commands}
    for _ in range(rounds):
        for name, cmd in commands.items():
            w, r = run(cmd)
            walls[name].append(w)
            rss[name].append(r)
    return ({k: statistics.median(v) for k, v in walls.items()},
            {k: statistics.median(v) for k, v in rss.items()})


def dir_bytes(d):
    return sum(os.path.getsize(os.path.join(d, f)) for f in os.listdir(d) if f.endswith(".mpk"))


def stats_of(view, scene, size, frames, extra=()):
    out = os.path.join(os.environ.get("TMPDIR", "/tmp"), "meadow_bench_stats.json")
    run([view, scene, "--headless", "--size", size, "--frames", str(frames), "--stats", out, *extra])
    with open(out) as f:
        return json.load(f)


def mirror(src, dst, except_names=()):
    """A folder of symbolic links to src's files (sub-folders linked whole), so that one file
    can be replaced without touching the committed sources."""
    shutil.rmtree(dst, ignore_errors=True)
    os.makedirs(dst)
    for name in os.listdir(src):
        if name not in except_names:
            os.symlink(os.path.abspath(os.path.join(src, name)), os.path.join(dst, name))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="folder with meadow-view, meadow-cook, source_load")
    ap.add_argument("--scene", required=True, help="the default scene's exported folder (scene.json)")
    ap.add_argument("--tiny", required=True, help="a tiny OBJ model, the baseline of every load figure")
    ap.add_argument("--work", required=True, help="scratch folder")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--glb", help="the default scene's static GLB, for the f3d comparison")
    a = ap.parse_args()
    view, cook, src = (os.path.join(a.bin, n) for n in ("meadow-view", "meadow-cook", "source_load"))
    os.makedirs(a.work, exist_ok=True)
    skipped = {}
    out = {"rounds": a.rounds, "skipped": skipped}

    packs, raw_packs, tiny = (os.path.join(a.work, n) for n in ("packs", "packs_rgba8", "tiny"))
    run([cook, os.path.join(a.scene, "scene.json"), "-o", packs, "-q"])
    run([cook, os.path.join(a.scene, "scene.json"), "-o", raw_packs, "-q", "--raw-textures"])
    run([cook, a.tiny, "-o", tiny, "-q"])
    stats = stats_of(view, packs, "960x540", 1)
    out["renderer"] = stats["renderer"]
    out["pack_bytes"] = {"block_compressed": dir_bytes(packs), "rgba8": dir_bytes(raw_packs)}

    # ---- Load: the default scene minus the tiny model, at 64x36 (a frame costs next to nothing).
    sources = [os.path.join(a.scene, f) for f in sorted(os.listdir(a.scene))
               if f in ("static.obj", "trees.obj", "balloon.obj") or (f.startswith("rig_") and f.endswith(".obj"))]
    textures = sorted(os.path.join(a.scene, "textures", f) for f in os.listdir(os.path.join(a.scene, "textures")))
    shot = os.path.join(a.work, "shot.png")
    small, large = "64x36", "960x540"
    cmds = {
        "view_scene_64": [view, packs, "--headless", "--size", small, "--screenshot", shot],
        "view_tiny_64": [view, tiny, "--headless", "--size", small, "--screenshot", shot],
        "sources_scene_64": [src, *sources, *textures, "--sky", os.path.join(a.scene, "sky"), "--size", small, "--screenshot", shot],
        "sources_tiny_64": [src, a.tiny, "--size", small, "--screenshot", shot],
        "view_rgba8_scene_64": [view, raw_packs, "--headless", "--size", small, "--screenshot", shot],
        "view_scene_960": [view, packs, "--headless", "--size", large, "--screenshot", shot],
        "view_tiny_960": [view, tiny, "--headless", "--size", large, "--screenshot", shot],
    }
    wall, rss = alternate(cmds, a.rounds)
    load = {k: round(v, 4) for k, v in wall.items()}
    ours = wall["view_scene_64"] - wall["view_tiny_64"]
    theirs = wall["sources_scene_64"] - wall["sources_tiny_64"]
    rgba8 = wall["view_rgba8_scene_64"] - wall["view_tiny_64"]
    frame = stats_of(view, packs, large, 10)["cpu_frame_ms"]["median"]
    excess = wall["view_scene_960"] - wall["view_scene_64"]
    out["load"] = {
        "seconds": load,
        "packs_load_s": round(ours, 4),
        "sources_load_s": round(theirs, 4),
        "rgba8_packs_load_s": round(rgba8, 4),
        "packs_over_sources": round(ours / theirs, 3) if theirs > 0 else None,
        "frame_ms_960": round(frame, 1),
        "excess_960_over_64_s": round(excess, 4),
        "excess_in_frames": round(excess * 1000 / frame, 2) if frame > 0 else None,
    }
    out["memory"] = {
        "peak_rss_scene_960": rss["view_scene_960"],
        "peak_rss_tiny_960": rss["view_tiny_960"],
        "pack_bytes": dir_bytes(packs),
        "excess_over_pack_bytes": round((rss["view_scene_960"] - rss["view_tiny_960"]) / dir_bytes(packs), 3),
    }

    # ---- In a window (under Xvfb): time to the first frame, and frames while the rest streams.
    if shutil.which("xvfb-run"):
        # In a window only the scene pack joins in the first frame (sky and camera), for the
        # scene and the tiny model alike: the first frame says how soon the window shows the
        # scene, and "loaded" how soon all of it is there.
        firsts = {"scene": [], "tiny": []}
        loaded = {"scene": [], "tiny": []}
        worst = []
        stats_file = os.path.join(a.work, "window_stats.json")
        for _ in range(a.rounds):
            for name, d in (("scene", packs), ("tiny", tiny)):
                run(["xvfb-run", "-a", "-s", "-screen 0 1280x720x24", view, d, "--size", "960x540", "--frames", "20",
                     "--vsync", "off", "--stats", stats_file])
                with open(stats_file) as f:
                    s = json.load(f)
                firsts[name].append(s["time_to_first_frame_ms"])
                loaded[name].append(s["time_to_fully_loaded_ms"])
                if name == "scene":
                    worst.append(s["cpu_frame_ms"]["max"])
        f_scene, f_tiny = statistics.median(firsts["scene"]), statistics.median(firsts["tiny"])
        out["window"] = {"first_frame_ms_scene": round(f_scene, 1), "first_frame_ms_tiny": round(f_tiny, 1),
                         "scene_over_tiny": round(f_scene / f_tiny, 3),
                         "loaded_ms_scene": round(statistics.median(loaded["scene"]), 1),
                         "loaded_ms_tiny": round(statistics.median(loaded["tiny"]), 1),
                         "worst_frame_ms_while_streaming": round(statistics.median(worst), 1),
                         "steady_frame_ms": round(frame, 1)}
    else:
        out["window"] = None
        skipped["window"] = "xvfb-run is not installed"

    # ---- f3d on the default scene's static GLB, against meadow-view on the same GLB cooked.
    if not shutil.which("f3d"):
        out["f3d"] = None
        skipped["f3d"] = "f3d is not installed (Debian package f3d)"
    elif not a.glb or not os.path.exists(a.glb):
        out["f3d"] = None
        skipped["f3d"] = "no GLB export of the default scene (needs Blender)"
    else:
        glb_packs = os.path.join(a.work, "glb")
        run([cook, a.glb, "-o", glb_packs, "-q"])
        # f3d needs an X server (Xvfb); meadow-view runs headless through EGL. The X server's
        # start, timed alone in the same rounds, is taken off f3d's time.
        xvfb = ["xvfb-run", "-a", "-s", "-screen 0 1280x720x24"]
        wall, _ = alternate({
            "f3d": [*xvfb, "f3d", a.glb, "--output", shot, "--resolution", "960,540"],
            "xvfb_alone": [*xvfb, "true"],
            "meadow_view": [view, glb_packs, "--headless", "--size", large, "--screenshot", shot],
        }, a.rounds)
        f3d_alone = wall["f3d"] - wall["xvfb_alone"]
        out["f3d"] = {"seconds": {k: round(v, 4) for k, v in wall.items()},
                      "f3d_without_xvfb_s": round(f3d_alone, 4),
                      "meadow_over_f3d": round(wall["meadow_view"] / f3d_alone, 3)}

    # ---- Scale: 1x, 4x and 16x the trees.
    with open(os.path.join(a.scene, "scene.json")) as f:
        base = json.load(f)
    scale = []
    for k in (1, 4, 16):
        scene = json.loads(json.dumps(base))
        inst = base["groups"]["trees"]["instances"]
        more = []
        seed = 12345
        for copy in range(k):
            for t in inst:
                if copy == 0:
                    more.append(t)
                    continue
                seed = (seed * 1103515245 + 12345) & 0x7FFFFFFF
                dx = (seed % 1000) / 1000.0 * 8 - 4
                seed = (seed * 1103515245 + 12345) & 0x7FFFFFFF
                dz = (seed % 1000) / 1000.0 * 8 - 4
                c = dict(t)
                c["position"] = [t["position"][0] + dx, t["position"][1], t["position"][2] + dz]
                more.append(c)
        scene["groups"]["trees"]["instances"] = more
        d = os.path.join(a.work, f"scale_{k}")
        mirror(a.scene, d, except_names=("scene.json",))
        with open(os.path.join(d, "scene.json"), "w") as f:
            json.dump(scene, f)
        p = os.path.join(a.work, f"scale_{k}_packs")
        run([cook, os.path.join(d, "scene.json"), "-o", p, "-q"])
        frames = []
        rss_k = []
        for _ in range(a.rounds):
            s = stats_of(view, p, large, 10)
            frames.append(s["cpu_frame_ms"]["median"])
            rss_k.append(s["peak_rss_bytes"])
        scale.append({"trees": len(more), "frame_ms": round(statistics.median(frames), 1),
                      "draw_calls": s["draw_calls"]["last"], "pack_bytes": dir_bytes(p),
                      "peak_rss": statistics.median(rss_k)})
    for row in scale:
        row["frame_over_1x"] = round(row["frame_ms"] / scale[0]["frame_ms"], 3)
    out["scale"] = scale

    # ---- Incremental: one texture changed, against a full cook.
    inc = os.path.join(a.work, "incremental")
    mirror(a.scene, inc, except_names=("textures",))
    os.makedirs(os.path.join(inc, "textures"))
    tex_dir = os.path.join(a.scene, "textures")
    for name in os.listdir(tex_dir):
        os.symlink(os.path.abspath(os.path.join(tex_dir, name)), os.path.join(inc, "textures", name))
    inc_packs = os.path.join(a.work, "incremental_packs")
    full, one, none = [], [], []
    target = os.path.join(inc, "textures", "bark.png")
    for r in range(a.rounds):
        # The real texture for the full cook; then another real one of the same size in its
        # place (as an artist's repaint would be), alternating so that each round changes it.
        os.remove(target)
        os.symlink(os.path.abspath(os.path.join(tex_dir, "bark.png")), target)
        full.append(run([cook, os.path.join(inc, "scene.json"), "-o", inc_packs, "-q", "--force"])[0])
        os.remove(target)
        shutil.copyfile(os.path.join(tex_dir, "birch_bark.png" if r % 2 == 0 else "wood.png"), target)
        one.append(run([cook, os.path.join(inc, "scene.json"), "-o", inc_packs, "-q"])[0])
        none.append(run([cook, os.path.join(inc, "scene.json"), "-o", inc_packs, "-q"])[0])
    out["incremental"] = {"full_cook_s": round(statistics.median(full), 4),
                          "one_texture_changed_s": round(statistics.median(one), 4),
                          "nothing_changed_s": round(statistics.median(none), 4),
                          "one_texture_over_full": round(statistics.median(one) / statistics.median(full), 3)}
    json.dump(out, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
