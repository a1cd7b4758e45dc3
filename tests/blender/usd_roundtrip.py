"""Run by Blender's Python (the bpy package, its own venv), for tests/test_blender_usd.py:

    python usd_roundtrip.py write OUT.usda        Blender's default scene plus a spot and a sun,
                                                  written as USD (lights and cameras)
    python usd_roundtrip.py read IN.usd[a]        a stage imported
    python usd_roundtrip.py again IN.usda OUT.usda   imported, then written again

Each prints ``SCENE <json>`` (every light, camera and mesh as Blender holds it) and then
``DONE``; exits with os._exit, since Blender's Python may crash on the way out after
finishing (judge by the lines, not the exit status).
"""

import json
import math
import os
import sys

import bpy
from light_report import light_record
from mathutils import Vector


def report():
    out = {"lights": {}, "cameras": {}, "meshes": {}}
    for ob in bpy.data.objects:
        m = ob.matrix_world
        if ob.type == "LIGHT":
            out["lights"][ob.name] = light_record(ob)
        elif ob.type == "CAMERA":
            c = ob.data
            fwd = (m.to_3x3() @ Vector((0.0, 0.0, -1.0))).normalized()
            up = (m.to_3x3() @ Vector((0.0, 1.0, 0.0))).normalized()
            out["cameras"][ob.name] = {"location": list(m.translation), "forward": list(fwd), "up": list(up),
                                       "lens": c.lens, "sensor_height": c.sensor_height,
                                       "sensor_width": c.sensor_width, "sensor_fit": c.sensor_fit,
                                       "clip": [c.clip_start, c.clip_end]}
        elif ob.type == "MESH":
            pts = [m @ v.co for v in ob.data.vertices]
            out["meshes"][ob.name] = {"vertices": len(pts), "faces": len(ob.data.polygons),
                                      "lo": [min(p[k] for p in pts) for k in range(3)],
                                      "hi": [max(p[k] for p in pts) for k in range(3)]}
    print("SCENE " + json.dumps(out), flush=True)


mode = sys.argv[1]
if mode == "write":
    bpy.ops.wm.read_factory_settings(use_empty=False)
    scene = bpy.context.scene
    spot = bpy.data.lights.new("Spot", "SPOT")
    spot.energy, spot.color = 800.0, (0.3, 0.6, 1.0)
    spot.spot_size, spot.spot_blend, spot.shadow_soft_size = math.radians(50.0), 0.2, 0.0
    ob = bpy.data.objects.new("Spot", spot)
    scene.collection.objects.link(ob)
    ob.location = (-2.0, 1.5, 4.0)
    ob.rotation_euler = (math.radians(20.0), math.radians(-15.0), 0.0)
    sun = bpy.data.lights.new("Sun", "SUN")
    sun.energy, sun.color = 2.5, (1.0, 0.95, 0.9)
    ob = bpy.data.objects.new("Sun", sun)
    scene.collection.objects.link(ob)
    ob.rotation_euler = (math.radians(35.0), 0.0, math.radians(40.0))
    bpy.data.objects["Light"].data.shadow_soft_size = 0.0
    bpy.context.view_layer.update()
    report()
    bpy.ops.wm.usd_export(filepath=sys.argv[2], export_lights=True, export_cameras=True)
else:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.usd_import(filepath=sys.argv[2])
    report()
    if mode == "again":
        bpy.ops.wm.usd_export(filepath=sys.argv[3], export_lights=True, export_cameras=True)
print("DONE", flush=True)
sys.stdout.flush()
os._exit(0)
