"""Meadow for Blender: export the open scene by Meadow's collection conventions and cook it,
from Blender's UI (File > Export > Meadow scene; the 3D view's sidebar, tab Meadow). The export
is the same code as blender/export.py, the headless entry point. Settings live in the .blend.

Install and enable: bash scripts/install_blender_addon.sh (see docs/artist-scene.md).
"""

bl_info = {
    "name": "Meadow",
    "author": "Meadow",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "File > Export > Meadow scene; 3D View > Sidebar > Meadow",
    "description": "Export the scene for Meadow and cook it into packs",
    "category": "Import-Export",
}

import json
import os
import shutil
import subprocess

import bpy
from bpy.props import BoolProperty, EnumProperty, PointerProperty, StringProperty

from .conventions import ConventionError
from .exporter import export_scene


def find_cooker(settings):
    """The meadow-cook to run: the scene's setting, $MEADOW_COOK, the build of the checkout the
    add-on was installed from (install_blender_addon.sh records it), else the one on PATH."""
    if settings.cooker:
        return bpy.path.abspath(settings.cooker)
    if os.environ.get("MEADOW_COOK"):
        return os.environ["MEADOW_COOK"]
    try:
        with open(os.path.join(os.path.dirname(__file__), "install.json")) as f:
            repo = json.load(f)["repo"]
        for build in ("release", "dev"):
            c = os.path.join(repo, "build", build, "bin", "meadow-cook")
            if os.access(c, os.X_OK):
                return c
    except (OSError, ValueError, KeyError):
        pass
    return shutil.which("meadow-cook") or "meadow-cook"


def cook(cooker, scene_json, packs):
    """Runs meadow-cook; returns (ok, lines for the user)."""
    try:
        r = subprocess.run([cooker, scene_json, "-o", packs], capture_output=True, text=True)
    except OSError as e:
        return False, ["cannot run %s: %s (set the cooker's path in the Meadow panel)" % (cooker, e)]
    lines = [l.strip() for l in (r.stdout + r.stderr).splitlines() if l.strip()]
    if r.returncode != 0:
        errors = [l for l in lines if ": error:" in l] or lines[-3:]
        return False, ["cook failed (exit %d)" % r.returncode] + errors
    cooked = [l.split()[1] for l in lines if l.startswith("cooked ")]
    same = [l.split()[1] for l in lines if l.startswith("unchanged ")]
    current = [l.split()[3] for l in lines if l.startswith("up to date ")]
    summary = []
    if cooked:
        summary.append("cooked " + ", ".join(cooked))
    if same:
        summary.append("unchanged " + ", ".join(same))
    if current:
        summary.append("up to date " + ", ".join(current))
    warnings = [l for l in lines if ": warning:" in l]
    return True, (summary or ["nothing to cook"]) + warnings


class MeadowSettings(bpy.types.PropertyGroup):
    out_dir: StringProperty(name="Export folder", subtype="DIR_PATH", default="//meadow_export",
                            description="Where the scene's OBJ/GLB, textures and scene.json go")
    format: EnumProperty(name="Format", items=[("obj", "OBJ", "OBJ and MTL per group"), ("glb", "GLB", "binary glTF per group")],
                         default="obj")
    packs_dir: StringProperty(name="Packs folder", subtype="DIR_PATH", default="//meadow_packs",
                              description="Where meadow-cook writes the packs (open it with meadow-view)")
    cooker: StringProperty(name="meadow-cook", subtype="FILE_PATH", default="",
                           description="The cooker to run; empty: found from the build the add-on was installed from")
    last_ok: BoolProperty(default=True)
    last_report: StringProperty(default="", description="What the last Export & Cook did")


def run(operator, context, directory=None, also_cook=True):
    s = context.scene.meadow
    folders = [directory or s.out_dir] + ([s.packs_dir] if also_cook else [])
    if not bpy.data.filepath and any(f.startswith("//") for f in folders):
        # "//" is relative to the .blend, which has no folder until it is saved.
        s.last_ok, s.last_report = False, "Save the .blend first, or choose absolute folders"
        operator.report({"ERROR"}, "Meadow: save the .blend first: the folders are relative to it")
        return {"CANCELLED"}
    out = bpy.path.abspath(directory or s.out_dir)
    lines = []
    try:
        lines += export_scene(out, s.format)
    except ConventionError as e:
        s.last_ok, s.last_report = False, "Export failed: " + str(e)
        operator.report({"ERROR"}, "Meadow: " + str(e))
        return {"CANCELLED"}
    except Exception as e:  # an exporter's or the file system's failure: say it, keep Blender up
        s.last_ok, s.last_report = False, "Export failed: %s: %s" % (type(e).__name__, e)
        operator.report({"ERROR"}, "Meadow: export failed: %s: %s" % (type(e).__name__, e))
        return {"CANCELLED"}
    if also_cook:
        ok, cook_lines = cook(find_cooker(s), os.path.join(out, "scene.json"), bpy.path.abspath(s.packs_dir))
        lines += cook_lines
        if not ok:
            s.last_ok, s.last_report = False, "\n".join(cook_lines)
            operator.report({"ERROR"}, "Meadow: " + "; ".join(cook_lines))
            return {"CANCELLED"}
    s.last_ok, s.last_report = True, "\n".join(lines)
    warnings = [l for l in lines if "warning: " in l]
    operator.report({"WARNING"} if warnings else {"INFO"},
                    "Meadow: " + "; ".join([l for l in lines if "warning: " not in l][-3:] + warnings))
    return {"FINISHED"}


class MEADOW_OT_export(bpy.types.Operator):
    """Export the scene for Meadow (OBJ/GLB per group, textures, scene.json)"""
    bl_idname = "meadow.export"
    bl_label = "Meadow scene"
    directory: StringProperty(subtype="DIR_PATH")

    def invoke(self, context, event):
        self.directory = bpy.path.abspath(context.scene.meadow.out_dir)
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        if self.directory:
            context.scene.meadow.out_dir = self.directory
        return run(self, context, self.directory or None, also_cook=False)


class MEADOW_OT_export_cook(bpy.types.Operator):
    """Export the scene and cook it into the packs folder (a meadow-view open on that folder reloads what changed)"""
    bl_idname = "meadow.export_cook"
    bl_label = "Export & Cook"

    def execute(self, context):
        return run(self, context)


class MEADOW_PT_panel(bpy.types.Panel):
    bl_label = "Meadow"
    bl_idname = "MEADOW_PT_panel"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Meadow"

    def draw(self, context):
        s = context.scene.meadow
        col = self.layout.column()
        col.prop(s, "out_dir")
        col.prop(s, "format")
        col.prop(s, "packs_dir")
        col.prop(s, "cooker")
        col.operator(MEADOW_OT_export_cook.bl_idname, icon="EXPORT")
        if s.last_report:
            box = col.box()
            for line in s.last_report.splitlines():
                box.label(text=line, icon="INFO" if s.last_ok else "ERROR")


def menu_export(self, context):
    self.layout.operator(MEADOW_OT_export.bl_idname, text="Meadow scene")


classes = (MeadowSettings, MEADOW_OT_export, MEADOW_OT_export_cook, MEADOW_PT_panel)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.meadow = PointerProperty(type=MeadowSettings)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    del bpy.types.Scene.meadow
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
