"""Run by Blender's Python (the bpy package, its own venv): import a glTF file, report its
lights as Blender holds them, export them again with export_lights=True.

    python roundtrip.py IN.gltf OUT.gltf

Prints one line ``LIGHTS <json>`` and then ``DONE``; exits with os._exit, since Blender's
Python may crash on the way out after finishing (judge by the lines, not the exit status).
"""

import json
import os
import sys

import bpy
from light_report import light_record

src, dst = sys.argv[1], sys.argv[2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
out = {}
for ob in bpy.data.objects:
    if ob.type == "LIGHT":
        out[ob.name] = light_record(ob)
print("LIGHTS " + json.dumps(out), flush=True)
bpy.ops.export_scene.gltf(filepath=dst, export_format="GLTF_SEPARATE", export_lights=True, export_extras=False)
print("DONE", flush=True)
sys.stdout.flush()
os._exit(0)
