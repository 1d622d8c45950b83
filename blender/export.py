"""The headless entry point of the exporter (the add-on's Export runs the same code):
blender -b FILE.blend --python blender/export.py -- --out DIR [--format obj|glb]

The conventions are described in blender/meadow_addon/exporter.py and docs/artist-scene.md. A
broken convention ends Blender with exit 1 and a message that names the object.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meadow_addon.conventions import ConventionError, script_args  # noqa: E402
from meadow_addon.exporter import export_scene  # noqa: E402


def error(message):
    print("export.py: error: " + message, file=sys.stderr)
    sys.stderr.flush()
    os._exit(1)


def parse():
    args = script_args()
    out, fmt = None, "obj"
    i = 0
    while i < len(args):
        if args[i] == "--out" and i + 1 < len(args):
            out = args[i + 1]
            i += 1
        elif args[i] == "--format" and i + 1 < len(args):
            fmt = args[i + 1]
            i += 1
        else:
            error("unknown argument '%s' (usage: -- --out DIR [--format obj|glb])" % args[i])
        i += 1
    if not out:
        error("--out DIR is required")
    if fmt not in ("obj", "glb"):
        error("--format must be obj or glb, not '%s'" % fmt)
    return os.path.abspath(out), fmt


def main():
    out, fmt = parse()
    try:
        for line in export_scene(out, fmt):
            print("export.py: " + line, file=sys.stderr if line.startswith("warning: ") else sys.stdout)
    except ConventionError as e:
        error(str(e))


main()
