"""Run inside Blender: builds a small scene that follows the conventions, or breaks one of
them, and saves it. blender -b --factory-startup --python make_scene.py -- CASE OUT.blend

CASE: valid | tree_without_prototype | tour_without_waypoints | area_light | no_lights_collection
      | night_only_sun (the sun's custom property night_only set)
      | moved_tree (valid, with Tree.001 five metres further along +x)
      | camera_bounds (valid, with Ground as meadow_ground, the camera's box and clearance, and
        meadow_ground on loose_thing, which is in no collection the export reads)
      | camera_bounds_inverted (min y above max y) | camera_bounds_half (a min without a max)
      | emitters (valid, with an Effects collection: a chimney's smoke, rate 2, and a fire, size 0.5)
      | emitter_bad_kind (an emitter whose kind is "steam") | emitter_not_empty (a mesh in Effects)
      | emitter_bad_rate (an emitter whose rate, 5, is past the cooker's 4)
      | rigs (valid, with a Rigs collection: two boats, each an empty keyframed round a pond at
        y 0, a box parented to it; the Balloon collection as it was)
      | rig_loose_mesh (rigs, with a mesh in Rigs parented to no rig)
      | no_rigs (valid, with neither a Balloon nor a Rigs collection: a scene from scratch)
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "blender"))
from meadow_addon.conventions import BALLOON_RIG, PROTOTYPES, script_args, to_blender  # noqa: E402

case, out = script_args()[:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.preferences.filepaths.save_version = 0
scene = bpy.context.scene
names = ["Static", "Trees", "Balloon", "Lights", "Tour", "Sky"]
if case == "no_lights_collection":
    names.remove("Lights")
if case == "no_rigs":
    names.remove("Balloon")
if case.startswith("rig"):
    names.append("Rigs")
C = {}
for n in names:
    C[n] = bpy.data.collections.new(n)
    scene.collection.children.link(C[n])
protos = bpy.data.collections.new(PROTOTYPES)
C["Trees"].children.link(protos)
protos.hide_render = True  # as the conventions ask: Blender renders them only through their trees


def box(name, center, size, coll):
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=to_blender(*center))
    o = bpy.context.active_object
    o.name = name
    o.scale = (size[0], size[2], size[1])
    bpy.ops.object.transform_apply(scale=True)
    for c in o.users_collection:
        c.objects.unlink(o)
    coll.objects.link(o)
    return o


box("Ground", (0, -0.5, 0), (40, 1, 40), C["Static"])
box("Shed", (5, 1, 5), (3, 2, 3), C["Static"])
pine = bpy.data.collections.new("pine")
protos.children.link(pine)
box("pine_trunk", (0, 1.5, 0), (0.3, 3, 0.3), pine)
loose = bpy.data.collections.new("Loose")
scene.collection.children.link(loose)
box("loose_thing", (0, 1, 0), (1, 1, 1), loose)
for i, x in enumerate((-6.0, -2.0, 3.0)):
    e = bpy.data.objects.new("Tree.%03d" % i, None)
    e.instance_type = "COLLECTION"
    e.instance_collection = pine
    if case == "moved_tree" and i == 1:
        x += 5.0
    e.location = to_blender(x, 0, -8)
    C["Trees"].objects.link(e)
if case == "tree_without_prototype":
    e = bpy.data.objects.new("Tree.bad", None)
    e.instance_type = "COLLECTION"
    e.instance_collection = loose
    C["Trees"].objects.link(e)
if "Balloon" in C:
    rig = bpy.data.objects.new(BALLOON_RIG, None)
    C["Balloon"].objects.link(rig)
    b = box("Envelope", (0, 2, 0), (2, 3, 2), C["Balloon"])
    b.parent = rig
    for f, x in ((1, 0.0), (49, 10.0)):
        rig.location = to_blender(x, 20, 0)
        rig.keyframe_insert("location", frame=f)
scene.frame_start, scene.frame_end = 1, 48
if "Rigs" in C:
    import math
    for k, (name, radius) in enumerate((("Boat1Rig", 6.0), ("Boat2Rig.001", 3.0))):
        rig = bpy.data.objects.new(name, None)
        C["Rigs"].objects.link(rig)
        box("Hull%d" % k, (0, 0.2, 0), (2.5, 0.5, 1), C["Rigs"]).parent = rig
        for f in range(1, 50, 4):  # once round the pond in the scene's 48 frames
            a = 2 * math.pi * (f - 1) / 48
            rig.location = to_blender(radius * math.cos(a), 0.0, radius * math.sin(a))
            rig.rotation_euler = (0.0, 0.0, -a)
            rig.keyframe_insert("location", frame=f)
            rig.keyframe_insert("rotation_euler", frame=f)
    if case == "rig_loose_mesh":
        box("Driftwood", (1, 0, 1), (1, 0.2, 0.2), C["Rigs"])
if "Lights" in C:
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    C["Lights"].objects.link(sun)
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.location = to_blender(2, 3, 2)
    lamp["night_only"] = True
    C["Lights"].objects.link(lamp)
    if case == "night_only_sun":
        sun["night_only"] = True
    if case == "area_light":
        area = bpy.data.objects.new("AreaLamp", bpy.data.lights.new("AreaLamp", "AREA"))
        C["Lights"].objects.link(area)
if case != "tour_without_waypoints":
    for i, (p, t) in enumerate((((10, 5, 10), (0, 1, 0)), ((-10, 5, 10), (0, 1, 0)))):
        e = bpy.data.objects.new("Tour.%02d" % i, None)
        e.location = to_blender(*p)
        tt = bpy.data.objects.new("Tour.%02d.target" % i, None)
        tt.location = to_blender(*t)
        C["Tour"].objects.link(e)
        C["Tour"].objects.link(tt)
if case.startswith("camera_bounds"):
    bpy.data.objects["Ground"]["meadow_ground"] = True
    bpy.data.objects["loose_thing"]["meadow_ground"] = True
    scene["camera_bounds_min"] = [-15.0, -2.0, -12.0]
    if case != "camera_bounds_half":
        scene["camera_bounds_max"] = [15.0, -5.0 if case == "camera_bounds_inverted" else 30.0, 12.0]
    scene["camera_clearance"] = 2.0
if case.startswith("emitter"):
    effects = bpy.data.collections.new("Effects")
    scene.collection.children.link(effects)
    for name, kind, pos in (("Chimney", "smoke", (1, 4, 1)), ("Fire", "fire", (3, 0.1, -2))):
        e = bpy.data.objects.new(name, None)
        e.location = to_blender(*pos)
        e["emitter"] = "steam" if case == "emitter_bad_kind" and name == "Chimney" else kind
        effects.objects.link(e)
    bpy.data.objects["Chimney"]["rate"] = 5 if case == "emitter_bad_rate" else 2
    bpy.data.objects["Fire"]["size"] = 0.5
    if case == "emitter_not_empty":
        box("Kettle", (0, 1, 0), (0.3, 0.3, 0.3), effects)
bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(out))
