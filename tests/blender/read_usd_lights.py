"""Run by Blender's Python (the bpy package, its own venv), for tests/test_blender_area.py:

    python read_usd_lights.py STAGE

Blender imports the USD stage and prints each light as one line, ``LIGHT name type energy
shape size size_y radius x y z dx dy dz`` (its world position and the way it points, -Z, in
Blender's Z-up space), then ``DONE``; exits with os._exit (Blender's Python may crash on the
way out)."""

import os
import sys

import bpy
from mathutils import Vector

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.usd_import(filepath=sys.argv[1])
for o in bpy.data.objects:
    if o.type != "LIGHT":
        continue
    d = o.data
    shape = d.shape if d.type == "AREA" else "-"
    size = (d.size, d.size_y) if d.type == "AREA" else (0.0, 0.0)
    radius = d.shadow_soft_size if d.type in ("POINT", "SPOT") else 0.0
    p = o.matrix_world.translation
    a = o.matrix_world.to_3x3() @ Vector((0.0, 0.0, -1.0))
    print("LIGHT", o.name, d.type, d.energy, shape, size[0], size[1], radius, p.x, p.y, p.z, a.x, a.y, a.z, flush=True)
print("DONE", flush=True)
os._exit(0)
