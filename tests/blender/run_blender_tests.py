#!/usr/bin/python3
"""The Blender side, with real Blender: run by ctest as
  run_blender_tests.py SOURCE_DIR BUILD_BIN_DIR TEST
TEST: export_reproduces_committed | broken_conventions | moved_tree | author_deterministic | addon |
      export_only_what_changed | export_warnings | camera_bounds | balloon_flight | emitters | rigs |
      lamp_fixtures
"""

import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile

SRC, BIN, TEST = sys.argv[1], sys.argv[2], sys.argv[3]
BLENDER = os.environ.get("BLENDER", "blender")


def blender(*args, expect=0):
    r = subprocess.run([BLENDER, "-b", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=900)
    if expect is not None and r.returncode != expect:
        sys.exit("blender %s exited %d, expected %d\n%s\n%s" % (" ".join(args), r.returncode, expect, r.stdout[-3000:],
                                                                r.stderr[-3000:]))
    return r


def check(cond, msg):
    if not cond:
        sys.exit("FAILED: " + msg)
    print("ok: " + msg)


def obj_stats(path):
    tris, lo, hi = 0, [1e30] * 3, [-1e30] * 3
    with open(path) as f:
        for line in f:
            if line.startswith("f "):
                tris += len(line.split()) - 3
            elif line.startswith("v "):
                v = [float(x) for x in line.split()[1:4]]
                lo = [min(a, b) for a, b in zip(lo, v)]
                hi = [max(a, b) for a, b in zip(hi, v)]
    return tris, lo, hi


def close(a, b, tol=1e-3):
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(close(x, y, tol) for x, y in zip(a, b))
    return abs(a - b) <= tol


def format_version():
    """kFormatVersion, read from format.h, so that a format change needs no edit here."""
    here = os.path.dirname(os.path.abspath(__file__))
    header = open(os.path.join(here, "..", "..", "pipeline", "pack", "include", "meadow", "pack", "format.h")).read()
    return int(re.search(r"kFormatVersion = (\d+);", header).group(1))


def pack_instances(path):
    """Instances of a Meadow pack, read with the layout of format.h (the Instance table has
    not changed since format 1)."""
    data = open(path, "rb").read()
    magic, version, kind, hsize, req, opt, toc_off, toc_count = struct.unpack_from("<8sIHHIIQI", data, 0)
    assert magic == b"MEADOWPK" and version == format_version(), (path, version)
    for i in range(toc_count):
        e = toc_off + 64 * i
        ckind, codec, flags, off, stored, raw, count, stride = struct.unpack_from("<IHHQQQQI", data, e)
        if ckind == int.from_bytes(b"INST", "little"):
            return [struct.unpack_from("<II12f6f4f", data, off + 96 * k) for k in range(count)]
    return []


def pack_chunks(path):
    """Chunk kind (four characters) -> (payload bytes, count) of a Meadow pack of this format."""
    data = open(path, "rb").read()
    magic, version, kind, hsize, req, opt, toc_off, toc_count = struct.unpack_from("<8sIHHIIQI", data, 0)
    assert magic == b"MEADOWPK" and version == format_version(), (path, version)
    out = {}
    for i in range(toc_count):
        ckind, codec, flags, off, stored, raw, count, stride = struct.unpack_from("<IHHQQQQI", data, toc_off + 64 * i)
        out[ckind.to_bytes(4, "little").decode("ascii", "replace")] = (data[off:off + stored], count)
    return out


def cook(scene_json, out):
    r = subprocess.run([os.path.join(BIN, "meadow-cook"), scene_json, "-o", out, "-q"], stderr=subprocess.PIPE, text=True)
    check(r.returncode == 0, "cooked %s (%s)" % (scene_json, r.stderr.strip()))


def export_reproduces_committed():
    committed = os.path.join(SRC, "assets_src", "countryside")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "countryside")
        r = blender(os.path.join(SRC, "assets_src", "countryside.blend"), "--python", os.path.join(SRC, "blender", "export.py"),
                    "--", "--out", out)
        # Blender's reference render shows what the viewer shows: no prototype at the origin.
        check("in Blender where" not in r.stdout + r.stderr, "the default scene renders no tree prototype at the origin")
        a = json.load(open(os.path.join(committed, "scene.json")))
        b = json.load(open(os.path.join(out, "scene.json")))
        check(len(a["groups"]["trees"]["instances"]) == len(b["groups"]["trees"]["instances"]) >= 1500,
              "same tree instances (%d)" % len(b["groups"]["trees"]["instances"]))
        check(all(close(x["position"], y["position"]) and x["prototype"] == y["prototype"]
                  for x, y in zip(a["groups"]["trees"]["instances"], b["groups"]["trees"]["instances"])),
              "tree positions and kinds match")
        check([p["name"] for p in a["groups"]["trees"]["prototypes"]] == [p["name"] for p in b["groups"]["trees"]["prototypes"]],
              "same prototypes")
        check(all(p.get("far") == [p["name"] + "_far"] for p in b["groups"]["trees"]["prototypes"]),
              "every prototype has its far form")
        check([(l["name"], l["type"], l.get("night_only", False)) for l in a["lights"]] ==
              [(l["name"], l["type"], l.get("night_only", False)) for l in b["lights"]]
              and len(a["lights"]) == 5, "same lights: a sun and four points")
        check(sorted(l["name"] for l in b["lights"] if l.get("night_only")) ==
              ["BarnLamp", "StreetLampNorth", "StreetLampSouth"], "the lamps are night only, the campfire is not")
        # zip() stops at the shorter list: the lengths are checked first.
        check(len(a["tour"]["waypoints"]) == len(b["tour"]["waypoints"]) == 10
              and all(close(x["position"], y["position"]) and close(x["target"], y["target"])
                      for x, y in zip(a["tour"]["waypoints"], b["tour"]["waypoints"])),
              "the ten waypoints")
        check([(e["name"], e["kind"]) for e in a.get("emitters", [])] == [(e["name"], e["kind"]) for e in b.get("emitters", [])]
              == [("CampfireFire", "fire"), ("ChimneySmoke", "smoke")]
              and all(close(x["position"], y["position"]) for x, y in zip(a["emitters"], b["emitters"])),
              "the same emitters: the campfire's fire and the chimney's smoke")
        rigs = lambda doc: [(r["name"], len(r["path"]["samples"]), r["sway"]) for r in doc["groups"]["rigs"]]
        check(rigs(a) == rigs(b) and rigs(b)[0] == ("balloon", 576, True) and len(rigs(b)) == 3,
              "the same rigs and path samples: the balloon, which sways, and two boats (%s)" % rigs(b))
        for name in ("static.obj", "trees.obj", "rig_balloon.obj", "rig_boat1.obj", "rig_boat2.obj"):
            ta, loa, hia = obj_stats(os.path.join(committed, name))
            tb, lob, hib = obj_stats(os.path.join(out, name))
            check(ta == tb and close(loa, lob) and close(hia, hib), "%s: %d triangles, same bounds" % (name, tb))


def broken_conventions():
    cases = {
        "tree_without_prototype": "tree 'Tree.bad' instances collection 'Loose', which is not a prototype",
        "tour_without_waypoints": "collection 'Tour' has no waypoints",
        "area_light": "light 'AreaLamp' is of type AREA",
        "night_only_sun": "light 'Sun': a sun cannot be night only",
        "no_lights_collection": "the scene has no collection 'Lights'",
        "rig_loose_mesh": "mesh 'Driftwood' in 'Rigs' is not parented to an empty of 'Rigs' (its rig)",
        "camera_bounds_inverted": "scene property camera_bounds_min's y (-2) is above camera_bounds_max's (-5)",
        "camera_bounds_half": "scene property 'camera_bounds_min' is set but 'camera_bounds_max' is not",
        "emitter_bad_kind": "emitter 'Chimney': custom property 'emitter' is 'steam'; expected one of smoke, fire",
        "emitter_not_empty": "object 'Kettle' in 'Effects' is not an empty",
        "emitter_bad_rate": "emitter 'Chimney': custom property 'rate' is 5; expected a number from 0.01 to 4",
    }
    with tempfile.TemporaryDirectory() as tmp:
        for case, message in cases.items():
            blend = os.path.join(tmp, case + ".blend")
            blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", case, blend)
            r = blender(blend, "--python", os.path.join(SRC, "blender", "export.py"), "--", "--out",
                        os.path.join(tmp, case), expect=None)
            check(r.returncode == 1 and message in r.stderr, "%s: exit 1 with \"%s\" (got %d: %s)" %
                  (case, message, r.returncode, r.stderr.strip().splitlines()[-1:] if r.stderr.strip() else ""))
        blend = os.path.join(tmp, "valid.blend")
        blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", "valid", blend)
        blender(blend, "--python", os.path.join(SRC, "blender", "export.py"), "--", "--out", os.path.join(tmp, "valid"))
        check(os.path.isfile(os.path.join(tmp, "valid", "scene.json")), "a valid scene exports")
        lights = json.load(open(os.path.join(tmp, "valid", "scene.json")))["lights"]
        check([(l["name"], l.get("night_only")) for l in lights] == [("Lamp", True), ("Sun", None)],
              "a light's custom property night_only reaches scene.json (got %s)" % [(l["name"], l.get("night_only")) for l in lights])


def moved_tree():
    with tempfile.TemporaryDirectory() as tmp:
        for case in ("valid", "moved_tree"):
            blend = os.path.join(tmp, case + ".blend")
            blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", case, blend)
            for fmt in ("obj", "glb"):
                out = os.path.join(tmp, case + "_" + fmt)
                blender(blend, "--python", os.path.join(SRC, "blender", "export.py"), "--", "--out", out, "--format", fmt)
                cook(os.path.join(out, "scene.json"), os.path.join(tmp, case + "_" + fmt + "_packs"))
        a = json.load(open(os.path.join(tmp, "valid_obj", "scene.json")))["groups"]["trees"]["instances"]
        b = json.load(open(os.path.join(tmp, "moved_tree_obj", "scene.json")))["groups"]["trees"]["instances"]
        check(close(b[1]["position"][0] - a[1]["position"][0], 5.0) and close(a[0]["position"], b[0]["position"]),
              "the moved tree moved 5 m in scene.json, the others did not")
        for fmt in ("obj", "glb"):
            pa = pack_instances(os.path.join(tmp, "valid_" + fmt + "_packs", "trees.mpk"))
            pb = pack_instances(os.path.join(tmp, "moved_tree_" + fmt + "_packs", "trees.mpk"))
            # transform row 0, column 3: the x translation
            check(len(pa) == len(pb) == 3 and close(pb[1][2 + 3] - pa[1][2 + 3], 5.0) and close(pb[0][2 + 3], pa[0][2 + 3]),
                  "%s route: the moved tree moved 5 m in trees.mpk" % fmt)
        # Both routes cook the same scene.
        po = pack_instances(os.path.join(tmp, "valid_obj_packs", "trees.mpk"))
        pg = pack_instances(os.path.join(tmp, "valid_glb_packs", "trees.mpk"))
        check(len(po) == len(pg) == 3 and all(close(x[2:14], y[2:14]) for x, y in zip(po, pg)),
              "OBJ and GLB routes give the same instances")


def author_deterministic():
    with tempfile.TemporaryDirectory() as tmp:
        stats = []
        for run in ("a", "b"):
            blend = os.path.join(tmp, run, "countryside.blend")
            blender("--factory-startup", "--python", os.path.join(SRC, "blender", "author_countryside.py"), "--",
                    "--out", blend, "--no-render")
            r = blender(blend, "--python", os.path.join(SRC, "tests", "blender", "scene_stats.py"))
            lines = [l for l in r.stdout.splitlines() if l.startswith("STATS ")]
            check(len(lines) == 1, "scene_stats.py printed its STATS line (%s)" % r.stderr.strip()[-500:])
            line = lines[0]
            stats.append(json.loads(line[6:]))
        check(stats[0] == stats[1], "two runs give the same %d objects, triangle counts and bounds" % len(stats[0]))
        trees = [o for o in stats[0] if o.get("instances")]
        check(len(trees) >= 1500 and len({o["instances"] for o in trees}) >= 3,
              "at least 1500 trees of three kinds (%d)" % len(trees))
        # Most of them in the stands on the valley's flanks and the near hills, beyond its floor.
        flanks = [o for o in trees if math.hypot(o["location"][0], o["location"][1]) > 26]
        check(len(flanks) >= 0.8 * len(trees), "%d of %d trees on the flanks and hills" % (len(flanks), len(trees)))
        # The land reaches 2 km out on every side of the valley.
        far = [o for o in stats[0] if o["name"].startswith("Far") and o["type"] == "MESH"]
        lo = [min(o["bounds"][0][i] for o in far) for i in range(2)]
        hi = [max(o["bounds"][1][i] for o in far) for i in range(2)]
        check(far and min(-lo[0], -lo[1], hi[0], hi[1]) >= 2000, "terrain to 2 km on every side (%s .. %s)" % (lo, hi))


# Drives the installed add-on inside Blender: settings in the .blend, Export & Cook, its report.
ADDON_DRIVER = """
import bpy, json, os, sys
addon = bpy.context.preferences.addons.get("meadow_addon")
s = bpy.context.scene.meadow if addon else None
result = {"enabled": addon is not None}
if s:
    d = os.environ["MEADOW_TEST_OUT"]
    if os.environ.get("MEADOW_TEST_SET"):
        s.out_dir, s.packs_dir, s.cooker = os.path.join(d, "export"), os.path.join(d, "packs"), os.environ["MEADOW_COOK"]
        # One image that two static meshes' material shares, to see that its path is put back.
        os.makedirs(d, exist_ok=True)
        img = bpy.data.images.new("Shared", 8, 8)
        img.filepath_raw = os.path.join(d, "shared.png")
        img.file_format = "PNG"
        img.save()
        mat = bpy.data.materials.new("SharedMat")
        mat.use_nodes = True
        tex = mat.node_tree.nodes.new("ShaderNodeTexImage")
        tex.image = img
        mat.node_tree.links.new(tex.outputs["Color"], mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"])
        for o in [o for o in bpy.data.collections["Static"].all_objects if o.type == "MESH"][:2]:
            o.data.materials.clear()
            o.data.materials.append(mat)
    bpy.context.scene.frame_set(7)
    images = {i.name: i.filepath for i in bpy.data.images}
    try:
        result["ran"] = list(bpy.ops.meadow.export_cook())
    except RuntimeError as e:  # an operator that reports an error raises when called from Python
        result["ran"] = ["ERROR", str(e)]
    result["ok"], result["report"] = s.last_ok, s.last_report
    result["images_kept"] = images == {i.name: i.filepath for i in bpy.data.images}
    result["images"] = len(images)
    result["frame_kept"] = bpy.context.scene.frame_current == 7
    result["settings"] = [s.out_dir, s.packs_dir]
    if os.environ.get("MEADOW_TEST_SAVE"):
        bpy.ops.wm.save_mainfile()
print("ADDON " + json.dumps(result))
"""


def addon():
    with tempfile.TemporaryDirectory() as tmp:
        # A Blender of its own: the documented install command, into a user folder in tmp.
        env = dict(os.environ, BLENDER_USER_CONFIG=os.path.join(tmp, "config"), BLENDER_USER_SCRIPTS=os.path.join(tmp, "scripts"),
                   PATH=os.path.dirname(BLENDER) + os.pathsep + os.environ["PATH"])
        r = subprocess.run(["bash", os.path.join(SRC, "scripts", "install_blender_addon.sh")], env=env, text=True,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)
        check(r.returncode == 0 and "installed and enabled" in r.stdout, "install_blender_addon.sh (%s)" % r.stdout.strip()[-300:])

        def drive(blend, out, set_paths=False, save=False):
            e = dict(env, MEADOW_TEST_OUT=out, MEADOW_COOK=os.path.join(BIN, "meadow-cook"))
            if set_paths:
                e["MEADOW_TEST_SET"] = "1"
            if save:
                e["MEADOW_TEST_SAVE"] = "1"
            r = subprocess.run([BLENDER, "-b", blend, "--python-expr", ADDON_DRIVER], env=e, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=900)
            lines = [l for l in r.stdout.splitlines() if l.startswith("ADDON ")]
            check(lines, "the add-on driver ran (%s)" % r.stderr.strip()[-500:])
            return json.loads(lines[0][6:])

        valid, broken = os.path.join(tmp, "valid.blend"), os.path.join(tmp, "broken.blend")
        blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", "valid", valid)
        blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--",
                "tree_without_prototype", broken)
        out = os.path.join(tmp, "valid_out")
        first = drive(valid, out, set_paths=True, save=True)
        check(first["enabled"], "the add-on is enabled after the install")
        check(first["ran"] == ["FINISHED"] and first["ok"], "Export & Cook finished (%s)" % first["report"])
        check("cooked static.mpk, trees.mpk, balloon.mpk, scene.mpk" in first["report"], "the report lists the cooked packs")
        check(all(os.path.isfile(os.path.join(out, "packs", f)) for f in ("static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk")),
              "the four packs are in the packs folder")
        check(first["images"] >= 1 and first["images_kept"], "the .blend's image paths are as they were (a shared one too)")
        check(first["frame_kept"], "the current frame is as it was")
        # The settings were saved in the .blend: a second run uses them, and cooks nothing.
        second = drive(valid, out)
        check(second["settings"] == first["settings"], "the folders were kept in the .blend")
        check(second["ok"] and "up to date static.mpk, trees.mpk, balloon.mpk, scene.mpk" in second["report"],
              "nothing changed, nothing cooked (%s)" % second["report"])
        bad = drive(broken, os.path.join(tmp, "broken_out"), set_paths=True)
        check(not bad["ok"] and bad["ran"][0] == "ERROR" and "Tree.bad" in bad["report"],
              "a broken convention is reported with the object's name (%s)" % bad["report"])


SELECTIVE_DRIVER = """
import bpy, json, os, sys
sys.path.insert(0, os.path.join(os.environ["MEADOW_SRC"], "blender"))
from meadow_addon.exporter import export_scene
out = os.environ["MEADOW_TEST_OUT"]
files = ("static.obj", "trees.obj", "balloon.obj", "scene.json")
def stamps():
    return {f: os.stat(os.path.join(out, f)).st_mtime_ns for f in files}
lines = {}
lines["first"] = export_scene(out)
first = stamps()
lines["again"] = export_scene(out)
again = stamps()
tree = [o for o in bpy.data.collections["Trees"].objects if o.type == "EMPTY"][0]
tree.location.x += 1.0
lines["moved"] = export_scene(out)
moved = stamps()
mesh = [o for o in bpy.data.collections["Static"].all_objects if o.type == "MESH"][0]
mesh.data.vertices[0].co.z += 0.25
mesh.data.update()
lines["edited"] = export_scene(out)
edited = stamps()
print("SELECTIVE " + json.dumps({"first": first, "again": again, "moved": moved, "edited": edited, "lines": lines}))
"""


def run_export_driver(tmp, driver, tag):
    """Runs `driver` (Python for Blender) on the valid small scene, exporting into tmp/out, and
    returns the JSON it printed after `tag`."""
    blend = os.path.join(tmp, "valid.blend")
    blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", "valid", blend)
    env = dict(os.environ, MEADOW_SRC=SRC, MEADOW_TEST_OUT=os.path.join(tmp, "out"))
    r = subprocess.run([BLENDER, "-b", blend, "--python-expr", driver], env=env, text=True,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=900)
    lines = [l for l in r.stdout.splitlines() if l.startswith(tag + " ")]
    check(lines, "the export driver ran (%s)" % r.stderr.strip()[-500:])
    return json.loads(lines[0][len(tag) + 1:])


def export_only_what_changed():
    with tempfile.TemporaryDirectory() as tmp:
        t = run_export_driver(tmp, SELECTIVE_DRIVER, "SELECTIVE")
        same = lambda a, b, f: t[a][f] == t[b][f]
        check(all(same("first", "again", f) for f in ("static.obj", "trees.obj", "balloon.obj")),
              "an export with nothing changed leaves every group's file as it was")
        # A group's summary line says whether it was exported; "exported" needs the line to be there.
        skipped = lambda step, group: any(l.startswith(group + ":") and "not exported again" in l for l in t["lines"][step])
        exported = lambda step, group: any(l.startswith(group + ":") and "not exported again" not in l
                                           for l in t["lines"][step])
        check(exported("first", "Static") and all(skipped("again", g) for g in ("Static", "Trees", "Balloon")),
              "the second export does not export the unchanged groups at all (%s)" % t["lines"]["again"])
        check(skipped("edited", "Trees") and exported("edited", "Static"), "an edit exports its group alone (%s)" % t["lines"]["edited"])
        check(same("again", "moved", "static.obj") and same("again", "moved", "trees.obj") and same("again", "moved", "balloon.obj")
              and not same("again", "moved", "scene.json"), "a moved tree changes scene.json alone")
        check(not same("moved", "edited", "static.obj") and same("moved", "edited", "trees.obj"),
              "an edited static mesh exports the static group again, and only it")


FLIGHT_DRIVER = """
import bpy, json, math, os, sys
sys.path.insert(0, os.path.join(os.environ["MEADOW_SRC"], "blender"))
from meadow_addon.exporter import rig_flight, rig_moves_by_own_keys
scene = bpy.context.scene
rig = bpy.data.objects["BalloonRig"]
frames = [1 + k * 0.37 for k in range(130)]  # whole frames and subframes over the keys

def by_frame_set():
    out = []
    for f in frames:
        scene.frame_set(int(math.floor(f)), subframe=f - math.floor(f))
        out.append([list(r) for r in rig.matrix_world])
    scene.frame_set(scene.frame_start)
    return out

def worst(a, b):
    return max(abs(x - y) for ma, mb in zip(a, b) for ra, rb in zip(ma, mb) for x, y in zip(ra, rb))

def keyed(mode):
    rig.animation_data_clear()
    rig.rotation_mode = mode
    for f, (x, yaw, s) in ((1, (0.0, 0.0, 1.0)), (17, (4.0, 1.2, 1.3)), (33, (9.0, -0.4, 0.8)), (49, (10.0, 2.0, 1.0))):
        rig.location = (x, 20.0, 0.5 * x)
        rig.rotation_euler = (0.1 * yaw, 0.0, yaw)
        rig.rotation_quaternion = rig.rotation_euler.to_quaternion()
        rig.scale = (s, s, 1.0)
        for path in ("location", "rotation_quaternion" if mode == "QUATERNION" else "rotation_euler", "scale"):
            rig.keyframe_insert(path, frame=f, group="Flight")
    for k, fc in enumerate(rig.animation_data.action.fcurves):
        for point in fc.keyframe_points:
            point.interpolation = ("BEZIER", "LINEAR", "CONSTANT", "SINE")[k % 4]
            point.easing = ("AUTO", "EASE_IN", "EASE_OUT", "EASE_IN_OUT")[k % 4]
    # One curve with a modifier, evaluated past the last key (cyclic extrapolation).
    rig.animation_data.action.fcurves[0].modifiers.new("CYCLES")

result = {}
def case(name):
    result[name] = [rig_moves_by_own_keys(scene, rig), worst(rig_flight(scene, rig, frames), by_frame_set())]

# The convention's rig, turning and scaling too, with several interpolations and easings.
for mode in ("XYZ", "ZXY", "QUATERNION"):
    keyed(mode)
    case(mode)
# An F-curve with no keys: Blender leaves the property at its value.
keyed("XYZ")
empty = rig.animation_data.action.fcurves.find("scale", index=2)
while empty.keyframe_points:
    empty.keyframe_points.remove(empty.keyframe_points[0])
rig.scale[2] = 0.5
case("empty curve")
# What Blender applies on top of the keys: each goes through the scene instead.
keyed("XYZ")
rig.delta_location = (0.0, 0.0, 5.0)
case("delta location")
rig.delta_location = (0.0, 0.0, 0.0)
rig.animation_data.action.groups["Flight"].mute = True
case("muted group")
rig.animation_data.action.groups["Flight"].mute = False
scene.render.frame_map_new = 200
case("time remapped")
scene.render.frame_map_new = scene.render.frame_map_old
target = bpy.data.objects.new("Target", None)
scene.collection.objects.link(target)
target.location = (3.0, 1.0, 2.0)
c = rig.constraints.new("COPY_LOCATION")
c.target = target
case("constrained")
print("FLIGHT " + json.dumps(result))
"""


def balloon_flight():
    """The balloon's path is sampled from the rig's F-curves without evaluating the scene at each
    sample (the default scene's 576 took 0.76 s that way); the samples must be what Blender
    itself evaluates: Euler and quaternion rigs with several interpolations, easings and a
    modifier; and rigs with what Blender applies on top of the keys (deltas, a muted group,
    time remapping, a constraint), which go through the scene."""
    with tempfile.TemporaryDirectory() as tmp:
        t = run_export_driver(tmp, FLIGHT_DRIVER, "FLIGHT")
        fast = {"XYZ", "ZXY", "QUATERNION", "empty curve"}
        for name, (own_keys, err) in t.items():
            check(own_keys == (name in fast), "%s: the flight is taken %s" % (
                name, "from the F-curves" if name in fast else "through the scene"))
            check(err < 1e-5, "%s: the sampled flight matches Blender's evaluation (worst difference %g)" % (name, err))


WARNINGS_DRIVER = """
import bpy, json, os, sys
sys.path.insert(0, os.path.join(os.environ["MEADOW_SRC"], "blender"))
from meadow_addon.exporter import export_scene
out = os.environ["MEADOW_TEST_OUT"]
stray = bpy.data.objects.new("StrayEmpty", None)
bpy.context.scene.collection.objects.link(stray)  # in the scene, in no Meadow collection
proto = bpy.data.collections["Prototypes"].children[0]
for o in proto.all_objects:
    o.location.x += 3.0
def warnings(out):
    return [l for l in export_scene(out) if l.startswith("warning: ")]
result = {"hidden": warnings(out + "/hidden")}
# The prototypes rendered where they are modelled, then kept out by the view layer instead.
bpy.data.collections["Prototypes"].hide_render = False
result["rendered"] = warnings(out + "/rendered")
trees = [c for c in bpy.context.view_layer.layer_collection.children if c.name == "Trees"][0]
[c for c in trees.children if c.name == "Prototypes"][0].exclude = True
result["excluded"] = warnings(out + "/excluded")
print("WARNINGS " + json.dumps(result))
"""


def export_warnings():
    with tempfile.TemporaryDirectory() as tmp:
        result = run_export_driver(tmp, WARNINGS_DRIVER, "WARNINGS")
        warnings = result["hidden"]
        check(any("object 'StrayEmpty' is in none of the collections" in w for w in warnings),
              "an object outside every collection is a warning that names it (%s)" % warnings)
        check(any("tree prototype '" in w and "from the origin" in w for w in warnings),
              "a tree prototype away from the origin is a warning (%s)" % warnings)
        rendered = lambda ws: [w for w in ws if "in Blender where" in w]
        check(not rendered(warnings), "prototypes hidden from renders are no warning (%s)" % warnings)
        check(any("'Prototypes'" in w and "at the origin" in w for w in rendered(result["rendered"])),
              "prototypes that Blender renders at the origin are a warning naming the collection (%s)" % result["rendered"])
        check(not rendered(result["excluded"]), "prototypes excluded from the view layer are no warning (%s)"
              % result["excluded"])


def camera_bounds():
    """The camera's limits (#13): meadow_ground objects become scene.json's ground list and the
    scene properties its camera bounds and clearance, which the cooker bakes into the packs."""
    with tempfile.TemporaryDirectory() as tmp:
        for case in ("valid", "camera_bounds"):
            blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", case,
                    os.path.join(tmp, case + ".blend"))
        plain = os.path.join(tmp, "valid_obj")
        blender(os.path.join(tmp, "valid.blend"), "--python", os.path.join(SRC, "blender", "export.py"), "--", "--out", plain)
        doc = json.load(open(os.path.join(plain, "scene.json")))
        check("ground" not in doc["groups"]["static"] and "bounds" not in doc["camera"] and "clearance" not in doc["camera"],
              "a scene without the properties exports no ground, bounds or clearance (%s)" % doc["camera"])
        for fmt in ("obj", "glb"):
            out = os.path.join(tmp, "bounded_" + fmt)
            r = blender(os.path.join(tmp, "camera_bounds.blend"), "--python", os.path.join(SRC, "blender", "export.py"), "--",
                        "--out", out, "--format", fmt)
            doc = json.load(open(os.path.join(out, "scene.json")))
            check(doc["groups"]["static"].get("ground") == ["Ground"],
                  "%s: the static mesh marked meadow_ground is the ground, the shed is not (%s)" %
                  (fmt, doc["groups"]["static"].get("ground")))
            check(doc["camera"].get("bounds") == {"min": [-15.0, -2.0, -12.0], "max": [15.0, 30.0, 12.0]}
                  and doc["camera"].get("clearance") == 2.0,
                  "%s: camera_bounds_min/max and camera_clearance become camera.bounds and clearance (%s)" % (fmt, doc["camera"]))
            check("object 'loose_thing' has meadow_ground but is not a mesh in 'Static'" in r.stderr,
                  "%s: meadow_ground outside 'Static' is a warning that names the object" % fmt)
            packs = os.path.join(tmp, "bounded_" + fmt + "_packs")
            cook(os.path.join(out, "scene.json"), packs)
            static, scene = pack_chunks(os.path.join(packs, "static.mpk")), pack_chunks(os.path.join(packs, "scene.mpk"))
            check("GRND" in static and "GHGT" in static, "%s: static.mpk holds the ground heightfield" % fmt)
            ox, oz, cell, cols, rows, lo, hi = struct.unpack_from("<3f2I2f", static["GRND"][0])
            # The ground box is 40 m square with its top at y 0; the shed (2 m high) is not ground.
            check(close([ox, oz, lo, hi], [-20, -20, 0, 0]) and cols == rows == 161 and close(cell, 0.25),
                  "%s: the heightfield covers the ground's 40 m at 0.25 m, at its height, without the shed "
                  "(origin %g %g, %dx%d, cell %g, heights %g..%g)" % (fmt, ox, oz, cols, rows, cell, lo, hi))
            cam = struct.unpack_from("<7fI", scene["CAMB"][0])
            check(close(list(cam[:7]), [-15, -2, -12, 15, 30, 12, 2]) and cam[7] == 1,
                  "%s: scene.mpk holds the camera's box and clearance (%s)" % (fmt, cam))


def emitters():
    """Smoke and fire: the empties of the optional collection Effects become scene.json's
    emitters, which the cooker puts into the scene pack; a scene without it has none."""
    with tempfile.TemporaryDirectory() as tmp:
        for case in ("valid", "emitters"):
            blend = os.path.join(tmp, case + ".blend")
            blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", case, blend)
            out = os.path.join(tmp, case)
            r = blender(blend, "--python", os.path.join(SRC, "blender", "export.py"), "--", "--out", out)
            doc = json.load(open(os.path.join(out, "scene.json")))
            packs = os.path.join(tmp, case + "_packs")
            cook(os.path.join(out, "scene.json"), packs)
            chunks = pack_chunks(os.path.join(packs, "scene.mpk"))
            if case == "valid":
                check("emitters" not in doc and "EMIT" not in chunks, "a scene without 'Effects' has no emitters")
                continue
            check(doc.get("emitters") == [
                {"name": "Chimney", "kind": "smoke", "position": [1.0, 4.0, 1.0], "rate": 2.0},
                {"name": "Fire", "kind": "fire", "position": [3.0, 0.1, -2.0], "size": 0.5}],
                "the empties' custom properties reach scene.json (%s)" % doc.get("emitters"))
            check("Effects" not in r.stderr, "no warning for the emitters (%s)" % r.stderr.strip()[-300:])
            payload, count = chunks.get("EMIT", (b"", 0))
            rows = [struct.unpack_from("<IB3x3f2fI", payload, 32 * k) for k in range(count)]
            check(count == 2 and [row[1] for row in rows] == [0, 1]
                  and close(list(rows[0][2:7]), [1, 4, 1, 2, 1]) and close(list(rows[1][2:7]), [3, 0.1, -2, 1, 0.5]),
                  "scene.mpk holds the emitters (%s)" % rows)


def rigs():
    """Each empty of a Rigs collection with meshes is a rig: exported in its own space, its path
    sampled at 12 Hz, cooked into a mesh and a path of the balloon pack beside an older scene's
    Balloon; a scene with neither collection exports and cooks without them."""
    with tempfile.TemporaryDirectory() as tmp:
        for case in ("rigs", "no_rigs"):
            blend = os.path.join(tmp, case + ".blend")
            blender("--factory-startup", "--python", os.path.join(SRC, "tests", "blender", "make_scene.py"), "--", case, blend)
            for fmt in ("obj", "glb"):
                out = os.path.join(tmp, case + "_" + fmt)
                blender(blend, "--python", os.path.join(SRC, "blender", "export.py"), "--", "--out", out, "--format", fmt)
                cook(os.path.join(out, "scene.json"), os.path.join(out, "packs"))
        for fmt in ("obj", "glb"):
            doc = json.load(open(os.path.join(tmp, "rigs_" + fmt, "scene.json")))
            rigs = doc["groups"].get("rigs", [])
            check([(r["name"], r["sources"], r["sway"]) for r in rigs] ==
                  [("boat1", ["rig_boat1." + fmt], False), ("boat2_001", ["rig_boat2_001." + fmt], False)]
                  and "balloon" in doc["groups"], "%s: two rigs, named for their empties, beside the balloon (%s)" % (fmt, [r["name"] for r in rigs]))
            for r, radius in zip(rigs, (6.0, 3.0)):
                s = r["path"]["samples"]
                xz = [math.hypot(p["position"][0], p["position"][2]) for p in s]
                check(r["path"]["sample_rate"] == 12.0 and len(s) == 24 and all(abs(p["position"][1]) < 1e-4 for p in s)
                      and all(abs(d - radius) < 0.3 for d in xz) and not close(s[0]["position"], s[6]["position"]),
                      "%s: %s goes round its circle at y 0, sampled at 12 Hz (%d samples)" % (fmt, r["name"], len(s)))
            chunks = pack_chunks(os.path.join(tmp, "rigs_" + fmt, "packs", "balloon.mpk"))
            paths = [struct.unpack_from("<IIIfIIII", chunks["PATH"][0], 32 * k) for k in range(chunks["PATH"][1])]
            check(len(paths) == 3 and sorted(p[5] for p in paths) == [0, 1, 2] and [p[4] for p in paths] == [1, 1, 3],
                  "%s: balloon.mpk holds three paths, each moving a mesh of its own; only the balloon sways (%s)" % (fmt, paths))
            doc = json.load(open(os.path.join(tmp, "no_rigs_" + fmt, "scene.json")))
            check("rigs" not in doc["groups"] and "balloon" not in doc["groups"]
                  and not os.path.exists(os.path.join(tmp, "no_rigs_" + fmt, "packs", "balloon.mpk"))
                  and os.path.isfile(os.path.join(tmp, "no_rigs_" + fmt, "packs", "scene.mpk")),
                  "%s: a scene with neither Balloon nor Rigs exports and cooks without them" % fmt)


def lamp_fixtures():
    """render_reference.py's night renders let the lamps shine out of their fixtures: in the
    committed scene those are the street lamps' posts and glass and the barn's lantern (whose
    lights sit inside them), not the buildings around them. Through its own render loop (each
    render recorded, not made): at night no fixture casts a shadow, by day each casts as the
    scene has it (one set not to cast beforehand stays so)."""
    probe = (
        "import sys, json, bpy\n"
        "sys.path.insert(0, %r)\n"
        "import render_reference as rr\n"
        "scene = bpy.context.scene\n"
        "names = sorted(o.name for o, _ in rr.lamp_fixtures(scene))\n"
        "bpy.data.objects['BarnLanternFrame'].visible_shadow = False\n"
        "seen = []\n"
        "def record(scene, path, pos, target, world):\n"
        "    seen.append({n: bpy.data.objects[n].visible_shadow for n in names + ['House']})\n"
        "jobs = [dict(name=t, camera='27,8,-3.5:0,2,0', time=t, reference='/tmp/unused_' + t + '.png')\n"
        "        for t in ('day', 'night', 'day')]\n"
        "rr.render_views(scene, jobs, record)\n"
        "print('FIXTURES ' + json.dumps({'names': names, 'seen': seen}))\n" % os.path.join(SRC, "blender"))
    r = blender(os.path.join(SRC, "assets_src", "countryside.blend"), "--python-expr", probe)
    lines = [l for l in r.stdout.splitlines() if l.startswith("FIXTURES ")]
    check(len(lines) == 1, "the probe printed its FIXTURES line (%s)" % r.stderr.strip()[-500:])
    got = json.loads(lines[0][9:])
    check(got["names"] == ["BarnLantern", "BarnLanternFrame", "StreetLampGlass", "StreetLamps"],
          "the lamps' fixtures, and nothing else near a lamp (%s)" % got["names"])
    day = {"BarnLantern": True, "BarnLanternFrame": False, "StreetLampGlass": True, "StreetLamps": True, "House": True}
    night = dict(day, BarnLantern=False, StreetLampGlass=False, StreetLamps=False)
    check(got["seen"] == [day, night, day],
          "day, night, day: no fixture casts at night, each casts by day as the scene has it, the house always (%s)"
          % got["seen"])


globals()[TEST]()
