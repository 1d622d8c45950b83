"""Run inside Blender: prints one JSON line 'STATS {...}' describing the open scene: every
object's name, type, collection, triangle count and world bounds. Used to compare scenes."""

import json

import bpy

out = []
for o in sorted(bpy.data.objects, key=lambda o: o.name):
    e = {"name": o.name, "type": o.type, "collections": sorted(c.name for c in o.users_collection)}
    if o.type == "MESH":
        me = o.data
        me.calc_loop_triangles()
        e["triangles"] = len(me.loop_triangles)
        ws = [o.matrix_world @ v.co for v in me.vertices]
        e["bounds"] = [[round(min(p[i] for p in ws), 4) for i in range(3)], [round(max(p[i] for p in ws), 4) for i in range(3)]]
    else:
        e["location"] = [round(x, 4) for x in o.matrix_world.translation]
    if o.instance_collection:
        e["instances"] = o.instance_collection.name
    out.append(e)
print("STATS " + json.dumps(out, sort_keys=True))
