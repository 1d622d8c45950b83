"""Shared by Meadow's Blender scripts and add-on: the collection conventions and the axis
conversion.

Blender is Z-up; the viewer is Y-up (metres). The exporters convert with forward -Z, up Y, so a
viewer point (x, y, z) is Blender's (x, -z, y).
"""

import sys

COLLECTIONS = ("Static", "Trees", "Lights", "Tour", "Sky")
# Optional collections of animated objects: Rigs, one empty a rig (keyframed, its meshes parented
# to it); or, in older scenes, Balloon with the one empty BALLOON_RIG. A rig whose custom
# property RIG_SWAY is true bobs and sways in the viewer like a balloon in moving air.
RIG_COLLECTIONS = ("Rigs", "Balloon")
RIG_SWAY = "sway"
RIG_SAMPLE_RATE = 12.0  # path samples a second
# Smoke and fire: an optional collection of empties, each with the custom property EMITTER
# (one of EMITTER_KINDS) and optionally "rate" and "size" (times the kind's own, > 0). A scene
# without it has no smoke or fire.
EFFECTS = "Effects"
EMITTER = "emitter"
EMITTER_KINDS = ("smoke", "fire")
EMITTER_MOST = {"rate": 4.0, "size": 10.0}  # the cooker's bounds (from 0.01)
PROTOTYPES = "Prototypes"  # child collection of Trees: one collection per tree kind
FAR_SUFFIX = "_far"  # a prototype's mesh named so is its far form, the coarsest LOD
BALLOON_RIG = "BalloonRig"  # the animated empty the balloon's meshes hang from
SKY_FACES = ("px", "nx", "py", "ny", "pz", "nz")
SCHEMA_VERSION = 1
# Where the viewer's free-flight camera may go (#13). A static object whose custom property
# GROUND is true is ground the camera stays above; the scene's custom properties BOUNDS_MIN and
# BOUNDS_MAX (three numbers each, viewer Y-up metres: max y is the ceiling) set the box it stays
# in, and CLEARANCE (metres, default 1) how far above the ground its eye stays.
GROUND = "meadow_ground"
CAMERA_BOUNDS_MIN = "camera_bounds_min"
CAMERA_BOUNDS_MAX = "camera_bounds_max"
CAMERA_CLEARANCE = "camera_clearance"


def to_blender(x, y, z):
    """Viewer (Y-up) coordinates to Blender (Z-up)."""
    return (x, -z, y)


def to_viewer(v):
    """Blender coordinates (a sequence of three) to viewer (Y-up)."""
    return [float(v[0]), float(v[2]), float(-v[1])]


def script_args():
    """The arguments after '--' on Blender's command line."""
    argv = sys.argv
    return argv[argv.index("--") + 1:] if "--" in argv else []


class ConventionError(Exception):
    """The scene does not follow the collection conventions; the message names the object."""


def fail(message):
    """Stops the export: the caller (export.py's main, or the add-on) says why and where."""
    raise ConventionError(message)
