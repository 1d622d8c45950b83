#!/usr/bin/env bash
# Installs and enables Meadow's Blender add-on (blender/meadow_addon) in the user's Blender,
# recording this checkout so that the add-on finds its meadow-cook in build/release (or
# build/dev). Re-run after pulling to update it.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r blender/meadow_addon "$work/"
rm -rf "$work/meadow_addon/__pycache__"
printf '{"repo": "%s"}\n' "$repo" > "$work/meadow_addon/install.json"
(cd "$work" && /usr/bin/python3 -m zipfile -c meadow_addon.zip meadow_addon)
blender -b --python-expr "
import bpy, sys
bpy.ops.preferences.addon_install(filepath='$work/meadow_addon.zip', overwrite=True)
bpy.ops.preferences.addon_enable(module='meadow_addon')
bpy.context.preferences.use_preferences_save = True
bpy.ops.wm.save_userpref()
print('meadow add-on: installed and enabled in', bpy.utils.user_resource('SCRIPTS', path='addons'))
" 2>&1 | grep -E "meadow add-on|Error|error" || true
