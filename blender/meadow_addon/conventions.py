"""Shared by Meadow's Blender scripts and add-on: the collection conventions and the axis
conversion.

Blender is Z-up; the viewer is Y-up (metres). The exporters convert with forward -Z, up Y, so a
viewer point (x, y, z) is Blender's (x, -z, y).
"""

import sys

COLLECTIONS = ("Static", "Trees", "Balloon", "Lights", "Tour", "Sky")
PROTOTYPES = "Prototypes"  # child collection of Trees: one collection per tree kind
BALLOON_RIG = "BalloonRig"  # the animated empty the balloon's meshes hang from
SKY_FACES = ("px", "nx", "py", "ny", "pz", "nz")
SCHEMA_VERSION = 1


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
