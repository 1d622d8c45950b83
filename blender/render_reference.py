"""Cycles references of a scene from any camera, rendered the way the look is measured (#9, #26):
what the artist sees in Blender, to set the viewer's frame beside.

    blender -b assets_src/countryside.blend --python blender/render_reference.py -- \\
        --camera X,Y,Z:TX,TY,TZ --out F.png [--time day|night]
    blender -b assets_src/countryside.blend --python blender/render_reference.py -- \\
        --views assets_src/look/views.json [--only NAME[,NAME...]] [--all]

The camera is given in the viewer's Y-up metres, as the viewer's C prints it and --camera takes
it (position:target). --views renders every view of a views file (assets_src/look/views.json:
name, camera, time, reference picture relative to the file) whose picture is missing, or those
--only names, or all of them with --all; all in one Blender run.

The settings are the default reference's (author_countryside.py renders
assets_src/countryside_reference.png through render() below): Cycles, 24 samples, no denoising,
3 bounces, Filmic, a 60 degree vertical field of view, 640x360, the scene's first frame, and the
clip distance of the viewer's far plane (3 km).

Times of day (--time, a view's "time"):
- day: Blender's Nishita sky (nishita_world), the sun lamp and every lamp as the scene has them
  (the night_only lamps too: Blender's renders always light them; the viewer does not by day).
- night: the viewer's full night (N, the change over): the Sky empty's night cube faces as the
  world (their linear values, as the viewer lights with them), the sun lamp turned into the moon
  as the viewer places it (the sun's direction turned half way round about the vertical, at the
  sun's height; the Sky empty's moon_color), every lamp on, shining out of its fixture: a mesh
  with a vertex within FIXTURE metres of a point light (a street lamp's post, cap and glass, the
  barn lantern) casts no shadow, as the viewer's lamps shine out of theirs (MEADOW_LAMP_FIXTURE
  in shaders/interface.h; whole objects, of every light: lamp_fixtures). In the scene the
  street lamps' lights sit inside their opaque glass and posts, so Cycles showed almost none
  of their light.
Each render sets its time's world and key light, so day and night views mix in one run.
"""

import argparse
import json
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meadow_addon.conventions import SKY_FACES, script_args, to_blender  # noqa: E402

SIZE = (640, 360)
SAMPLES = 24
BOUNCES = 3
VERTICAL_FOV_DEGREES = 60.0
CLIP_END = 3000.0  # the viewer's far plane: the mountains, not Blender's 100 m default
FIXTURE = 0.5  # metres: what lies this near a lamp is its fixture (the viewer's MEADOW_LAMP_FIXTURE)
TIMES = ("day", "night")


def nishita_world(name):
    """The day sky: Blender's Nishita sky at the sun's elevation. The day sky's cube faces are
    rendered from it too (author_countryside.render_day_sky), so the viewer shows this sky."""
    world = bpy.data.worlds.new(name)
    world.use_nodes = True
    nt = world.node_tree
    sky = nt.nodes.new("ShaderNodeTexSky")
    sky.sky_type = "NISHITA"
    sky.sun_elevation = math.radians(38)
    sky.sun_rotation = math.radians(140)
    sky.air_density = 1.2
    sky.dust_density = 1.5
    sky.sun_disc = False
    bg = nt.nodes["Background"]
    bg.inputs["Strength"].default_value = 0.22
    nt.links.new(sky.outputs["Color"], bg.inputs["Color"])
    return world


def parse_camera(text):
    """"X,Y,Z:TX,TY,TZ" (viewer coordinates) to (position, target) tuples."""
    try:
        pos, target = text.split(":")
        p = tuple(float(v) for v in pos.split(","))
        t = tuple(float(v) for v in target.split(","))
    except ValueError:
        p = t = ()
    if len(p) != 3 or len(t) != 3 or p == t:
        raise ValueError("a camera is X,Y,Z:TX,TY,TZ (two different points), not '%s'" % text)
    return p, t


def settings(scene, world):
    """The render settings every reference shares, under `world`."""
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.samples = SAMPLES
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = BOUNCES
    scene.render.resolution_x, scene.render.resolution_y = SIZE
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Filmic"


def render(scene, path, pos, target, world=None):
    """Renders `scene` from `pos` looking at `target` (viewer coordinates) to the PNG `path`,
    under `world` (default: a new Nishita day sky). The camera is removed afterwards: it is not
    part of the scene's conventions."""
    settings(scene, world or nishita_world("SceneSky"))
    cam_data = bpy.data.cameras.new("ReferenceCam")
    cam_data.angle_y = math.radians(VERTICAL_FOV_DEGREES)
    cam_data.sensor_fit = "VERTICAL"
    cam_data.clip_end = CLIP_END
    cam = bpy.data.objects.new("ReferenceCam", cam_data)
    scene.collection.objects.link(cam)
    cam.location = to_blender(*pos)
    cam.rotation_euler = (Vector(to_blender(*target)) - Vector(to_blender(*pos))).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    scene.frame_set(scene.frame_start)
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    bpy.data.objects.remove(cam)
    bpy.data.cameras.remove(cam_data)


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def cube_to_equirect(faces, width=2048):
    """Blender's equirectangular image (rows bottom first, linear RGB) of a GL cube map whose six
    faces (+X -X +Y -Y +Z -Z, viewer coordinates, rows top first) are given as (n, n, 3) arrays.
    Blender's mapping: u = 0.5 - atan2(y, x) / 2 pi, v = 0.5 + elevation / pi (Blender axes)."""
    height = width // 2
    v, u = np.mgrid[0:height, 0:width].astype(float)
    azimuth = (0.5 - (u + 0.5) / width) * 2 * math.pi
    elevation = ((v + 0.5) / height - 0.5) * math.pi
    bx, by, bz = np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)
    x, y, z = bx, bz, -by  # to the viewer's axes
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    # GL's face choice and (sc, tc) per face; s runs along a face's columns, t down its rows.
    face = np.where((ax >= ay) & (ax >= az), np.where(x > 0, 0, 1),
                    np.where(ay >= az, np.where(y > 0, 2, 3), np.where(z > 0, 4, 5)))
    ma = np.choose(face, [ax, ax, ay, ay, az, az])
    sc = np.choose(face, [-z, z, x, x, x, -x])
    tc = np.choose(face, [-y, -y, z, -z, -y, -y])
    n = faces[0].shape[0]
    col = np.clip(((sc / ma + 1) * 0.5 * n).astype(int), 0, n - 1)
    row = np.clip(((tc / ma + 1) * 0.5 * n).astype(int), 0, n - 1)
    stack = np.stack(faces)
    return stack[face, row, col]


def night_world(name, sky):
    """The viewer's night sky: the Sky empty's night_* cube faces (sRGB PNGs, named relative to
    the .blend) as Blender's world, their linear values as the light they give."""
    faces = []
    for face in SKY_FACES:
        img = bpy.data.images.load(bpy.path.abspath("//" + sky["night_" + face]))
        w, h = img.size
        faces.append(np.array(img.pixels[:], dtype=np.float32).reshape(h, w, 4)[::-1, :, :3])
        bpy.data.images.remove(img)
    rgb = srgb_to_linear(cube_to_equirect(faces))
    height, width = rgb.shape[:2]
    img = bpy.data.images.new(name, width, height, alpha=False, float_buffer=True)
    rgba = np.concatenate([rgb, np.ones((height, width, 1))], axis=2).astype(np.float32)
    img.pixels.foreach_set(rgba.ravel())
    world = bpy.data.worlds.new(name)
    world.use_nodes = True
    nt = world.node_tree
    env = nt.nodes.new("ShaderNodeTexEnvironment")
    env.image = img
    env.interpolation = "Linear"
    nt.links.new(env.outputs["Color"], nt.nodes["Background"].inputs["Color"])
    nt.nodes["Background"].inputs["Strength"].default_value = 1.0
    return world


def set_time(scene, time, worlds):
    """The world and the key light for `time`: by day the scene's sun; by night the sun lamp
    turned into the moon as the viewer shows it (its colour the Sky empty's moon_color, its
    direction the sun's turned half way round about the vertical, at the same height)."""
    if time not in TIMES:
        raise ValueError("a time is one of %s, not '%s'" % (", ".join(TIMES), time))
    sun = next(o for o in scene.objects if o.type == "LIGHT" and o.data.type == "SUN")
    if "day" not in worlds:
        worlds["day"] = (nishita_world("SceneSky"), tuple(sun.data.color), sun.data.energy,
                         sun.rotation_euler.copy())
    if time == "night" and "night" not in worlds:
        sky = next(o for o in scene.objects if o.type == "EMPTY" and "night_px" in o)
        travel = sun.matrix_world.to_3x3() @ Vector((0, 0, -1))  # where the sunlight goes
        moon = Vector((-travel.x, -travel.y, travel.z))
        worlds["night"] = (night_world("NightSky", sky), tuple(sky["moon_color"]), 1.0,
                           moon.to_track_quat("-Z", "Y").to_euler())
    world, color, energy, rotation = worlds[time]
    sun.data.color, sun.data.energy, sun.rotation_euler = color, energy, rotation
    return world


def lamp_fixtures(scene):
    """The rendered mesh objects with a vertex within FIXTURE metres of a point light, at the
    frame the renders show: the lamps' fixtures, each with whether it casts shadows as the scene
    has it. Whole objects: Blender 3.4 has no per-light shadow linking, so a fixture that is one
    mesh with more (the street lamps' posts and caps, the lantern's chain) casts no shadow of any
    light at night, the moon's and the other lamps' too, where the viewer drops only what lies
    within 0.5 m of each lamp from that lamp's own map. Objects placed by collection instances
    are not looked into."""
    scene.frame_set(scene.frame_start)
    lights = [o.matrix_world.translation for o in scene.objects
              if o.type == "LIGHT" and o.data.type == "POINT" and not o.hide_render]
    out = []
    for o in scene.objects:
        if o.type != "MESH" or o.hide_render or not lights:
            continue
        m = o.matrix_world
        if any((m @ v.co - p).length < FIXTURE for v in o.data.vertices for p in lights):
            out.append((o, o.visible_shadow))
    return out


def set_fixtures_cast(fixtures, night):
    """At night the lamps' fixtures cast no shadow (the lamps shine out of them); by day they
    cast as the scene has them."""
    for o, cast in fixtures:
        o.visible_shadow = cast and not night


def render_views(scene, jobs, render_one=None):
    """Renders each job (name, camera, time, reference) at its time of day: by render() unless
    `render_one(scene, path, pos, target, world)` is given (the tests record what each render
    would see)."""
    render_one = render_one or render
    worlds = {}
    fixtures = lamp_fixtures(scene) if any(v.get("time", "day") == "night" for v in jobs) else []
    for v in jobs:
        time = v.get("time", "day")
        world = set_time(scene, time, worlds)
        set_fixtures_cast(fixtures, time == "night")
        pos, target = parse_camera(v["camera"])
        os.makedirs(os.path.dirname(v["reference"]), exist_ok=True)
        render_one(scene, v["reference"], pos, target, world)
        print("render_reference: %s (%s, %s) -> %s" % (v["name"], v["camera"], time, v["reference"]))


def read_views(path):
    """The views of a views file: dicts with name, camera, time and reference (a path relative
    to the file, made absolute here)."""
    with open(path) as f:
        views = json.load(f)["views"]
    folder = os.path.dirname(os.path.abspath(path))
    for v in views:
        v["reference"] = os.path.normpath(os.path.join(folder, v["reference"]))
        parse_camera(v["camera"])  # a bad camera stops the run before any render
        if v.get("time", "day") not in TIMES:
            raise ValueError("view %s: a time is one of %s" % (v["name"], ", ".join(TIMES)))
    return views


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="render_reference.py",
        description="Cycles references from viewer cameras (run as: blender -b SCENE.blend --python "
                    "blender/render_reference.py -- options).")
    parser.add_argument("--camera", help="X,Y,Z:TX,TY,TZ in viewer coordinates, as the viewer's C prints it")
    parser.add_argument("--out", help="the PNG to write for --camera")
    parser.add_argument("--time", default="day", choices=TIMES, help="time of day for --camera (default: day)")
    parser.add_argument("--views", help="a views file (assets_src/look/views.json): renders its views' references")
    parser.add_argument("--only", help="with --views: these views (names, comma separated), whether or not "
                                       "their pictures exist")
    parser.add_argument("--all", action="store_true", help="with --views: every view, even those with a picture")
    args = parser.parse_args(argv)
    if bool(args.camera) == bool(args.views):
        parser.error("give either --camera (with --out) or --views")
    if args.camera and not args.out:
        parser.error("--camera needs --out F.png")
    return args


def main():
    try:
        args = parse_args(script_args())
        if args.camera:
            jobs = [dict(name=os.path.basename(args.out), camera=args.camera, time=args.time,
                         reference=os.path.abspath(args.out))]
        else:
            jobs = read_views(args.views)
            if args.only:
                names = args.only.split(",")
                unknown = sorted(set(names) - {v["name"] for v in jobs})
                if unknown:
                    raise ValueError("no view named %s in %s" % (", ".join(unknown), args.views))
                jobs = [v for v in jobs if v["name"] in names]
            else:
                # The default view's reference is author_countryside.py's: only --only renders it.
                jobs = [v for v in jobs if "made_by" not in v and (args.all or not os.path.exists(v["reference"]))]
    except (OSError, ValueError, KeyError) as e:
        print("render_reference.py: error: %s" % e, file=sys.stderr)
        sys.stderr.flush()
        os._exit(2)
    render_views(bpy.context.scene, jobs)
    if not jobs:
        print("render_reference: every view has its picture (--all or --only renders them again)")


if __name__ == "__main__":
    main()
