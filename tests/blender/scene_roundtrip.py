"""Run by Blender's Python (tests/test_gltf_scene.py):

    python scene_roundtrip.py build OUT.glb      a scene: a cube, a plane, a camera, a point
                                                 and a spot light; exported with lights and cameras
    python scene_roundtrip.py inspect IN.glb     import a file, report every object

Each prints one ``RESULT <json>`` line (objects by name: type, world matrix as glTF's Y-up
rows, and for lights and cameras what we compare) and then ``DONE``; exits with os._exit
(Blender's Python may crash on the way out after its work: judge by the lines)."""

import json
import math
import os
import sys

import bpy
from mathutils import Matrix

mode, path = sys.argv[-2], sys.argv[-1]
Y_UP = Matrix(((1, 0, 0, 0), (0, 0, 1, 0), (0, -1, 0, 0), (0, 0, 0, 1)))   # Blender Z-up -> glTF Y-up


def report():
    out = {}
    sc = bpy.context.scene
    for ob in bpy.data.objects:
        m = Y_UP @ ob.matrix_world
        rec = {"type": ob.type, "matrix": [list(r) for r in m]}
        if ob.type == "LIGHT":
            rec.update({"light": ob.data.type, "color": list(ob.data.color), "energy": ob.data.energy})
            if ob.data.type == "SPOT":
                rec["spot_size"] = ob.data.spot_size
        if ob.type == "CAMERA":
            aspect = sc.render.resolution_x / sc.render.resolution_y
            # the exporter's yfov (sensor fit AUTO, landscape): from the horizontal angle
            rec["yfov"] = 2 * math.atan(math.tan(ob.data.angle / 2) / aspect) if aspect >= 1 else ob.data.angle
            rec["near"], rec["far"] = ob.data.clip_start, ob.data.clip_end
        if ob.type == "MESH":
            rec["vertices"] = len(ob.data.vertices)
        out[ob.name] = rec
    return out


if mode == "build":
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    sc.render.resolution_x, sc.render.resolution_y = 1280, 720
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0.3, -0.2, 0.5))
    bpy.context.object.name = "Box"
    bpy.context.object.rotation_euler = (0.0, 0.0, 0.4)
    bpy.ops.mesh.primitive_plane_add(size=6.0, location=(0, 0, 0))
    bpy.context.object.name = "Floor"
    bpy.ops.object.camera_add(location=(4.0, -5.0, 3.0), rotation=(math.radians(65), 0, math.radians(38)))
    bpy.context.object.name = "Shot"
    bpy.context.object.data.lens = 35
    bpy.context.object.data.clip_start, bpy.context.object.data.clip_end = 0.1, 80.0
    bpy.ops.object.light_add(type="POINT", location=(-1.5, -1.0, 2.5))
    bpy.context.object.name = "Bulb"
    bpy.context.object.data.energy = 200.0
    bpy.ops.object.light_add(type="SPOT", location=(2.0, 1.5, 3.5), rotation=(math.radians(30), math.radians(20), 0))
    bpy.context.object.name = "Key"
    bpy.context.object.data.energy = 500.0
    bpy.context.object.data.spot_size = math.radians(50)
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_lights=True, export_cameras=True)
else:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
print("RESULT " + json.dumps(report()), flush=True)
print("DONE", flush=True)
sys.stdout.flush()
os._exit(0)
