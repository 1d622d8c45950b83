"""Builds the default countryside scene from nothing: blender -b --factory-startup --python
blender/author_countryside.py -- [--out assets_src/countryside.blend] [--no-render]

Deterministic (fixed seeds). Authored in the viewer's Y-up metres and converted to Blender's
Z-up as objects are made. Textures are made with numpy (blender/textures.py); the day sky is
Blender's Nishita sky rendered to six cube faces with Cycles, the night sky a numpy gradient
with stars and a moon. --no-render skips the sky and reference renders (the tests use it).

The textures and sky faces are written once, where the export keeps them: into textures/ and
sky/ of the folder named as the .blend (assets_src/countryside/ for assets_src/countryside.blend),
and the .blend names them relative to itself. Beside it: <name>_reference.png, Cycles' picture
from the tour's first waypoint.
"""

import argparse
import math
import os
import random
import sys

import bpy
import numpy as np
from mathutils import Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_reference  # noqa: E402
import textures  # noqa: E402
from meadow_addon.conventions import BALLOON_RIG, PROTOTYPES, SKY_FACES, script_args, to_blender  # noqa: E402

# The original program's tour (report, "Scene tour"): position, look target.
TOUR = [
    ((27.0, 8.0, -3.5), (0.0, 2.0, 0.0)), ((20.0, 7.0, 5.0), (-2.0, 2.0, 0.0)),
    ((15.0, 6.0, 10.0), (-3.0, 2.0, -2.0)), ((5.0, 5.5, 8.0), (-8.0, 2.0, -2.0)),
    ((-5.0, 5.5, 5.0), (-10.0, 2.0, -3.0)), ((-10.0, 6.0, 0.0), (-5.0, 2.0, 0.0)),
    ((-5.0, 6.5, -10.0), (0.0, 2.0, 0.0)), ((5.0, 7.0, -8.0), (0.0, 1.0, 2.0)),
    ((15.0, 7.5, -5.0), (0.0, 2.0, 0.0)), ((27.0, 8.0, -3.5), (0.0, 2.0, 0.0)),
]

# Laid out around the tour: the camera flies past, never through, the buildings.
HOUSE = (8.0, 0.5)      # centre on the ground (x, z); 8 x 6 m, door facing east
BARN = (-16.0, -12.0)    # 10 x 8 m, doors open to +x
LAKE = (-2.0, 17.0, 8.0)  # centre x, z and radius
CAMPFIRE = (-17.0, 2.0)  # at the edge of the forest
LAMPS = [(13.5, -2.1), (13.5, 3.1)]
PATHS = [
    [(26.0, 0.5), (18.0, 0.5), (12.6, 0.5)],                        # from the east to the door
    [(12.4, 0.5), (5.0, 5.0), (-4.0, 4.0), (-11.0, 4.0), (-17.0, 2.0)],  # to the campfire
    [(3.0, 4.6), (-5.0, -6.0), (-10.5, -12.0)],                        # to the barn doors
    [(-4.0, 4.0), (-3.0, 9.0)],                                        # down to the lake
]
TERRAIN = 100.0  # the valley: metres, centred on the origin
WORLD = 2500.0   # the landscape around it reaches this far from the centre along x and z

# The materials, by the name the builders ask for: Blender's name for it, the texture it shows
# (a name in textures.ALL, or None for a flat colour) and its Principled BSDF settings
# (material()'s keywords).
MATERIALS = {
    "grass": ("Grass", "grass", dict(roughness=0.95, specular=0.1)),
    "dirt": ("Dirt", "dirt", dict(roughness=1.0, specular=0.05)),
    "rock": ("Rock", "rock", dict(roughness=0.8, specular=0.2)),
    "water": ("Water", "water", dict(roughness=0.1, specular=0.8)),
    "plaster": ("Plaster", "plaster", dict(roughness=0.9, specular=0.1)),
    "wood": ("Wood", "wood", dict(roughness=0.7, specular=0.2)),
    "planks": ("BarnPlanks", "barn_planks", dict(roughness=0.8, specular=0.15)),
    "roof": ("RoofTiles", "roof_tiles", dict(roughness=0.6, specular=0.3)),
    "bark": ("Bark", "bark", dict(roughness=0.9, specular=0.1)),
    "birch_bark": ("BirchBark", "birch_bark", dict(roughness=0.8, specular=0.1)),
    "leaves": ("Leaves", "leaves", dict(alpha=True, roughness=0.7, specular=0.2)),
    "birch_leaves": ("BirchLeaves", "birch_leaves", dict(alpha=True, roughness=0.7, specular=0.2)),
    "needles": ("PineNeedles", "pine_needles", dict(alpha=True, roughness=0.8, specular=0.15)),
    "grass_blades": ("GrassBlades", "grass_blades", dict(alpha=True, roughness=0.9, specular=0.1)),
    "hills": ("Hills", "hills", dict(roughness=0.95, specular=0.1)),
    "mountain": ("MountainRock", "mountain", dict(roughness=0.85, specular=0.15)),
    "fabric": ("BalloonFabric", "fabric", dict(roughness=0.5, specular=0.3)),
    "glass": ("WindowGlass", "glass", dict(roughness=0.05, specular=0.9)),
    "rope": ("Rope", None, dict(color=(0.55, 0.45, 0.3), roughness=1.0, specular=0.05)),
    "iron": ("Iron", None, dict(color=(0.08, 0.08, 0.09), roughness=0.4, specular=0.6)),
    "lampglass": ("LampGlass", None, dict(color=(1.0, 0.95, 0.8), emission=(1.0, 0.9, 0.65))),
    "embers": ("Embers", None, dict(color=(0.2, 0.05, 0.02), emission=(1.0, 0.35, 0.05))),
}

# Scene-wide settings, kept as the scene's custom properties: the exporter writes them to
# scene.json.
SCENE_SETTINGS = {
    "fog_density": 0.018,
    "fog_density_step": 0.003,
    "fog_color": [0.66, 0.71, 0.76],
    "rain_drops": 8000,
    "tour_speed": 3.5,
    # The box the viewer's free-flight camera stays in (viewer Y-up metres; max y is the ceiling).
    "camera_bounds_min": [-48.0, -5.0, -48.0],
    "camera_bounds_max": [48.0, 95.0, 48.0],
    "camera_far": 3000.0,  # the mountains at the world's edge, seen from the valley
    # Clear summer air: mountains 2 km off a seventh hidden. Blender renders no haze at all, and
    # the viewer shows what the artist sees there; this is only enough to set the far land back.
    "haze_distance": 14000.0,
}


def height(x, z):
    """The valley: flat floor, hills rising to the rim, a lake basin."""
    r = math.hypot(x, z)
    rim = min(1.0, max(0.0, (r - 22.0) / 28.0))
    h = 11.0 * rim * rim * (3 - 2 * rim) + 4.0 * max(0.0, (r - 50.0) / 20.0)
    h += 0.6 * math.sin(x * 0.21) * math.cos(z * 0.17) + 0.35 * math.sin(x * 0.07 + z * 0.11)
    h *= min(1.0, max(0.0, (r - 6.0) / 12.0)) * 0.7 + 0.3
    d = math.hypot(x - LAKE[0], z - LAKE[1])
    if d < LAKE[2] + 4:
        t = max(0.0, 1 - d / (LAKE[2] + 4))
        h -= 2.2 * (t * t * (3 - 2 * t))
    return h


def _lattice(ix, iz, seed):
    """A hash of a lattice point to [0, 1): the same on every run and platform."""
    h = (ix * 374761393 + iz * 668265263 + seed * 1442695041) & 0xFFFFFFFF
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFF) / 65536.0


def value_noise(x, z, seed):
    """Smooth value noise in [0, 1) with unit feature size."""
    ix, iz = math.floor(x), math.floor(z)
    fx, fz = x - ix, z - iz
    sx, sz = fx * fx * (3 - 2 * fx), fz * fz * (3 - 2 * fz)
    a, b = _lattice(ix, iz, seed), _lattice(ix + 1, iz, seed)
    c, d = _lattice(ix, iz + 1, seed), _lattice(ix + 1, iz + 1, seed)
    return (a + (b - a) * sx) * (1 - sz) + (c + (d - c) * sx) * sz


def fbm(x, z, octaves, seed, ridged=False):
    """Fractal noise in [0, 1]; ridged: sharp crests, as mountain ranges have."""
    total, amp, norm = 0.0, 1.0, 0.0
    for o in range(octaves):
        n = value_noise(x, z, seed + o * 101)
        if ridged:
            n = (1.0 - abs(2.0 * n - 1.0)) ** 2
        total += amp * n
        norm += amp
        amp *= 0.5
        x, z = x * 2.03 + 17.1, z * 2.03 - 9.7
    return total / norm


def smoothstep(e0, e1, x):
    t = min(1.0, max(0.0, (x - e0) / (e1 - e0)))
    return t * t * (3 - 2 * t)


def world_height(x, z):
    """The whole landscape: the valley (height(), unchanged inside its square), then hills that
    roll away from its rim and, beyond a kilometre, mountains. Everything from 1.2 km out stands
    higher than the camera's ceiling, so every view that looks below the horizon meets land."""
    h = height(x, z)
    out = max(abs(x), abs(z)) - TERRAIN / 2  # metres outside the valley's square
    if out <= 0:
        return h
    r = math.hypot(x, z)
    rise = 14.0 + 0.12 * max(0.0, r - 50.0)
    hills = 45.0 * fbm(x / 230.0, z / 230.0, 4, 7) * smoothstep(30.0, 260.0, r)
    mountains = 430.0 * fbm(x / 700.0, z / 700.0, 4, 31, ridged=True) ** 1.6 * smoothstep(650.0, 1700.0, r)
    far = rise + hills + mountains
    return h + (far - h) * smoothstep(0.0, 120.0, out)


# ---- Scene set-up ----------------------------------------------------------------------------

def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 backups
    scene = bpy.context.scene
    scene.render.fps = 24
    scene.frame_start = 1
    scene.frame_end = 24 * 48  # the balloon's loop: 48 s
    for name in ("Static", "Trees", "Rigs", "Lights", "Tour", "Sky"):
        scene.collection.children.link(bpy.data.collections.new(name))
    protos = bpy.data.collections.new(PROTOTYPES)
    bpy.data.collections["Trees"].children.link(protos)
    # The prototypes are modelled at the origin, inside the house: renders show them only through
    # the trees that instance them, as the viewer does.
    protos.hide_render = True
    return scene


def coll(name):
    return bpy.data.collections[name]


def image(name, rgba, tex_dir):
    """Saves a numpy RGBA texture as PNG next to the .blend and returns the Blender image."""
    h, w = rgba.shape[:2]
    img = bpy.data.images.new(name, w, h, alpha=True)
    img.pixels.foreach_set(np.ascontiguousarray(rgba[::-1]).astype(np.float32).ravel())
    path = os.path.join(tex_dir, name + ".png")
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()
    img.filepath = bpy.path.relpath(path) if bpy.data.filepath else path
    return img


def material(name, img=None, color=(0.8, 0.8, 0.8), alpha=False, roughness=0.8, specular=0.3, emission=None):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nodes, links = m.node_tree.nodes, m.node_tree.links
    bsdf = nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Specular"].default_value = specular
    if emission:
        bsdf.inputs["Emission"].default_value = (*emission, 1.0)
        bsdf.inputs["Emission Strength"].default_value = 1.0
    if img is not None:
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = img
        links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
        if alpha:
            links.new(tex.outputs["Alpha"], bsdf.inputs["Alpha"])
    if alpha:
        m.blend_method = "CLIP"
        m.shadow_method = "CLIP"
        m.alpha_threshold = 0.5
        m.use_backface_culling = False
    return m


def mesh_object(name, verts, faces, uvs, mat, collection, smooth=False):
    """verts in viewer space; faces as index tuples; uvs per face corner (same shape as faces)."""
    me = bpy.data.meshes.new(name)
    me.from_pydata([to_blender(*v) for v in verts], [], faces)
    uv = me.uv_layers.new(name="UVMap")
    k = 0
    for poly, face_uvs in zip(me.polygons, uvs):
        for li, fu in zip(poly.loop_indices, face_uvs):
            uv.data[li].uv = fu
            k += 1
    if smooth:
        me.polygons.foreach_set("use_smooth", [True] * len(me.polygons))
    me.materials.append(mat)
    me.validate()
    me.update()
    ob = bpy.data.objects.new(name, me)
    collection.objects.link(ob)
    return ob


class Builder:
    """Accumulates quads and triangles for one object, with UVs in metres / tile."""

    def __init__(self):
        self.v, self.f, self.uv = [], [], []

    def quad(self, a, b, c, d, uv=((0, 0), (1, 0), (1, 1), (0, 1))):
        """Counter-clockwise seen from the front (the side the normal points to)."""
        n = len(self.v)
        self.v += [a, b, c, d]
        self.f.append((n, n + 1, n + 2, n + 3))
        self.uv.append(uv)

    def tri(self, a, b, c, uv=((0, 0), (1, 0), (0.5, 1))):
        n = len(self.v)
        self.v += [a, b, c]
        self.f.append((n, n + 1, n + 2))
        self.uv.append(uv)

    def box(self, center, size, tile=2.0, rot_y=0.0):
        cx, cy, cz = center
        sx, sy, sz = (s / 2 for s in size)
        cr, sr = math.cos(rot_y), math.sin(rot_y)

        def p(x, y, z):
            return (cx + x * cr + z * sr, cy + y, cz - x * sr + z * cr)

        def uvq(w, h):
            return ((0, 0), (w / tile, 0), (w / tile, h / tile), (0, h / tile))

        X, Y, Z = size
        self.quad(p(-sx, -sy, sz), p(sx, -sy, sz), p(sx, sy, sz), p(-sx, sy, sz), uvq(X, Y))      # +z
        self.quad(p(sx, -sy, -sz), p(-sx, -sy, -sz), p(-sx, sy, -sz), p(sx, sy, -sz), uvq(X, Y))  # -z
        self.quad(p(sx, -sy, sz), p(sx, -sy, -sz), p(sx, sy, -sz), p(sx, sy, sz), uvq(Z, Y))      # +x
        self.quad(p(-sx, -sy, -sz), p(-sx, -sy, sz), p(-sx, sy, sz), p(-sx, sy, -sz), uvq(Z, Y))  # -x
        self.quad(p(-sx, sy, sz), p(sx, sy, sz), p(sx, sy, -sz), p(-sx, sy, -sz), uvq(X, Z))      # top
        self.quad(p(-sx, -sy, -sz), p(sx, -sy, -sz), p(sx, -sy, sz), p(-sx, -sy, sz), uvq(X, Z))  # bottom

    def cylinder(self, base, radius, h, segments=10, tile=1.0, top_radius=None):
        bx, by, bz = base
        tr = radius if top_radius is None else top_radius
        for s in range(segments):
            a0, a1 = 2 * math.pi * s / segments, 2 * math.pi * (s + 1) / segments
            p0 = (bx + radius * math.cos(a0), by, bz + radius * math.sin(a0))
            p1 = (bx + radius * math.cos(a1), by, bz + radius * math.sin(a1))
            q1 = (bx + tr * math.cos(a1), by + h, bz + tr * math.sin(a1))
            q0 = (bx + tr * math.cos(a0), by + h, bz + tr * math.sin(a0))
            u0, u1 = s / segments, (s + 1) / segments
            self.quad(p1, p0, q0, q1, ((u1, 0), (u0, 0), (u0, h / tile), (u1, h / tile)))

    def gables(self, cx, cz, half_x, half_z, y_eave, y_ridge, uv_h):
        """The triangles under a ridge along x, at both ends, wound to face outwards."""
        for sx in (-half_x, half_x):
            a, b = (cx + sx, y_eave, cz - half_z), (cx + sx, y_eave, cz + half_z)
            if sx > 0:
                a, b = b, a
            self.tri(a, b, (cx + sx, y_ridge, cz), ((0, 0), (half_z, 0), (half_z / 2, uv_h)))

    def pitched_roof(self, cx, cz, half_x, half_z, y_eave, y_ridge, uv_h):
        """Two slopes meeting at a ridge along x, wound to face up and out."""
        for side in (-1, 1):
            q = [(cx - half_x, y_eave, cz + side * half_z), (cx + half_x, y_eave, cz + side * half_z),
                 (cx + half_x, y_ridge, cz), (cx - half_x, y_ridge, cz)]
            uv = [(0, 0), (half_x, 0), (half_x, uv_h), (0, uv_h)]
            if side < 0:
                q, uv = q[::-1], uv[::-1]
            self.quad(*q, uv)

    def card(self, center, width, height_, yaw, tilt=0.0):
        """A vertical (or tilted) textured card, for foliage and grass."""
        cx, cy, cz = center
        dx, dz = math.cos(yaw) * width / 2, math.sin(yaw) * width / 2
        up = (math.sin(tilt) * math.sin(yaw + math.pi / 2) * height_ / 2, math.cos(tilt) * height_ / 2,
              -math.sin(tilt) * math.cos(yaw + math.pi / 2) * height_ / 2)
        a = (cx - dx - up[0], cy - up[1], cz - dz - up[2])
        b = (cx + dx - up[0], cy - up[1], cz + dz - up[2])
        c = (cx + dx + up[0], cy + up[1], cz + dz + up[2])
        d = (cx - dx + up[0], cy + up[1], cz - dz + up[2])
        self.quad(a, b, c, d)

    def make(self, name, mat, collection, smooth=False):
        return mesh_object(name, self.v, self.f, self.uv, mat, collection, smooth)


# ---- The valley --------------------------------------------------------------------------------

def seg_dist(px, pz, a, b):
    ax, az = a
    bx, bz = b
    vx, vz = bx - ax, bz - az
    t = max(0.0, min(1.0, ((px - ax) * vx + (pz - az) * vz) / max(vx * vx + vz * vz, 1e-9)))
    return math.hypot(px - (ax + t * vx), pz - (az + t * vz))


def path_dist(x, z):
    return min(seg_dist(x, z, p[i], p[i + 1]) for p in PATHS for i in range(len(p) - 1))


def terrain(mats):
    n = 101
    step = TERRAIN / (n - 1)
    grid = [[(-TERRAIN / 2 + i * step, height(-TERRAIN / 2 + i * step, -TERRAIN / 2 + j * step), -TERRAIN / 2 + j * step)
             for i in range(n)] for j in range(n)]
    verts, faces, uvs = [], [], []
    for j in range(n):
        for i in range(n):
            verts.append(grid[j][i])
    for j in range(n - 1):
        for i in range(n - 1):
            a, bb, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i
            faces.append((a, d, c, bb))
            uvs.append([(verts[k][0] / 4.0, verts[k][2] / 4.0) for k in (a, d, c, bb)])
    mesh_object("Terrain", verts, faces, uvs, mats["grass"], coll("Static"), smooth=True)
    far_terrain(mats)

    # The lake's water surface.
    w = Builder()
    cx, cz, r = LAKE
    segs = 40
    for s in range(segs):
        a0, a1 = 2 * math.pi * s / segs, 2 * math.pi * (s + 1) / segs
        y = -0.55
        w.tri((cx, y, cz), (cx + (r + 1.5) * math.cos(a1), y, cz + (r + 1.5) * math.sin(a1)),
              (cx + (r + 1.5) * math.cos(a0), y, cz + (r + 1.5) * math.sin(a0)),
              ((0.5, 0.5), (0.5 + 0.5 * math.cos(a1), 0.5 + 0.5 * math.sin(a1)),
               (0.5 + 0.5 * math.cos(a0), 0.5 + 0.5 * math.sin(a0))))
    w.make("Lake", mats["water"], coll("Static"))

    # Dirt paths hugging the ground, and fences along the way to the campfire.
    p = Builder()
    fence = Builder()
    for k, poly in enumerate(PATHS):
        for i in range(len(poly) - 1):
            (ax, az), (bx, bz) = poly[i], poly[i + 1]
            length = math.hypot(bx - ax, bz - az)
            steps = max(1, int(length / 1.0))
            nx, nz = -(bz - az) / length, (bx - ax) / length
            for s in range(steps):
                t0, t1 = s / steps, (s + 1) / steps
                x0, z0 = ax + (bx - ax) * t0, az + (bz - az) * t0
                x1, z1 = ax + (bx - ax) * t1, az + (bz - az) * t1
                hw = 0.9
                def q(x, z):
                    return (x, height(x, z) + 0.05, z)
                p.quad(q(x0 - nx * hw, z0 - nz * hw), q(x0 + nx * hw, z0 + nz * hw),
                       q(x1 + nx * hw, z1 + nz * hw), q(x1 - nx * hw, z1 - nz * hw),
                       ((0, t0 * length / 2), (1, t0 * length / 2), (1, t1 * length / 2), (0, t1 * length / 2)))
            if k == 1:  # a fence on the lake side of the path to the campfire
                posts = max(2, int(length / 2.5))
                for s in range(posts + 1):
                    t = s / posts
                    x, z = ax + (bx - ax) * t + nx * 1.7, az + (bz - az) * t + nz * 1.7
                    fence.box((x, height(x, z) + 0.55, z), (0.12, 1.1, 0.12), tile=1.0)
                ang = -math.atan2(bz - az, bx - ax)
                for rail_y in (0.45, 0.9):
                    mx, mz = (ax + bx) / 2 + nx * 1.7, (az + bz) / 2 + nz * 1.7
                    fence.box((mx, height(mx, mz) + rail_y, mz), (length, 0.08, 0.05), tile=1.0, rot_y=ang)
    p.make("Paths", mats["dirt"], coll("Static"))
    fence.make("Fences", mats["wood"], coll("Static"))
    # The ground the viewer's camera stays above (#13).
    for name in ("Terrain", "Lake"):
        bpy.data.objects[name]["meadow_ground"] = True


def far_coordinates():
    """Grid lines of the land around the valley along one axis: every 4 m under the valley's
    square (where the valley's own mesh covers it), then steps growing by 13% each from the
    valley's rim out to WORLD: fine where the camera is near, coarse where it is far."""
    inner = [-44.0 + 4.0 * k for k in range(23)]
    outer, x, step = [50.0, 51.0], 51.0, 1.5
    while x < WORLD:
        x = min(WORLD, x + step)
        step *= 1.13
        outer.append(x)
    return [-c for c in reversed(outer)] + inner + outer


def far_terrain(mats):
    """The land around the valley, out to WORLD: meadows next to the valley (the valley's grass),
    hills beyond, bare rock on the mountains. Under the valley's own terrain it lies a little
    lower, so the valley's mesh covers it and their seam at the rim shows no gap."""
    cs = far_coordinates()
    n = len(cs)

    def y_at(x, z):
        y = world_height(x, z)
        edge = max(abs(x), abs(z))
        if edge <= TERRAIN / 2:  # under the valley's mesh: tucked beneath it
            y -= 0.12 if edge >= TERRAIN / 2 - 0.01 else 0.5
        return y

    heights = [[y_at(cs[i], cs[j]) for i in range(n)] for j in range(n)]
    parts = {"grass": ([], [], [], 4.0), "hills": ([], [], [], 96.0), "mountain": ([], [], [], 40.0)}
    index = {k: {} for k in parts}

    def vert(kind, i, j):
        vs, _, _, _ = parts[kind]
        k = index[kind].get((i, j))
        if k is None:
            k = index[kind][(i, j)] = len(vs)
            vs.append((cs[i], heights[j][i], cs[j]))
        return k

    for j in range(n - 1):
        for i in range(n - 1):
            x0, x1, z0, z1 = cs[i], cs[i + 1], cs[j], cs[j + 1]
            if max(abs(x0), abs(x1)) <= 44.0 and max(abs(z0), abs(z1)) <= 44.0:
                continue  # wholly under the valley
            cx, cz = (x0 + x1) / 2, (z0 + z1) / 2
            ys = (heights[j][i], heights[j][i + 1], heights[j + 1][i], heights[j + 1][i + 1])
            mean = sum(ys) / 4
            out = max(abs(cx), abs(cz)) - TERRAIN / 2
            if mean > 230.0 + 90.0 * fbm(cx / 300.0, cz / 300.0, 2, 71):
                kind = "mountain"
            elif out > 110.0 + 50.0 * fbm(cx / 80.0, cz / 80.0, 2, 73):
                kind = "hills"
            else:
                kind = "grass"
            vs, fs, uvs, tile = parts[kind]
            quad = (vert(kind, i, j), vert(kind, i, j + 1), vert(kind, i + 1, j + 1), vert(kind, i + 1, j))
            fs.append(quad)
            uvs.append([(vs[k][0] / tile, vs[k][2] / tile) for k in quad])
    names = {"grass": "FarMeadows", "hills": "FarHills", "mountain": "FarMountains"}
    for kind, (vs, fs, uvs, _) in parts.items():
        if fs:
            mesh_object(names[kind], vs, fs, uvs, mats[kind], coll("Static"), smooth=True)


def house(mats):
    hx, hz = HOUSE
    y0 = height(hx, hz) - 0.2
    walls = Builder()
    walls.box((hx, y0 + 1.5, hz), (8, 5.4, 6))  # reaches 1.2 m into the ground: no gap on slopes
    walls.gables(hx, hz, 4, 3, y0 + 4.2, y0 + 6.4, 1.1)
    walls.make("House", mats["plaster"], coll("Static"))
    roof = Builder()
    roof.pitched_roof(hx, hz, 4.5, 3.5, y0 + 4.0, y0 + 6.5, 2.1)
    roof.make("HouseRoof", mats["roof"], coll("Static"))
    trim = Builder()
    trim.box((hx + 4.03, y0 + 1.25, hz), (0.08, 2.3, 1.1), tile=1.0)          # the door, facing east
    trim.box((hx + 1.5, y0 + 5.8, hz - 1.6), (0.7, 2.0, 0.7), tile=1.0)       # chimney
    trim.make("HouseTrim", mats["wood"], coll("Static"))
    win = Builder()
    for dz in (-2.0, 2.0):
        win.box((hx + 4.03, y0 + 2.4, hz + dz), (0.06, 1.0, 1.0), tile=1.0)
    for dx in (-2.2, 0.0, 2.2):
        win.box((hx + dx, y0 + 2.4, hz + 3.03), (1.0, 1.0, 0.06), tile=1.0)
        win.box((hx + dx, y0 + 2.4, hz - 3.03), (1.0, 1.0, 0.06), tile=1.0)
    win.make("HouseWindows", mats["glass"], coll("Static"))


def barn(mats):
    bx, bz = BARN
    y0 = height(bx, bz) - 0.2
    w = Builder()
    # Walls reach 1.5 m into the ground, so the slope never shows a gap under them.
    w.box((bx, y0 + 1.85, bz - 3.9), (10, 6.7, 0.2))   # north wall
    w.box((bx, y0 + 1.85, bz + 3.9), (10, 6.7, 0.2))   # south wall
    w.box((bx - 4.9, y0 + 1.85, bz), (0.2, 6.7, 8))    # back wall
    w.box((bx + 4.9, y0 + 1.85, bz - 2.9), (0.2, 6.7, 2.2))  # the front, either side of the doors
    w.box((bx + 4.9, y0 + 1.85, bz + 2.9), (0.2, 6.7, 2.2))
    w.box((bx + 4.9, y0 + 4.6, bz), (0.2, 1.2, 3.6))  # above the opening
    w.gables(bx, bz, 5, 4, y0 + 5.2, y0 + 8.2, 1.5)
    w.make("Barn", mats["planks"], coll("Static"))
    r = Builder()
    r.pitched_roof(bx, bz, 5.4, 4.6, y0 + 4.9, y0 + 8.3, 2.8)
    r.make("BarnRoof", mats["roof"], coll("Static"))
    d = Builder()  # the big doors, swung open
    d.box((bx + 6.3, y0 + 2.0, bz - 2.6), (2.8, 4.0, 0.12), rot_y=math.radians(-20))
    d.box((bx + 6.3, y0 + 2.0, bz + 2.6), (2.8, 4.0, 0.12), rot_y=math.radians(20))
    d.box((bx - 2.0, y0 + 0.6, bz + 2.0), (1.2, 1.2, 1.2), tile=1.2)  # hay crate inside
    d.make("BarnDoors", mats["wood"], coll("Static"))
    # The barn lamp: a lantern hanging from the ridge, where the BarnLamp light is.
    lantern = Builder()
    lantern.cylinder((bx, y0 + 3.5, bz), 0.02, 4.6, segments=4)  # its chain
    lantern.box((bx, y0 + 3.55, bz), (0.3, 0.08, 0.3), tile=0.5)
    lantern.make("BarnLanternFrame", mats["iron"], coll("Static"))
    glow = Builder()
    glow.box((bx, y0 + 3.3, bz), (0.22, 0.4, 0.22), tile=0.5)
    glow.make("BarnLantern", mats["lampglass"], coll("Static"))


def props(mats, rng):
    cx, cz = CAMPFIRE
    cy = height(cx, cz)
    stones, logs = Builder(), Builder()
    for s in range(9):
        a = 2 * math.pi * s / 9
        stones.box((cx + 0.75 * math.cos(a), cy + 0.1, cz + 0.75 * math.sin(a)), (0.32, 0.22, 0.28), tile=0.5, rot_y=a)
    for s in range(4):
        a = math.pi * s / 4
        logs.box((cx, cy + 0.18 + 0.04 * s, cz), (1.2, 0.16, 0.16), tile=0.6, rot_y=a)
    stones.make("CampfireStones", mats["rock"], coll("Static"))
    logs.make("CampfireLogs", mats["bark"], coll("Static"))
    embers = Builder()
    embers.box((cx, cy + 0.12, cz), (0.5, 0.1, 0.5), tile=0.5)
    embers.make("CampfireEmbers", mats["embers"], coll("Static"))

    lamp = Builder()
    heads = Builder()
    for (lx, lz) in LAMPS:
        ly = height(lx, lz)
        lamp.cylinder((lx, ly, lz), 0.07, 3.6, segments=8)
        lamp.box((lx, ly + 3.65, lz), (0.35, 0.12, 0.35), tile=0.5)
        heads.box((lx, ly + 3.45, lz), (0.26, 0.3, 0.26), tile=0.5)
    lamp.make("StreetLamps", mats["iron"], coll("Static"))
    heads.make("StreetLampGlass", mats["lampglass"], coll("Static"))

    rocks = Builder()
    bushes = Builder()
    grass = Builder()
    placed = 0
    while placed < 30:
        x, z = rng.uniform(-46, 46), rng.uniform(-46, 46)
        if keep_clear(x, z, 2.0):
            continue
        s = rng.uniform(0.4, 1.4)
        rocks.box((x, height(x, z) + s * 0.25, z), (s, s * 0.6, s * 0.8), tile=1.0, rot_y=rng.uniform(0, math.pi))
        placed += 1
    placed = 0
    while placed < 36:
        x, z = rng.uniform(-44, 44), rng.uniform(-44, 44)
        if keep_clear(x, z, 2.5):
            continue
        y = height(x, z)
        for k in range(4):
            bushes.card((x + rng.uniform(-0.3, 0.3), y + 0.6, z + rng.uniform(-0.3, 0.3)), 1.6, 1.3,
                        rng.uniform(0, math.pi))
        placed += 1
    placed = 0
    while placed < 220:
        x, z = rng.uniform(-45, 45), rng.uniform(-45, 45)
        if keep_clear(x, z, 1.2):
            continue
        y = height(x, z)
        a = rng.uniform(0, math.pi)
        grass.card((x, y + 0.28, z), 0.9, 0.6, a)
        grass.card((x, y + 0.28, z), 0.9, 0.6, a + math.pi / 2)
        placed += 1
    rocks.make("Rocks", mats["rock"], coll("Static"))
    bushes.make("Bushes", mats["leaves"], coll("Static"))
    grass.make("GrassTufts", mats["grass_blades"], coll("Static"))


def keep_clear(x, z, margin):
    """True where nothing may stand: the lake, paths, buildings, campfire, lamps."""
    if math.hypot(x - LAKE[0], z - LAKE[1]) < LAKE[2] + 1.5 + margin:
        return True
    if path_dist(x, z) < 1.2 + margin:
        return True
    hx, hz = HOUSE
    if abs(x - hx) < 4 + margin + 1 and abs(z - hz) < 3 + margin + 1:
        return True
    bx, bz = BARN
    if abs(x - bx) < 5 + margin + 2.5 and abs(z - bz) < 4 + margin + 1:
        return True
    if math.hypot(x - CAMPFIRE[0], z - CAMPFIRE[1]) < 2.0 + margin:
        return True
    if any(math.hypot(x - lx, z - lz) < 0.6 + margin for lx, lz in LAMPS):
        return True
    return False


# ---- Trees ---------------------------------------------------------------------------------------

def builder_triangles(builder, texture):
    """A Builder's faces as triangles for textures.impostor(): (positions, uvs, texture)."""
    out = []
    for face, uv in zip(builder.f, builder.uv):
        for k in range(1, len(face) - 1):
            out.append(([builder.v[face[0]], builder.v[face[k]], builder.v[face[k + 1]]], [uv[0], uv[k], uv[k + 1]], texture))
    return out


def far_form(name, triangles, pixels, tex_dir, collection):
    """A prototype's far form: a crossed pair of cards showing the tree from the front and the
    side, its image rendered from the prototype's own triangles (textures.impostor). Named
    '<prototype>_far', which the exporter and cooker take as the prototype's coarsest LOD; hidden
    from renders, which show the trees themselves."""
    rgba, (half_w, y0, y1) = textures.impostor(triangles, pixels)
    img = image(name + "_far", rgba, tex_dir)
    mat = material(name.capitalize() + "Far", img, alpha=True, roughness=0.8, specular=0.15)
    b = Builder()
    w = half_w
    b.quad((-w, y0, 0), (w, y0, 0), (w, y1, 0), (-w, y1, 0), ((0, 0), (0.5, 0), (0.5, 1), (0, 1)))
    b.quad((0, y0, w), (0, y0, -w), (0, y1, -w), (0, y1, w), ((0.5, 0), (1, 0), (1, 1), (0.5, 1)))
    ob = b.make(name + "_far", mat, collection)
    # Normals between up and each card's facing: lit like a crown (whose leaves face every way),
    # not like a wall. The viewer mirrors a card's normal through its plane on the back face,
    # so both sides keep the upward part.
    me = ob.data
    facing = [(0, 0, 1)] * 4 + [(1, 0, 0)] * 4
    normals = []
    for f in facing:
        n = Vector(to_blender(0.66 * f[0], 0.75, 0.66 * f[2])).normalized()
        normals.append(n)
    me.use_auto_smooth = True
    me.normals_split_custom_set_from_vertices(normals)
    ob.hide_render = True
    ob.display_type = "BOUNDS"
    return ob


def tree_prototypes(mats, rng, pixels, tex_dir):
    protos = {}
    specs = {
        "pine": dict(bark="bark", leaves="needles", leaves_tex="pine_needles", trunk=(0.22, 7.0, 0.08)),
        "broadleaf": dict(bark="bark", leaves="leaves", leaves_tex="leaves", trunk=(0.3, 4.2, 0.18)),
        "birch": dict(bark="birch_bark", leaves="birch_leaves", leaves_tex="birch_leaves", trunk=(0.14, 7.5, 0.07)),
    }
    for name, spec in specs.items():
        c = bpy.data.collections.new(name)
        coll(PROTOTYPES).children.link(c)
        t = Builder()
        r, h, tr = spec["trunk"]
        t.cylinder((0, -0.3, 0), r, h, segments=9, top_radius=tr)
        crown = Builder()
        if name == "pine":
            for tier in range(7):
                y = 1.8 + tier * 0.8
                size = 3.4 - tier * 0.38
                for k in range(4):
                    crown.card((0, y + size * 0.25, 0), size, size * 0.75, rng.uniform(0, math.pi) + k * math.pi / 4,
                               tilt=0.25)
        else:
            cy, rad, count, size = (5.2, 2.3, 30, 2.2) if name == "broadleaf" else (5.6, 1.5, 22, 1.6)
            for k in range(count):
                u, v = rng.uniform(-1, 1), rng.uniform(0, 2 * math.pi)
                s = math.sqrt(1 - u * u)
                px, py, pz = rad * s * math.cos(v), rad * u * 0.8, rad * s * math.sin(v)
                crown.card((px * 0.8, cy + py, pz * 0.8), size, size, rng.uniform(0, math.pi), tilt=rng.uniform(-0.5, 0.5))
        t.make(name + "_trunk", mats[spec["bark"]], c)
        crown.make(name + "_leaves", mats[spec["leaves"]], c)
        far_form(name, builder_triangles(t, spec["bark"]) + builder_triangles(crown, spec["leaves_tex"]), pixels, tex_dir, c)
        protos[name] = c
    return protos


def forest(protos, rng):
    placed = 0
    kinds = ["pine", "broadleaf", "birch"]
    tries = 0
    while placed < 170 and tries < 20000:
        tries += 1
        # Two thirds in the forest to the north-west, the rest scattered about the valley.
        if placed % 3:
            x, z = rng.uniform(-47, -14), rng.uniform(-47, -16)
        else:
            x, z = rng.uniform(-47, 47), rng.uniform(-47, 47)
        if keep_clear(x, z, 2.2):
            continue
        # Keep the tour's line of flight free.
        if min(seg_dist(x, z, (TOUR[i][0][0], TOUR[i][0][2]), (TOUR[i + 1][0][0], TOUR[i + 1][0][2]))
               for i in range(len(TOUR) - 1)) < 6.0:
            continue
        kind = kinds[0] if x < -25 and z < -25 and rng.random() < 0.6 else kinds[rng.randrange(3)]
        e = bpy.data.objects.new("Tree.%03d" % placed, None)
        e.instance_type = "COLLECTION"
        e.instance_collection = protos[kind]
        e.location = to_blender(x, height(x, z) - 0.1, z)
        e.rotation_euler = (0, 0, rng.uniform(0, 2 * math.pi))
        s = rng.uniform(0.8, 1.25)
        e.scale = (s, s, s)
        coll("Trees").objects.link(e)
        placed += 1
    return placed + forest_stands(protos)


def in_stand(x, z):
    """Whether (x, z) lies in a stand of forest: where low-frequency noise is high, its edge
    frayed by finer noise, so stands have bays, outliers and clearings rather than outlines."""
    r = math.hypot(x, z)
    if r < 26.0 or r > 220.0:
        return False
    field = fbm(x / 85.0, z / 85.0, 3, 53) + 0.10 * (fbm(x / 9.0, z / 9.0, 2, 59) - 0.5)
    # Denser close to the valley's rim, thinning out over the hills.
    return field > 0.70 + 0.06 * smoothstep(60.0, 220.0, r)


def forest_stands(protos):
    """Dense stands on the valley's flanks and the near hills: one candidate per 4.6 m cell,
    jittered (so no rows show), kept where a stand is and the ground is free and not too steep;
    the kind follows a slower noise, so pines, broadleaves and birches grow in patches."""
    rng = random.Random(2026)
    cell = 4.6
    count = 0
    kinds = ["pine", "broadleaf", "birch"]
    span = int(220.0 / cell)
    for j in range(-span, span + 1):
        for i in range(-span, span + 1):
            x = (i + rng.uniform(0.15, 0.85)) * cell
            z = (j + rng.uniform(0.15, 0.85)) * cell
            spin, size, pick = rng.uniform(0, 2 * math.pi), rng.uniform(0.8, 1.3), rng.random()
            if not in_stand(x, z):
                continue
            if max(abs(x), abs(z)) < TERRAIN / 2 and keep_clear(x, z, 2.5):
                continue
            if min(seg_dist(x, z, (TOUR[k][0][0], TOUR[k][0][2]), (TOUR[k + 1][0][0], TOUR[k + 1][0][2]))
                   for k in range(len(TOUR) - 1)) < 8.0:
                continue
            y = world_height(x, z)
            if abs(world_height(x + 1.5, z) - y) > 1.2 or abs(world_height(x, z + 1.5) - y) > 1.2:
                continue  # too steep to stand on
            patch = fbm(x / 40.0 + 3.1, z / 40.0, 2, 61)
            kind = kinds[0] if patch < 0.42 else kinds[1] if patch < 0.62 else kinds[2]
            if pick < 0.15:
                kind = kinds[int(pick / 0.05)]  # a few of another kind in every patch
            e = bpy.data.objects.new("Stand.%04d" % count, None)
            e.instance_type = "COLLECTION"
            e.instance_collection = protos[kind]
            e.location = to_blender(x, y - 0.1, z)
            e.rotation_euler = (0, 0, spin)
            e.scale = (size, size, size)
            coll("Trees").objects.link(e)
            count += 1
    return count


# ---- Balloon, lights, tour -----------------------------------------------------------------------

def balloon(mats):
    rig = bpy.data.objects.new(BALLOON_RIG, None)
    rig["sway"] = True  # the viewer adds a balloon's bob and sway in moving air
    coll("Rigs").objects.link(rig)
    env = Builder()
    rings, segs = 14, 24
    for j in range(rings):
        for i in range(segs):
            def p(jj, ii):
                th = math.pi * jj / rings
                ph = 2 * math.pi * ii / segs
                # A teardrop: round on top, narrowing to the mouth.
                r = 4.0 * math.sin(th) * (1.0 if th < math.pi / 2 else 0.55 + 0.45 * math.sin(th))
                return (r * math.cos(ph), 6.5 + 4.2 * math.cos(th), r * math.sin(ph))
            env.quad(p(j + 1, i), p(j + 1, i + 1), p(j, i + 1), p(j, i),
                     ((i / segs, (j + 1) / rings), ((i + 1) / segs, (j + 1) / rings), ((i + 1) / segs, j / rings),
                      (i / segs, j / rings)))
    o = env.make("Envelope", mats["fabric"], coll("Rigs"), smooth=True)
    o.parent = rig
    b = Builder()
    b.box((0, 0.5, 0), (1.4, 1.0, 1.4), tile=0.7)
    ob = b.make("Basket", mats["wood"], coll("Rigs"))
    ob.parent = rig
    ropes = Builder()
    for sx, sz in ((-0.65, -0.65), (0.65, -0.65), (0.65, 0.65), (-0.65, 0.65)):
        ropes.box((sx * 1.6, 1.9, sz * 1.6), (0.04, 2.8, 0.04), tile=1.0)
    oc = ropes.make("Ropes", mats["rope"], coll("Rigs"))
    oc.parent = rig
    # The flight: a slow loop over the valley, rising and sinking.
    scene = bpy.context.scene
    keys = 8
    for k in range(keys + 1):
        a = 2 * math.pi * k / keys
        x, z = 30 * math.cos(a), 26 * math.sin(a)
        y = 24 + 4 * math.sin(2 * a)
        rig.location = to_blender(x, y, z)
        rig.rotation_euler = (0, 0, -a * 0.5)
        frame = scene.frame_start + round(k * (scene.frame_end - scene.frame_start) / keys)
        rig.keyframe_insert("location", frame=frame)
        rig.keyframe_insert("rotation_euler", frame=frame)
    for fc in rig.animation_data.action.fcurves:
        fc.modifiers.new("CYCLES")
        for kp in fc.keyframe_points:
            kp.interpolation = "BEZIER"


# ---- Boats on the lake ---------------------------------------------------------------------------

WATER_Y = -0.55  # the lake's surface (viewer y)
# Each boat: its name, the radius of its circle round the lake's centre, turns a loop (+1
# anticlockwise seen from above, -1 clockwise) and where on its circle it starts (radians).
BOATS = (("Boat1", 5.0, 1, 0.0), ("Boat2", 3.3, -1, 2.6))


def _facing(builder, pts, uv, outward):
    """A quad wound to face `outward` (a direction)."""
    a, b, c = (Vector(p) for p in pts[:3])
    if (b - a).cross(c - a).dot(Vector(outward)) < 0:
        pts, uv = pts[::-1], uv[::-1]
    builder.quad(*pts, uv)


def boat_hull(outside, inside):
    """A rowing boat's open hull, 2.8 m long along x (bow at +x), its waterline at y = 0: the
    planks outside, the bare wood inside (inset 4 cm), a transom at the stern and a rim."""
    xs = [-1.3 + 2.7 * k / 8 for k in range(9)]

    def section(x, inset):
        t = (x + 1.3) / 2.7  # 0 at the stern, 1 at the bow
        w = max(0.03, 0.55 * math.sin(math.pi * min(1.0, 0.35 + 0.75 * t)) - inset)
        keel = -0.14 + 0.2 * t ** 3 + inset
        gunwale = 0.32 + 0.12 * t ** 2
        return [(x, gunwale, -w), (x, keel + 0.1, -0.8 * w), (x, keel, 0.0), (x, keel + 0.1, 0.8 * w), (x, gunwale, w)]
    for builder, inset, sign in ((outside, 0.0, 1), (inside, 0.04, -1)):
        rows = [section(x, inset) for x in xs]
        for i in range(len(xs) - 1):
            for j in range(4):
                pts = [rows[i][j], rows[i + 1][j], rows[i + 1][j + 1], rows[i][j + 1]]
                mid = [sum(p[k] for p in pts) / 4 for k in range(3)]
                out = (0.0, mid[1] - 0.25, mid[2]) if sign > 0 else (0.0, 0.25 - mid[1], -mid[2])
                _facing(builder, pts, [(p[0], p[1] + p[2]) for p in pts], out)
        stern = rows[0]
        for j in range(4):
            pts = [stern[j], stern[j + 1], (xs[0], stern[j + 1][1], 0.0), (xs[0], stern[j][1], 0.0)]
            _facing(builder, pts, [(p[2], p[1]) for p in pts], (-sign, 0.0, 0.0))
    # The rim: outer gunwale to inner, facing up.
    outer, inner = [section(x, 0.0) for x in xs], [section(x, 0.04) for x in xs]
    for i in range(len(xs) - 1):
        for j in (0, 4):
            pts = [outer[i][j], outer[i + 1][j], inner[i + 1][j], inner[i][j]]
            _facing(inside, pts, [(p[0], p[2]) for p in pts], (0.0, 1.0, 0.0))


def boat_fittings(wood):
    """Two thwarts across the hull and a pair of oars resting in the rowlocks."""
    for x in (-0.55, 0.35):
        wood.box((x, 0.2, 0.0), (0.24, 0.04, 0.96), tile=1.0)
    for side in (-1, 1):
        # Shipped across the gunwale: 2.3 m from the handle inboard, the blade outboard.
        yaw = side * 0.2
        cx, cz = -0.1, side * 0.95
        wood.box((cx, 0.38, cz), (0.06, 0.05, 2.3), tile=1.0, rot_y=yaw)
        wood.box((cx + side * math.sin(yaw), 0.37, cz + side * math.cos(yaw)), (0.16, 0.02, 0.45), tile=1.0, rot_y=yaw)


def boat_path(rig, radius, turns, phase):
    """Round the lake once in the scene's loop, on the water: bobbing a few centimetres and
    rolling and pitching a degree or two, on periods that divide the loop."""
    scene = bpy.context.scene
    cx, cz, _ = LAKE
    span = scene.frame_end - scene.frame_start
    seconds = span / scene.render.fps
    steps = 192  # a key every quarter second
    heading = None
    for k in range(steps + 1):
        t = seconds * k / steps
        a = phase + turns * 2 * math.pi * k / steps
        x, z = cx + radius * math.cos(a), cz + radius * math.sin(a)
        tx, tz = -turns * math.sin(a), turns * math.cos(a)  # the way it goes (viewer)
        h = math.atan2(-tz, tx)  # Blender's yaw of the boat's +x
        if heading is not None:  # unwrapped, so the yaw turns smoothly
            h += 2 * math.pi * round((heading - h) / (2 * math.pi))
        heading = h
        y = WATER_Y + 0.03 * math.sin(2 * math.pi * t / 4 + phase)
        rig.location = to_blender(x, y, z)
        rig.rotation_euler = (math.radians(2.5) * math.sin(2 * math.pi * t / 3 + phase),
                              math.radians(1.2) * math.sin(2 * math.pi * t / 4 + 1.0 + phase), h)
        frame = scene.frame_start + span * k / steps
        rig.keyframe_insert("location", frame=frame)
        rig.keyframe_insert("rotation_euler", frame=frame)
    for fc in rig.animation_data.action.fcurves:
        fc.modifiers.new("CYCLES")


def boats(mats):
    """Rowing boats circling the lake, each a rig of 'Rigs' with its meshes parented to it."""
    for name, radius, turns, phase in BOATS:
        rig = bpy.data.objects.new(name + "Rig", None)
        coll("Rigs").objects.link(rig)
        outside, inside, wood = Builder(), Builder(), Builder()
        boat_hull(outside, inside)
        boat_fittings(wood)
        for part, builder, mat in (("Hull", outside, "planks"), ("Inside", inside, "wood"), ("Oars", wood, "wood")):
            builder.make(name + part, mats[mat], coll("Rigs")).parent = rig
        boat_path(rig, radius, turns, phase)


def lights():
    sun = bpy.data.lights.new("Sun", "SUN")
    sun.energy = 3.2
    sun.color = (1.0, 0.95, 0.86)
    o = bpy.data.objects.new("Sun", sun)
    # Sunlight travelling down and towards north-west: from the south-east, afternoon.
    d = Vector(to_blender(-0.45, -0.72, -0.52)).normalized()
    o.rotation_euler = d.to_track_quat("-Z", "Y").to_euler()
    coll("Lights").objects.link(o)
    # The lamps are lit at night only (custom property night_only); the campfire burns all day.
    points = [
        ("Campfire", (CAMPFIRE[0], height(*CAMPFIRE) + 0.7, CAMPFIRE[1]), (1.0, 0.42, 0.10), 450, 12, False),
        ("BarnLamp", (BARN[0], height(*BARN) - 0.2 + 3.3, BARN[1]), (1.0, 0.78, 0.40), 380, 11, True),
        ("StreetLampNorth", (LAMPS[0][0], height(*LAMPS[0]) + 3.4, LAMPS[0][1]), (0.55, 0.75, 1.0), 320, 10, True),
        ("StreetLampSouth", (LAMPS[1][0], height(*LAMPS[1]) + 3.4, LAMPS[1][1]), (0.70, 1.0, 0.55), 320, 10, True),
    ]
    for name, pos, color, watts, rng_m, night_only in points:
        l = bpy.data.lights.new(name, "POINT")
        l.energy = watts
        l.color = color
        l.shadow_soft_size = 0.15
        l.use_custom_distance = True
        l.cutoff_distance = rng_m
        o = bpy.data.objects.new(name, l)
        o.location = to_blender(*pos)
        o["range"] = float(rng_m)
        if night_only:
            o["night_only"] = True
        coll("Lights").objects.link(o)


def effects():
    """Smoke from the house's chimney and the campfire's flames, sparks and smoke: empties in
    the collection Effects, each with the custom property emitter (the exporter's convention)."""
    effects_coll = bpy.data.collections.new("Effects")
    bpy.context.scene.collection.children.link(effects_coll)
    hx, hz = HOUSE
    cx, cz = CAMPFIRE
    # The chimney's top (house(): a 2 m box centred 5.8 m over the house's floor), and the
    # campfire's embers (props()).
    emitters = [("ChimneySmoke", "smoke", (hx + 1.5, height(hx, hz) - 0.2 + 6.85, hz - 1.6)),
                ("CampfireFire", "fire", (cx, height(cx, cz) + 0.15, cz))]
    for name, kind, pos in emitters:
        e = bpy.data.objects.new(name, None)
        e.location = to_blender(*pos)
        e.empty_display_type = "CONE"
        e.empty_display_size = 0.4
        e["emitter"] = kind
        effects_coll.objects.link(e)


def tour():
    for i, (pos, target) in enumerate(TOUR):
        e = bpy.data.objects.new("Tour.%02d" % i, None)
        e.location = to_blender(*pos)
        e.empty_display_type = "SINGLE_ARROW"
        t = bpy.data.objects.new("Tour.%02d.target" % i, None)
        t.location = to_blender(*target)
        t.empty_display_type = "SPHERE"
        t.empty_display_size = 0.3
        coll("Tour").objects.link(e)
        coll("Tour").objects.link(t)


# ---- Sky -----------------------------------------------------------------------------------------

# GL cube faces (+X -X +Y -Y +Z -Z): the direction each looks along, and the image's up.
FACE_VIEWS = [((1, 0, 0), (0, 1, 0)), ((-1, 0, 0), (0, 1, 0)), ((0, 1, 0), (0, 0, -1)),
              ((0, -1, 0), (0, 0, 1)), ((0, 0, 1), (0, 1, 0)), ((0, 0, -1), (0, 1, 0))]


def render_day_sky(sky_dir):
    scene = bpy.data.scenes.new("SkyRender")
    scene.world = render_reference.nishita_world("DaySky")
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 4
    scene.cycles.use_denoising = False
    scene.render.resolution_x = scene.render.resolution_y = 512
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"  # the faces become sRGB textures
    cam_data = bpy.data.cameras.new("SkyCam")
    cam_data.angle = math.radians(90)
    cam = bpy.data.objects.new("SkyCam", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    for (fwd, up), face in zip(FACE_VIEWS, SKY_FACES):
        f = Vector(to_blender(*fwd))
        u = Vector(to_blender(*up))
        r = f.cross(u)
        cam.matrix_world = Matrix((
            (r.x, u.x, -f.x, 0), (r.y, u.y, -f.y, 0), (r.z, u.z, -f.z, 0), (0, 0, 0, 1)))
        path = os.path.join(sky_dir, "day_%s.png" % face)
        scene.render.filepath = path
        bpy.ops.render.render(write_still=True, scene=scene.name)
        # GL's cube faces are mirrored left to right relative to a camera's view.
        img = bpy.data.images.load(path)
        w, h = img.size
        px = np.array(img.pixels[:], dtype=np.float32).reshape(h, w, 4)[:, ::-1]
        img.pixels.foreach_set(np.ascontiguousarray(px).ravel())
        img.filepath_raw = path
        img.save()
        bpy.data.images.remove(img)
    bpy.data.scenes.remove(scene)
    # Below the horizon Nishita's sky is black ground: haze instead (textures.ground_haze).
    paths = [os.path.join(sky_dir, "day_%s.png" % face) for face in SKY_FACES]
    faces = []
    for path in paths:
        img = bpy.data.images.load(path)
        w, h = img.size
        faces.append(np.array(img.pixels[:], dtype=np.float32).reshape(h, w, 4)[::-1])
        bpy.data.images.remove(img)
    for path, rgba in zip(paths, textures.ground_haze(faces)):
        save_png(path, rgba)


def save_png(path, rgba):
    """Writes an (h, w, 4) array, rows top first, as an sRGB PNG."""
    h, w = rgba.shape[:2]
    img = bpy.data.images.new(os.path.basename(path), w, h, alpha=False)
    img.pixels.foreach_set(np.ascontiguousarray(rgba[::-1]).astype(np.float32).ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()
    bpy.data.images.remove(img)


def night_sky(sky_dir):
    faces = textures.ground_haze([textures.night_sky_face(face) for face in range(6)], ground=(0.6, 0.62, 0.6))
    for name, rgba in zip(SKY_FACES, faces):
        save_png(os.path.join(sky_dir, "night_%s.png" % name), rgba)


def sky_empty(day, folder):
    """The Sky empty; its faces are named relative to the .blend: folder/sky/<face>.png."""
    e = bpy.data.objects.new("Sky", None)
    for face in SKY_FACES:
        if day:
            e["day_" + face] = "%s/sky/day_%s.png" % (folder, face)
        e["night_" + face] = "%s/sky/night_%s.png" % (folder, face)
    e["day_ambient"] = [0.30, 0.34, 0.42]
    e["night_ambient"] = [0.025, 0.03, 0.06]
    e["moon_color"] = [0.30, 0.36, 0.50]
    coll("Sky").objects.link(e)


def reference_render(scene, path):
    """Cycles' picture from the tour's first waypoint: the look's reference (render_reference.py
    renders any other view with the same settings)."""
    pos, target = TOUR[0]
    render_reference.render(scene, path, pos, target)


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="author_countryside.py",
        description="Builds the default countryside scene (run as: blender -b --factory-startup --python "
                    "blender/author_countryside.py -- [options]).")
    parser.add_argument("--out", default="assets_src/countryside.blend",
                        help="the .blend to write; its textures and sky faces go into textures/ and sky/ of the "
                             "folder of the same name beside it, the export's folder (default: %(default)s)")
    parser.add_argument("--no-render", dest="render", action="store_false",
                        help="skip the Cycles renders: the day sky (the scene then has the night sky only) and "
                             "the reference picture")
    return parser.parse_args(argv)


def make_materials(tex_dir):
    """The textures (saved into tex_dir) and MATERIALS; returns the materials by name and the
    textures' pixels (for the far forms' images)."""
    pixels = {name: fn() for name, fn in textures.ALL.items()}
    imgs = {name: image(name, px, tex_dir) for name, px in pixels.items()}
    mats = {key: material(name, imgs[texture] if texture else None, **settings)
            for key, (name, texture, settings) in MATERIALS.items()}
    return mats, pixels


def build(scene, folder, render):
    """The whole scene; its textures and sky faces go into folder/textures and folder/sky.
    Returns the number of trees."""
    tex_dir, sky_dir = os.path.join(folder, "textures"), os.path.join(folder, "sky")
    os.makedirs(tex_dir, exist_ok=True)
    os.makedirs(sky_dir, exist_ok=True)
    rng = random.Random(1295)
    mats, pixels = make_materials(tex_dir)
    terrain(mats)
    house(mats)
    barn(mats)
    props(mats, rng)
    protos = tree_prototypes(mats, rng, pixels, tex_dir)
    count = forest(protos, rng)
    balloon(mats)
    boats(mats)
    lights()
    effects()
    tour()
    sky_empty(render, os.path.basename(folder))
    for key, value in SCENE_SETTINGS.items():
        scene[key] = value
    if render:
        render_day_sky(sky_dir)
    night_sky(sky_dir)
    return count


def main():
    args = parse_args(script_args())
    out = os.path.abspath(args.out)
    base = os.path.splitext(out)[0]
    scene = reset()
    count = build(scene, base, args.render)
    # Paths relative to the .blend, so the folder can move.
    bpy.ops.wm.save_as_mainfile(filepath=out, compress=True)
    for img in bpy.data.images:
        if img.filepath and not img.filepath.startswith("//"):
            img.filepath = bpy.path.relpath(bpy.path.abspath(img.filepath))
    bpy.ops.wm.save_as_mainfile(filepath=out, compress=True)
    if args.render:
        reference_render(scene, base + "_reference.png")
    print("author_countryside: %d trees, %d objects, saved %s" % (count, len(bpy.data.objects), out))


if __name__ == "__main__":
    main()
