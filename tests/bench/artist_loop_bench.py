"""The artist's loop, timed (issue #11): a tree moved in Blender, Export & Cook clicked, until an
open meadow-view has drawn and finished a frame with it.

One Blender (the default scene, the add-on's real operator) and one headless viewer per size run
side by side on the same packs folder. Each round moves a tree by a metre (back and forth), runs
bpy.ops.meadow.export_cook(), and waits for the viewer's "reloaded trees.mpk" line, which it
prints once a finished frame shows the new pack. The baseline, measured in the same run, is the
loop by hand that the issue started from: a headless `blender -b ... export.py` into a fresh
folder, then `meadow-cook`.

Prints JSON: per size, medians (and the spread) of click -> shown, and of the export and the
cook within it; the baseline's parts; and the ratio. Uses only Python's standard library.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

DRIVER = r'''
import bpy, os, sys, time
sys.path.insert(0, os.path.join(REPO, "blender"))
import meadow_addon
meadow_addon.register()
s = bpy.context.scene.meadow
s.out_dir, s.packs_dir, s.cooker, s.format = OUT, PACKS, COOKER, "obj"
assert bpy.ops.meadow.export_cook() == {"FINISHED"}, s.last_report
tree = [o for o in bpy.data.collections["Trees"].objects if o.type == "EMPTY"][0]
print("READY", flush=True)
for line in sys.stdin:
    step = float(line)
    t0 = time.time()
    tree.location.x += step
    ok = bpy.ops.meadow.export_cook() == {"FINISHED"}
    print("CLICK %.6f %.6f %s %s" % (t0, time.time() - t0, ok, s.last_report.replace("\n", " | ")), flush=True)
'''


class Lines:
    """Lines of a process's stdout, each with the time it arrived."""

    def __init__(self, stream):
        self.lines, self.cond = [], threading.Condition()
        threading.Thread(target=self._read, args=(stream,), daemon=True).start()

    def _read(self, stream):
        for line in stream:
            with self.cond:
                self.lines.append((time.time(), line.rstrip("\n")))
                self.cond.notify_all()
        with self.cond:
            self.lines.append((time.time(), None))
            self.cond.notify_all()

    def wait_for(self, start, pred, timeout):
        """The first (time, line) at index >= start for which pred(line), or None."""
        until = time.time() + timeout
        with self.cond:
            i = start
            while True:
                while i < len(self.lines):
                    t, line = self.lines[i]
                    if line is None:
                        return None
                    if pred(line):
                        return t, line, i
                    i += 1
                left = until - time.time()
                if left <= 0:
                    return None
                self.cond.wait(left)


def spread(xs):
    return {"median": round(statistics.median(xs), 3), "min": round(min(xs), 3), "max": round(max(xs), 3)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--blend", required=True)
    ap.add_argument("--sizes", default="320x180,960x540")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--work", default=None)
    a = ap.parse_args()
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    work = a.work or tempfile.mkdtemp(prefix="meadow_loop_")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out, packs = os.path.join(work, "export"), os.path.join(work, "packs")
    cooker = os.path.join(os.path.abspath(a.bin), "meadow-cook")
    viewer = os.path.join(os.path.abspath(a.bin), "meadow-view")
    result = {"rounds": a.rounds}

    # The baseline: the loop by hand, from scratch (Blender's start, a whole export, a cook).
    hand = os.path.join(work, "by_hand")
    t0 = time.time()
    r = subprocess.run(["blender", "-b", a.blend, "--python", os.path.join(repo, "blender", "export.py"), "--",
                        "--out", hand + "/export"], capture_output=True, text=True)
    t1 = time.time()
    if r.returncode != 0:
        sys.exit("the headless export failed:\n" + r.stdout[-2000:] + r.stderr[-2000:])
    subprocess.run([cooker, hand + "/export/scene.json", "-o", hand + "/packs", "-q"], check=True)
    t2 = time.time()
    result["by_hand"] = {"export_s": round(t1 - t0, 3), "cook_s": round(t2 - t1, 3), "total_s": round(t2 - t0, 3)}

    driver = os.path.join(work, "driver.py")
    with open(driver, "w") as f:
        f.write("REPO, OUT, PACKS, COOKER = %r, %r, %r, %r\n" % (repo, out, packs, cooker) + DRIVER)
    bl = subprocess.Popen(["blender", "-b", a.blend, "--python", driver], stdin=subprocess.PIPE,
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    bl_out = Lines(bl.stdout)
    if not bl_out.wait_for(0, lambda l: l == "READY", 300):
        sys.exit("Blender did not get ready:\n" + "\n".join(l for _, l in bl_out.lines if l)[-2000:])
    step = 1.0
    for size in a.sizes.split(","):
        v = subprocess.Popen([viewer, packs, "--headless", "--size", size, "--frames", "1000000"],
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        v_out = Lines(v.stdout)
        time.sleep(3)  # loaded, drawing
        shown, cooks = [], []
        for _ in range(a.rounds):
            mark_v, mark_b = len(v_out.lines), len(bl_out.lines)
            bl.stdin.write("%r\n" % step)
            bl.stdin.flush()
            step = -step
            click = bl_out.wait_for(mark_b, lambda l: l.startswith("CLICK "), 60)
            if not click:
                sys.exit("the click did not finish")
            parts = click[1].split(" ", 4)
            t_click, took, ok = float(parts[1]), float(parts[2]), parts[3] == "True"
            if not ok or "cooked trees.mpk" not in parts[4]:
                sys.exit("Export & Cook: " + parts[4])
            seen = v_out.wait_for(mark_v, lambda l: "reloaded trees.mpk" in l, 30)
            if not seen:
                sys.exit("the viewer at %s did not reload trees.mpk" % size)
            shown.append(seen[0] - t_click)
            cooks.append(took)
            time.sleep(1.5)  # the viewer settles; the next round starts from a steady frame rate
        v.terminate()
        v.wait()
        result[size] = {"click_to_shown_s": spread(shown), "export_and_cook_s": spread(cooks),
                        "vs_by_hand": round(statistics.median(shown) / result["by_hand"]["total_s"], 3)}
    bl.stdin.close()
    bl.wait()
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
