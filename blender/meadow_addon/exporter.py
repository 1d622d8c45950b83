"""Exports a scene that follows Meadow's collection conventions (export_scene). Used by
blender/export.py (headless) and by the add-on.

Collections:
  Static   meshes baked and merged by the cooker (terrain, buildings, paths, props)
  Trees    a child collection Prototypes holding one collection per tree kind (its meshes at
           the origin), and empties that instance those collections (the trees)
  Rigs     (optional) animated objects: each empty is a rig, keyframed, with its meshes
           parented to it; its custom property "sway" (true) adds a balloon's bob and sway
  Balloon  (optional, older scenes) an empty named BalloonRig, animated, with the balloon's
           meshes parented to it: one rig named balloon that sways
  Lights   one sun and point (or spot) lights; a light's custom property "range" (metres)
           sets where it fades out, "night_only" (true) keeps it dark by day (street lamps)
  Tour     empties Tour.NN (waypoint positions, in order) and Tour.NN.target (look targets)
  Effects  (optional) empties whose custom property "emitter" is "smoke" or "fire": a chimney's
           smoke, a campfire's flames, sparks and smoke; "rate" and "size" (> 0, default 1)
           scale the number of particles and their size
  Sky      an empty Sky whose custom properties day_px ... night_nz name the cube faces
           (relative to the .blend) and give day_ambient, night_ambient, moon_color

A static mesh whose custom property meadow_ground is true is ground the viewer's camera stays
above; the scene's custom properties camera_bounds_min and camera_bounds_max (viewer Y-up) give
the box the camera stays in, camera_clearance how far above the ground (conventions.py).

Writes one OBJ+MTL (or GLB) per group, the textures and sky faces, and scene.json
(docs/scene-format.md). A broken convention raises ConventionError with a message that
names the object. The .blend is left as it was: the exporter changes visibility, selection and
image paths only for the time of the export.
"""

import contextlib
import filecmp
import hashlib
import json
import math
import os
import shutil
import bpy
from mathutils import Euler, Matrix, Quaternion, Vector

from .conventions import (BALLOON_RIG, CAMERA_BOUNDS_MAX, CAMERA_BOUNDS_MIN, CAMERA_CLEARANCE, COLLECTIONS, EFFECTS,
                          EMITTER, EMITTER_KINDS, EMITTER_MOST, FAR_SUFFIX, GROUND, PROTOTYPES, RIG_COLLECTIONS, RIG_SAMPLE_RATE,
                          RIG_SWAY, SCHEMA_VERSION, SKY_FACES, fail, to_viewer)

# The record of what each group was exported from (.meadow-export.json in the export folder);
# a new version here exports every group again.
EXPORT_RECORD_VERSION = 1


def meshes_of(collection, recursive=True):
    objs = [o for o in collection.objects if o.type == "MESH"]
    if recursive:
        for c in collection.children:
            if c.name != PROTOTYPES:
                objs += meshes_of(c)
    return objs


def select_only(objects):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objects:
        o.hide_set(False)
        o.select_set(True)
    if objects:
        bpy.context.view_layer.objects.active = objects[0]


def keep_if_same(paths, export):
    """Runs `export`, which writes `paths`; a file whose bytes came out as they were gets its
    old time back, so the cooker sees it unchanged without reading it (and a group whose
    objects did not change is not cooked again)."""
    before = {}
    for p in paths:
        if os.path.isfile(p):
            with open(p, "rb") as f:
                before[p] = (f.read(), os.stat(p))
    export()
    for p, (data, st) in before.items():
        if os.path.isfile(p):
            with open(p, "rb") as f:
                if f.read() == data:
                    os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))


def copy_if_changed(src, dst):
    if not (os.path.isfile(dst) and filecmp.cmp(src, dst, shallow=False)):
        shutil.copyfile(src, dst)


def _material_signature(m):
    """What of a material reaches the export: its colour, and each node's type, image and
    input values."""
    parts = [m.name, tuple(round(c, 6) for c in m.diffuse_color)]
    for attr in ("blend_method", "alpha_threshold", "use_backface_culling", "use_nodes"):
        parts.append((attr, getattr(m, attr, None)))
    if m.use_nodes and m.node_tree:
        parts.append(sorted((l.from_node.name, l.from_socket.identifier, l.to_node.name, l.to_socket.identifier)
                            for l in m.node_tree.links))
        for n in sorted(m.node_tree.nodes, key=lambda n: n.name):
            parts.append((n.name, n.bl_idname, n.image.filepath if getattr(n, "image", None) else ""))
            for i in n.inputs:
                v = getattr(i, "default_value", None)
                if v is not None:
                    try:
                        parts.append((i.identifier, tuple(round(float(x), 6) for x in v)))
                    except TypeError:
                        parts.append((i.identifier, round(float(v), 6)))
    return repr(parts).encode()


def group_fingerprint(objects, frame=None):
    """A hash of what an export of `objects` is made of: names, placements, custom properties,
    the evaluated meshes (positions, corners, UVs and the active one, smoothing, sharp edges,
    custom normals; modifiers applied) and the materials (settings, nodes, links). Derived
    normals are left out: they follow from these, and Blender's OBJ writer prints some of them
    one digit differently from run to run, which must not count as a change. `frame`: None for
    placements in the world; else the inverse of the parent's (the balloon's rig's) world
    matrix, and each object's placement is taken relative to its parent."""
    import numpy as np

    h = hashlib.sha1()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for o in sorted(objects, key=lambda o: o.name):
        h.update(o.name.encode() + b"/" + o.data.name.encode())
        if frame is None:
            placement = o.matrix_world
        elif o.parent is not None and not o.constraints:
            # Relative to its parent (the rig): what the export at the rig's origin places, and
            # the same whatever frame the rig is at.
            placement = o.matrix_parent_inverse @ o.matrix_basis
        else:
            placement = frame @ o.matrix_world
        h.update(np.array(placement, dtype=np.float64).round(6).tobytes())
        # Custom properties travel in a GLB's extras.
        h.update(repr(sorted((k, repr(o[k])) for k in o.keys() if not k.startswith("_"))).encode())
        evaluated = o.evaluated_get(depsgraph)
        me = evaluated.to_mesh()
        try:
            for items, attr, width, kind in ((me.vertices, "co", 3, np.float32), (me.loops, "vertex_index", 1, np.int32),
                                             (me.polygons, "loop_total", 1, np.int32), (me.polygons, "use_smooth", 1, bool),
                                             (me.polygons, "material_index", 1, np.int32)):
                a = np.empty(len(items) * width, dtype=kind)
                items.foreach_get(attr, a)
                h.update(a.tobytes())
            for uv in me.uv_layers:
                a = np.empty(len(me.loops) * 2, dtype=np.float32)
                uv.data.foreach_get("uv", a)
                h.update(uv.name.encode() + a.tobytes())
            a = np.empty(len(me.edges), dtype=bool)
            me.edges.foreach_get("use_edge_sharp", a)
            h.update(a.tobytes())
            # Smoothing settings by name where this Blender has them (4.1 replaced auto smooth).
            h.update(repr((getattr(me, "use_auto_smooth", None), round(getattr(me, "auto_smooth_angle", 0.0), 6),
                           me.has_custom_normals, me.uv_layers.active_index)).encode())
            if me.has_custom_normals:  # the normals are the artist's here, not derived
                if hasattr(me, "calc_normals_split"):
                    me.calc_normals_split()
                a = np.empty(len(me.loops) * 3, dtype=np.float32)
                me.loops.foreach_get("normal", a)
                h.update(a.round(3).tobytes())
        finally:
            evaluated.to_mesh_clear()
        for slot in o.material_slots:
            h.update(_material_signature(slot.material) if slot.material else b"-")
    return h.hexdigest()


def export_group(objects, path, fmt, fingerprints, frame=None, staging=None):
    """Exports one group, unless its objects are as they were at the last export into this
    folder (`fingerprints`, kept in .meadow-export.json) and its files are still there.
    `frame`: see group_fingerprint. `staging`: a context manager the export itself runs in (the
    balloon's rig moved to the origin), entered only when the group is exported."""
    written = [path, os.path.splitext(path)[0] + ".mtl"] if fmt == "obj" else [path]
    key = os.path.basename(path)
    fingerprint = group_fingerprint(objects, frame)
    if fingerprints.get(key) == fingerprint and all(os.path.isfile(p) for p in written):
        return False
    with staging if staging is not None else contextlib.nullcontext():
        select_only(objects)
        keep_if_same(written, lambda: _export_group(path, fmt))
    fingerprints[key] = fingerprint
    return True


def _export_group(path, fmt):
    if fmt == "obj":
        bpy.ops.wm.obj_export(filepath=path, export_selected_objects=True, export_triangulated_mesh=True,
                              forward_axis="NEGATIVE_Z", up_axis="Y", export_materials=True, path_mode="RELATIVE",
                              export_uv=True, export_normals=True, apply_modifiers=True, export_colors=False,
                              export_animation=False)
    else:
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=True, export_yup=True,
                                  export_extras=True, export_apply=True, export_animations=False,
                                  export_lights=False, export_cameras=False)


def copy_textures(objects, out_dir, restore, warnings):
    """Copies every image the objects' materials use into out/textures, and points them there
    for the exporters (`restore` maps each image to its own path, to put back). A material with
    no image is reported in `warnings` (once)."""
    tex_dir = os.path.join(out_dir, "textures")
    os.makedirs(tex_dir, exist_ok=True)
    for o in objects:
        for slot in o.material_slots:
            m = slot.material
            images = [n for n in m.node_tree.nodes if n.type == "TEX_IMAGE" and n.image] if m and m.use_nodes else []
            if m and not images:
                w = "material '%s' (object '%s') has no image texture: it shows its flat colour" % (m.name, o.name)
                if not any(x.startswith("material '%s' " % m.name) for x in warnings):
                    warnings.append(w)
            if not m or not m.use_nodes:
                continue
            for n in m.node_tree.nodes:
                if n.type == "TEX_IMAGE" and n.image:
                    src = bpy.path.abspath(n.image.filepath, library=n.image.library)
                    if not os.path.isfile(src):
                        fail("material '%s' of object '%s': texture file %s does not exist" % (m.name, o.name, src))
                    dst = os.path.join(tex_dir, os.path.basename(src))
                    if os.path.abspath(src) != os.path.abspath(dst):
                        copy_if_changed(src, dst)
                    # An image several materials share: its original path is the first one seen.
                    restore.setdefault(n.image, n.image.filepath)
                    if n.image.filepath != dst:
                        n.image.filepath = dst


TRANSFORM_PATHS = ("location", "rotation_euler", "rotation_quaternion", "scale")


def rig_moves_by_own_keys(scene, rig):
    """Whether the rig is moved by its own keyframes alone, so that its F-curves give its world
    matrix directly: an action, and no parent, constraints, drivers, NLA strips, delta
    transforms, muted groups, time remapping or frame-change handlers (any of which Blender
    applies on top), and Euler or quaternion rotation."""
    ad = rig.animation_data
    action = ad.action if ad else None
    return (action is not None and rig.parent is None and not rig.constraints and not ad.drivers
            and not ad.nla_tracks and rig.rotation_mode in ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "QUATERNION")
            and all(fc.data_path in TRANSFORM_PATHS and not (fc.group and fc.group.mute) for fc in action.fcurves)
            and tuple(rig.delta_location) == (0, 0, 0) and tuple(rig.delta_rotation_euler) == (0, 0, 0)
            and tuple(rig.delta_rotation_quaternion) == (1, 0, 0, 0) and tuple(rig.delta_scale) == (1, 1, 1)
            and scene.render.frame_map_old == scene.render.frame_map_new
            and not bpy.app.handlers.frame_change_pre and not bpy.app.handlers.frame_change_post)


def rig_flight(scene, rig, frames):
    """The rig's world matrix at each of `frames`. A rig moved by its own keyframes alone (the
    convention's rig, see rig_moves_by_own_keys) is evaluated from its F-curves, as Blender's
    animation system evaluates them; anything else is sampled by setting the scene's frame,
    which evaluates the whole scene each time (0.76 s for the default scene's 576 samples, with
    1,928 trees), and the frame the file was on is set again afterwards."""
    if not rig_moves_by_own_keys(scene, rig):
        current = (scene.frame_current, scene.frame_subframe)
        out = []
        for f in frames:
            scene.frame_set(int(math.floor(f)), subframe=f - math.floor(f))
            out.append(rig.matrix_world.copy())
        scene.frame_set(current[0], subframe=current[1])
        return out
    # Blender skips a muted F-curve, and one with neither keys nor modifiers: the property keeps
    # its own value there.
    curves = {(fc.data_path, fc.array_index): fc for fc in rig.animation_data.action.fcurves
              if not fc.mute and (len(fc.keyframe_points) or len(fc.modifiers))}
    base = {path: list(getattr(rig, path)) for path in TRANSFORM_PATHS}

    def value(path, i, f):
        fc = curves.get((path, i))
        return fc.evaluate(f) if fc else base[path][i]
    out = []
    for f in frames:
        loc = Vector([value("location", i, f) for i in range(3)])
        scale = Vector([value("scale", i, f) for i in range(3)])
        if rig.rotation_mode == "QUATERNION":
            rot = Quaternion([value("rotation_quaternion", i, f) for i in range(4)]).normalized()
        else:
            rot = Euler([value("rotation_euler", i, f) for i in range(3)], rig.rotation_mode)
        out.append(Matrix.LocRotScale(loc, rot, scale))
    return out


def r3(v):
    return [round(float(x), 5) for x in v]


# Blender Z-up to viewer Y-up: a rotation's frame turned by -90 degrees about X.
_Z_UP_TO_Y_UP = Matrix.Rotation(-math.pi / 2, 4, "X").to_quaternion()
_Y_UP_TO_Z_UP = _Z_UP_TO_Y_UP.inverted()


def viewer_rotation(q):
    """Blender rotation `q` as the viewer's quaternion [x, y, z, w], rounded as r3 does."""
    vq = _Z_UP_TO_Y_UP @ q @ _Y_UP_TO_Z_UP
    return r3([vq.x, vq.y, vq.z, vq.w])


def scene_vec3(scene, key):
    """A scene custom property of three numbers, as a list of floats; a broken one stops the export."""
    try:
        v = [float(x) for x in scene[key]]
    except (TypeError, ValueError):
        v = None
    if v is None or len(v) != 3 or not all(math.isfinite(x) for x in v):
        fail("scene property '%s' must be three numbers (viewer x, y, z in metres), not %r" % (key, scene[key]))
    return v


def camera_limits(scene):
    """scene.json's camera bounds and clearance from the scene's custom properties (#13)."""
    out = {}
    has_min, has_max = CAMERA_BOUNDS_MIN in scene, CAMERA_BOUNDS_MAX in scene
    if has_min != has_max:
        fail("scene property '%s' is set but '%s' is not: the camera's box needs both" %
             ((CAMERA_BOUNDS_MIN, CAMERA_BOUNDS_MAX) if has_min else (CAMERA_BOUNDS_MAX, CAMERA_BOUNDS_MIN)))
    if has_min:
        lo, hi = scene_vec3(scene, CAMERA_BOUNDS_MIN), scene_vec3(scene, CAMERA_BOUNDS_MAX)
        for axis, a, b in zip("xyz", lo, hi):
            if a > b:
                fail("scene property %s's %s (%g) is above %s's (%g)" % (CAMERA_BOUNDS_MIN, axis, a, CAMERA_BOUNDS_MAX, b))
        out["bounds"] = {"min": r3(lo), "max": r3(hi)}
    if CAMERA_CLEARANCE in scene:
        try:
            c = float(scene[CAMERA_CLEARANCE])
        except (TypeError, ValueError):
            c = float("nan")
        if not (c >= 0 and math.isfinite(c)):
            fail("scene property '%s' must be a number of metres, 0 or more, not %r" % (CAMERA_CLEARANCE, scene[CAMERA_CLEARANCE]))
        out["clearance"] = round(c, 5)
    return out


def rendered_prototypes():
    """The tree prototypes that Blender's render shows where they are modelled, at the origin: those
    with a mesh that no render setting or view-layer exclusion keeps out (the Trees and Prototypes
    collections', the prototype's own, the object's). The viewer draws a prototype only through the
    trees that instance it, so a rendered one is a tree in Blender's images that the viewer does not
    show (the default scene once had three stacked behind its house)."""
    trees = find_layer(bpy.context.view_layer.layer_collection, "Trees")
    protos = find_layer(trees, PROTOTYPES) if trees else None
    if protos is None or any(lc.exclude or lc.collection.hide_render for lc in (trees, protos)):
        return []

    def renders(lc):
        if lc.exclude or lc.collection.hide_render:
            return False
        return (any(o.type == "MESH" and not o.hide_render for o in lc.collection.objects)
                or any(renders(c) for c in lc.children))
    return sorted(lc.collection.name for lc in protos.children if renders(lc))


def find_layer(layer_coll, name):
    """The view layer's entry for the collection `name` under `layer_coll`, or None."""
    for c in layer_coll.children:
        if c.collection.name == name:
            return c
        found = find_layer(c, name)
        if found:
            return found
    return None


class _Run:
    """What one export's parts share: where it goes and in which format, the scene.json being
    built, the groups' fingerprints, the images to point back (`restore`), the warnings and the
    summary lines."""

    def __init__(self, out, fmt, restore, summary):
        self.out, self.fmt, self.restore, self.summary = out, fmt, restore, summary
        self.ext = ".obj" if fmt == "obj" else ".glb"
        self.scene = bpy.context.scene
        self.record = os.path.join(out, ".meadow-export.json")
        self.fingerprints = {}
        self.warnings = []
        self.doc = {"format": "meadow-scene", "version": SCHEMA_VERSION, "name": os.path.basename(out.rstrip("/")),
                    "generator": "blender/export.py (Blender %s)" % bpy.app.version_string, "groups": {}}

    def source(self, group):
        """The file a group is exported to, by name ('static.obj') and by path."""
        return group + self.ext, os.path.join(self.out, group + self.ext)

    def unchanged(self, exported, what="not exported again"):
        return "" if exported else " (%s)" % what


def _read_record(run):
    """The fingerprints of the last export into this folder in this format, if any."""
    try:
        with open(run.record) as f:
            saved = json.load(f)
        if saved.get("version") == EXPORT_RECORD_VERSION and saved.get("format") == run.fmt:
            run.fingerprints = saved.get("groups", {})
    except (OSError, ValueError):
        pass


def _check_collections(run):
    """Every convention's collection is there; objects in none of them are reported."""
    for name in COLLECTIONS:
        if name not in bpy.data.collections:
            fail("the scene has no collection '%s' (expected: %s)" % (name, ", ".join(COLLECTIONS)))
    inside = set()
    for name in COLLECTIONS + (EFFECTS,) + RIG_COLLECTIONS:
        if name in bpy.data.collections:
            inside.update(o.name for o in bpy.data.collections[name].all_objects)
    for o in sorted(run.scene.objects, key=lambda o: o.name):
        # Cameras are never exported (the tour and the camera settings are), so they may be anywhere.
        if o.name not in inside and o.type != "CAMERA":
            run.warnings.append("object '%s' is in none of the collections %s: it is not exported"
                                % (o.name, ", ".join(COLLECTIONS)))


def _include(layer_coll):
    """Makes a collection and all below it visible and selectable for the exporters."""
    layer_coll.exclude = False
    layer_coll.hide_viewport = False
    for c in layer_coll.children:
        _include(c)


def _export_static(run):
    static = meshes_of(bpy.data.collections["Static"])
    if not static:
        fail("collection 'Static' has no meshes")
    copy_textures(static, run.out, run.restore, run.warnings)
    name, path = run.source("static")
    exported = export_group(static, path, run.fmt, run.fingerprints)
    group = run.doc["groups"]["static"] = {"sources": [name]}
    # The ground the viewer's camera stays above: static meshes marked meadow_ground.
    ground = sorted(o.name for o in static if o.get(GROUND))
    if ground:
        group["ground"] = ground
    static_names = {o.name for o in static}
    for o in sorted(run.scene.objects, key=lambda o: o.name):
        if o.get(GROUND) and o.name not in static_names:
            run.warnings.append("object '%s' has %s but is not a mesh in 'Static': it is not ground" % (o.name, GROUND))
    run.summary.append("Static: %d objects%s" % (len(static), run.unchanged(exported)))


def _prototype(run, name, collection):
    """One tree prototype's meshes and its entry in scene.json; its near form is checked for
    being at the origin."""
    objs = [o for o in collection.all_objects if o.type == "MESH"]
    if not objs:
        fail("tree prototype '%s' has no meshes" % name)
    # Meshes named '<anything>_far' are the prototype's far form (a crossed pair or an
    # impostor card): the cooker makes them its coarsest LOD.
    near = sorted(o.name for o in objs if not o.name.endswith(FAR_SUFFIX))
    far = sorted(o.name for o in objs if o.name.endswith(FAR_SUFFIX))
    if not near:
        fail("tree prototype '%s' has only far forms (%s): it needs the tree itself" % (name, ", ".join(far)))
    desc = {"name": name, "source": run.source("trees")[0], "objects": near}
    if far:
        desc["far"] = far
    # A prototype's foot belongs at the origin: each tree stands where its empty is. (Judged
    # by the tree itself: a far form is centred by construction and would hide an offset.)
    corners = [o.matrix_world @ Vector(c) for o in objs if o.name in near for c in o.bound_box]
    cx = (min(v.x for v in corners) + max(v.x for v in corners)) / 2
    cy = (min(v.y for v in corners) + max(v.y for v in corners)) / 2
    if math.hypot(cx, cy) > 0.5:
        run.warnings.append("tree prototype '%s' is centred %.1f m from the origin: its trees stand that far from "
                            "their empties (move its meshes to the origin)" % (name, math.hypot(cx, cy)))
    return objs, desc


def _rendered_warning(rendered):
    n = len(rendered)
    return ("tree prototype%s %s render%s in Blender where %s modelled, at the origin, but the viewer shows "
            "prototypes only through their trees: disable the collection '%s' in renders (the outliner's "
            "camera icon) or exclude it from the view layer"
            % ("s" if n > 1 else "", ", ".join("'%s'" % r for r in rendered), "" if n > 1 else "s",
               "they are" if n > 1 else "it is", PROTOTYPES))


def _tree_instances(trees, protos):
    """The trees: empties in 'Trees' instancing a prototype, as scene.json's instances."""
    instances = []
    for o in sorted(trees.objects, key=lambda o: o.name):
        if o.type == "MESH":
            fail("object '%s' in 'Trees' is a mesh: tree meshes belong in a prototype collection under '%s', "
                 "trees are empties instancing them" % (o.name, PROTOTYPES))
        if o.instance_type != "COLLECTION" or o.instance_collection is None:
            fail("tree '%s' instances no collection" % o.name)
        proto = o.instance_collection.name
        if proto not in protos:
            fail("tree '%s' instances collection '%s', which is not a prototype under '%s'" % (o.name, proto, PROTOTYPES))
        loc, rot, scale = o.matrix_world.decompose()
        inst = {"prototype": proto, "position": r3(to_viewer(loc)), "rotation": viewer_rotation(rot),
                "scale": r3([scale.x, scale.z, scale.y])}
        if "wind_phase" in o:
            inst["wind_phase"] = float(o["wind_phase"])
        instances.append(inst)
    return instances


def _export_trees(run, rendered):
    """`rendered`: the prototypes Blender renders at the origin (rendered_prototypes)."""
    trees = bpy.data.collections["Trees"]
    if PROTOTYPES not in [c.name for c in trees.children]:
        fail("collection 'Trees' has no child collection '%s'" % PROTOTYPES)
    protos = {c.name: c for c in bpy.data.collections[PROTOTYPES].children}
    proto_objs, proto_desc = [], []
    for name, c in sorted(protos.items()):
        objs, desc = _prototype(run, name, c)
        proto_objs += objs
        proto_desc.append(desc)
    if rendered:
        run.warnings.append(_rendered_warning(rendered))
    instances = _tree_instances(trees, protos)
    exported = True
    if protos:
        copy_textures(proto_objs, run.out, run.restore, run.warnings)
        # Prototypes are exported in their own space: at the origin, unrotated.
        exported = export_group(proto_objs, run.source("trees")[1], run.fmt, run.fingerprints)
        run.doc["groups"]["trees"] = {"prototypes": proto_desc, "instances": instances}
    run.summary.append("Trees: %d prototypes, %d instances%s" % (
        len(protos), len(instances), run.unchanged(exported, "prototypes unchanged: not exported again")))


@contextlib.contextmanager
def _rig_at_origin(rig):
    """The balloon's rig at the origin, without its animation, for the time of its export."""
    anim = rig.animation_data.action if rig.animation_data else None
    saved = rig.matrix_basis.copy()
    try:
        if anim:
            rig.animation_data.action = None
        rig.matrix_world = Matrix.Identity(4)
        bpy.context.view_layer.update()
        yield
    finally:  # the rig keeps its animation and place whatever happened
        if anim:
            rig.animation_data.action = anim
        rig.matrix_basis = saved
        bpy.context.view_layer.update()


def _balloon_path(scene, rig, rate):
    """The rig's flight sampled `rate` times a second over the scene's frame range."""
    step = scene.render.fps / scene.render.fps_base / rate
    frames = []
    f = float(scene.frame_start)
    while f < scene.frame_end - 1e-6:
        frames.append(f)
        f += step
    samples = []
    for m in rig_flight(scene, rig, frames):
        loc, rot, _ = m.decompose()
        samples.append({"position": r3(to_viewer(loc)), "rotation": viewer_rotation(rot)})
    return samples


def _export_balloon(run):
    """An older scene's Balloon collection: scene.json's balloon group, as it always was."""
    balloon = bpy.data.collections.get("Balloon")
    if balloon is None:
        return
    balloon_meshes = meshes_of(balloon)
    if not balloon_meshes:
        return
    rig = bpy.data.objects.get(BALLOON_RIG)
    if rig is None or rig.name not in balloon.objects:
        fail("collection 'Balloon' has meshes but no empty named '%s' to animate them" % BALLOON_RIG)
    for o in balloon_meshes:
        if o.parent != rig:
            fail("balloon mesh '%s' is not parented to '%s'" % (o.name, BALLOON_RIG))
    rate = RIG_SAMPLE_RATE
    samples = _balloon_path(run.scene, rig, rate)
    # The meshes in the rig's own space: judged relative to the rig, and exported with the
    # rig moved to the origin (two evaluations of the whole scene, so only when they changed).
    copy_textures(balloon_meshes, run.out, run.restore, run.warnings)
    name, path = run.source("balloon")
    exported = export_group(balloon_meshes, path, run.fmt, run.fingerprints,
                            frame=rig.matrix_world.inverted_safe(), staging=_rig_at_origin(rig))
    run.doc["groups"]["balloon"] = {"sources": [name], "path": {"sample_rate": rate, "loop": True, "samples": samples}}
    run.summary.append("Balloon: %d meshes, %d path samples%s" % (len(balloon_meshes), len(samples),
                                                                  run.unchanged(exported)))


def rig_name(o):
    """A rig's name in scene.json: its empty's, less a trailing 'Rig', lower case, with '_' for
    anything but letters and digits ('BalloonRig' is 'balloon', 'BoatRig.001' 'boat_001')."""
    base, _, number = o.name.partition(".")
    if base.endswith("Rig") and len(base) > 3:
        base = base[:-3]
    name = "".join(c if c.isalnum() else "_" for c in (base + ("_" + number if number else "")).lower())
    return name


def _rigs_of(collection):
    """The Rigs collection's rigs: (name, empty, meshes) by name; each mesh must hang from an
    empty of the collection."""
    objects = sorted(collection.all_objects, key=lambda o: o.name)
    rigs = {o.name: [] for o in objects if o.type == "EMPTY"}
    for o in objects:
        if o.type == "MESH":
            if o.parent is None or o.parent.name not in rigs:
                fail("mesh '%s' in 'Rigs' is not parented to an empty of 'Rigs' (its rig)" % o.name)
            rigs[o.parent.name].append(o)
        elif o.type != "EMPTY":
            fail("object '%s' in 'Rigs' is neither an empty (a rig) nor a mesh parented to one" % o.name)
    out, names = [], {"balloon"} if "Balloon" in bpy.data.collections else set()
    for empty_name, meshes in rigs.items():
        if not meshes:
            continue  # an empty with nothing to move: a helper, not a rig
        empty = bpy.data.objects[empty_name]
        name = rig_name(empty)
        if name in names:
            fail("rig '%s' is named '%s' in scene.json, as another rig is: rename one" % (empty_name, name))
        names.add(name)
        out.append((name, empty, meshes))
    return out


def _export_rigs(run):
    """The Rigs collection: scene.json's rigs, each its meshes in its own space (exported with
    the rig at the origin, judged relative to it) and its path sampled like the balloon's."""
    collection = bpy.data.collections.get("Rigs")
    if collection is None:
        return
    entries = []
    for name, rig, meshes in _rigs_of(collection):
        samples = _balloon_path(run.scene, rig, RIG_SAMPLE_RATE)
        copy_textures(meshes, run.out, run.restore, run.warnings)
        source, path = run.source("rig_" + name)
        exported = export_group(meshes, path, run.fmt, run.fingerprints,
                                frame=rig.matrix_world.inverted_safe(), staging=_rig_at_origin(rig))
        entries.append({"name": name, "sources": [source], "sway": bool(rig.get(RIG_SWAY, False)),
                        "path": {"sample_rate": RIG_SAMPLE_RATE, "loop": True, "samples": samples}})
        run.summary.append("Rig %s: %d meshes, %d path samples%s" % (name, len(meshes), len(samples),
                                                                   run.unchanged(exported)))
    if entries:
        run.doc["groups"]["rigs"] = entries


def _light(o):
    """One light of 'Lights' as scene.json's entry."""
    if o.type != "LIGHT":
        fail("object '%s' in 'Lights' is not a light" % o.name)
    l = o.data
    d = to_viewer(o.matrix_world.to_quaternion() @ Vector((0, 0, -1)))
    entry = {"name": o.name, "color": r3(l.color)}
    if l.type == "SUN":
        entry.update(type="sun", intensity=round(l.energy, 4), direction=r3(d))
    elif l.type == "POINT":
        rng = float(o.get("range", l.cutoff_distance if l.use_custom_distance else 10.0))
        # Blender's point power (W) to intensity: irradiance at 1 m, P / (4 pi).
        entry.update(type="point", intensity=round(l.energy / (4 * math.pi), 4),
                     position=r3(to_viewer(o.matrix_world.translation)), range=round(rng, 3))
    elif l.type == "SPOT":
        rng = float(o.get("range", 10.0))
        entry.update(type="spot", intensity=round(l.energy / (4 * math.pi), 4),
                     position=r3(to_viewer(o.matrix_world.translation)), direction=r3(d), range=round(rng, 3),
                     outer_cone=round(math.degrees(l.spot_size / 2), 3),
                     inner_cone=round(math.degrees(l.spot_size / 2 * (1 - l.spot_blend)), 3))
    else:
        fail("light '%s' is of type %s; Meadow supports sun, point and spot lights" % (o.name, l.type))
    if "night_only" in o:
        if l.type == "SUN":
            fail("light '%s': a sun cannot be night only (custom property 'night_only')" % o.name)
        if o["night_only"]:
            entry["night_only"] = True
    return entry


def _export_lights(run):
    lights = [_light(o) for o in sorted(bpy.data.collections["Lights"].all_objects, key=lambda o: o.name)]
    suns = [l for l in lights if l["type"] == "sun"]
    if len(suns) != 1:
        fail("collection 'Lights' must hold exactly one sun, it holds %d" % len(suns))
    run.doc["lights"] = lights
    run.summary.append("Lights: %d" % len(lights))


def _emitter(o):
    """One emitter of 'Effects' as scene.json's entry."""
    if o.type != "EMPTY":
        fail("object '%s' in '%s' is not an empty (an emitter is an empty with the custom property '%s')"
             % (o.name, EFFECTS, EMITTER))
    kind = o.get(EMITTER)
    if kind not in EMITTER_KINDS:
        fail("emitter '%s': custom property '%s' is %r; expected one of %s"
             % (o.name, EMITTER, kind, ", ".join(EMITTER_KINDS)))
    entry = {"name": o.name, "kind": kind, "position": r3(to_viewer(o.matrix_world.translation))}
    for key in ("rate", "size"):
        if key in o:
            value = o[key]
            most = EMITTER_MOST[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.01 <= value <= most:
                fail("emitter '%s': custom property '%s' is %r; expected a number from 0.01 to %g" % (o.name, key, value, most))
            entry[key] = round(float(value), 4)
    return entry


def _export_emitters(run):
    """Smoke and fire, when the scene has an 'Effects' collection."""
    if EFFECTS not in bpy.data.collections:
        return
    emitters = [_emitter(o) for o in sorted(bpy.data.collections[EFFECTS].all_objects, key=lambda o: o.name)]
    if emitters:
        run.doc["emitters"] = emitters
        run.summary.append("Emitters: %d" % len(emitters))


def _export_tour(run):
    """The tour's waypoints, in order; returns them (the first is where the camera starts)."""
    tour = bpy.data.collections["Tour"]
    waypoints = sorted((o for o in tour.objects if not o.name.endswith(".target")), key=lambda o: o.name)
    if not waypoints:
        fail("collection 'Tour' has no waypoints (empties named Tour.00, Tour.01, ...)")
    wps = []
    for o in waypoints:
        t = bpy.data.objects.get(o.name + ".target")
        if t is None or t.name not in tour.objects:
            fail("tour waypoint '%s' has no look target '%s.target'" % (o.name, o.name))
        wps.append({"position": r3(to_viewer(o.matrix_world.translation)),
                    "target": r3(to_viewer(t.matrix_world.translation))})
    if len(wps) < 2:
        fail("the tour needs at least two waypoints; '%s' is alone" % waypoints[0].name)
    run.doc["tour"] = {"speed": float(run.scene.get("tour_speed", 3.5)), "waypoints": wps}
    run.summary.append("Tour: %d waypoints" % len(wps))
    return wps


def _sky_face_source(sky, key):
    """The file a face property names, relative to the .blend."""
    src = bpy.path.abspath("//" + sky[key])
    if not os.path.isfile(src):
        fail("sky '%s': face %s file %s does not exist" % (sky.name, key, src))
    return src


def _export_sky(run):
    sky = bpy.data.objects.get("Sky")
    if sky is None or sky.name not in bpy.data.collections["Sky"].objects:
        return
    sky_doc = {}
    os.makedirs(os.path.join(run.out, "sky"), exist_ok=True)
    for which in ("day", "night"):
        if ("%s_px" % which) not in sky:
            continue
        faces = {}
        for f in SKY_FACES:
            key = "%s_%s" % (which, f)
            if key not in sky:
                fail("sky '%s' names %s faces but not '%s'" % (sky.name, which, key))
            src = _sky_face_source(sky, key)
            copy_if_changed(src, os.path.join(run.out, "sky", os.path.basename(src)))
            faces[f] = "sky/" + os.path.basename(src)
        sky_doc[which] = faces
    for k in ("day_ambient", "night_ambient", "moon_color"):
        if k in sky:
            sky_doc[k] = r3(sky[k])
    run.doc["sky"] = sky_doc


def _scene_settings(run, first, limits):
    """Fog, rain, wind, haze and the camera, from the scene's custom properties; `first`: the
    tour's first waypoint, where the camera starts."""
    scene, doc = run.scene, run.doc
    doc["fog"] = {"enabled": False, "density": float(scene.get("fog_density", 0.015)),
                  "density_step": float(scene.get("fog_density_step", 0.0025)),
                  "color": r3(scene.get("fog_color", [0.68, 0.72, 0.76]))}
    doc["rain"] = {"enabled": False, "drops": int(scene.get("rain_drops", 6000)), "speed": 14, "radius": 35}
    doc["wind"] = {"strength": float(scene.get("wind_strength", 1.0))}
    if float(scene.get("haze_distance", 0.0)) > 0:
        doc["haze"] = {"distance": float(scene["haze_distance"])}
    # The far plane reaches the scene's horizon: 'camera_far' (metres) on a large world.
    doc["camera"] = {"position": first["position"], "target": first["target"], "fov_y": 60, "near": 0.1,
                     "far": float(scene.get("camera_far", 3000.0)), "speed": 6}
    doc["camera"].update(limits)


def _write(run):
    """The record of the groups' fingerprints, then scene.json."""
    run.summary.extend("warning: " + w for w in run.warnings)
    with open(run.record, "w") as f:
        json.dump({"version": EXPORT_RECORD_VERSION, "format": run.fmt, "groups": run.fingerprints}, f, indent=1)
    path = os.path.join(run.out, "scene.json")
    with open(path, "w") as f:
        # One string, then one write: json.dump would write its 76,000 pieces one by one (a
        # tenth of a second of every export of the default scene's 1,928 trees).
        f.write(json.dumps(run.doc, indent=1, sort_keys=False) + "\n")
    run.summary.append("wrote %s" % path)


def _export(out, fmt, restore, summary):
    os.makedirs(out, exist_ok=True)
    run = _Run(out, fmt, restore, summary)
    _read_record(run)
    _check_collections(run)
    limits = camera_limits(run.scene)  # checked before anything is written
    # Which prototypes Blender renders at the origin, asked before _include() makes every
    # collection visible for the exporters.
    rendered = rendered_prototypes()
    _include(bpy.context.view_layer.layer_collection)
    _export_static(run)
    _export_trees(run, rendered)
    _export_balloon(run)
    _export_rigs(run)
    _export_lights(run)
    _export_emitters(run)
    first = _export_tour(run)[0]
    _export_sky(run)
    _scene_settings(run, first, limits)
    _write(run)


def _visibility_state():
    """What the export changes in the open file: collection visibility, object selection and
    visibility, the active object."""
    layers = []

    def walk(lc):
        layers.append((lc, lc.exclude, lc.hide_viewport))
        for c in lc.children:
            walk(c)
    walk(bpy.context.view_layer.layer_collection)
    objects = [(o, o.select_get(), o.hide_get()) for o in bpy.context.view_layer.objects]
    scene = bpy.context.scene
    return layers, objects, bpy.context.view_layer.objects.active, (scene.frame_current, scene.frame_subframe)


def _restore_visibility(state):
    layers, objects, active, (frame, subframe) = state
    scene = bpy.context.scene
    if (scene.frame_current, scene.frame_subframe) != (frame, subframe):
        scene.frame_set(frame, subframe=subframe)
    for lc, exclude, hide in layers:
        lc.exclude = exclude
        lc.hide_viewport = hide
    # Only what changed: each set tags the scene for re-evaluation, and a world has thousands
    # of trees.
    for o, selected, hidden in objects:
        try:
            if o.hide_get() != hidden:
                o.hide_set(hidden)
            if o.select_get() != selected:
                o.select_set(selected)
        except RuntimeError:
            pass  # an object no longer in the view layer
    bpy.context.view_layer.objects.active = active


def export_scene(out, fmt="obj"):
    """Exports the open scene into `out` (OBJ or GLB per group, textures, sky, scene.json).
    Returns lines that summarise each group. Raises ConventionError when a convention is broken;
    the file's visibility, selection and image paths are restored either way."""
    if fmt not in ("obj", "glb"):
        fail("the format must be obj or glb, not '%s'" % fmt)
    out = os.path.abspath(out)
    state = _visibility_state()
    restore, summary = {}, []
    try:
        _export(out, fmt, restore, summary)
    finally:
        for image, path in restore.items():
            if image.filepath != path:
                image.filepath = path
        _restore_visibility(state)
    return summary

