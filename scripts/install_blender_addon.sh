#!/usr/bin/env bash
# Installs and enables Meadow's Blender add-on (blender/meadow_addon) in the user's Blender,
# recording this checkout so that the add-on finds its meadow-cook in build/release (or
# build/dev). Re-run after pulling to update it. Saves Blender's preferences once (with the
# add-on enabled); it does not change whether Blender saves them by itself.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r blender/meadow_addon "$work/"
rm -rf "$work/meadow_addon/__pycache__"
/usr/bin/python3 -c 'import json, sys; json.dump({"repo": sys.argv[1]}, open(sys.argv[2], "w"))' "$(pwd)" \
  "$work/meadow_addon/install.json"
(cd "$work" && /usr/bin/python3 -m zipfile -c meadow_addon.zip meadow_addon)
out=$(blender -b --python-exit-code 1 --python-expr "
import bpy
bpy.ops.preferences.addon_install(filepath='$work/meadow_addon.zip', overwrite=True)
bpy.ops.preferences.addon_enable(module='meadow_addon')
assert 'meadow_addon' in bpy.context.preferences.addons, 'the add-on did not enable'
bpy.ops.wm.save_userpref()
print('meadow add-on: installed and enabled in', bpy.utils.user_resource('SCRIPTS', path='addons'))
" 2>&1) || { echo "$out" >&2; echo "install_blender_addon.sh: Blender could not install the add-on" >&2; exit 1; }
echo "$out" | grep "meadow add-on:"
