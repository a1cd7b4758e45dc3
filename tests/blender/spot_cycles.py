"""Run by Blender's Python (the bpy package, its own venv), for tests/test_blender_spot.py:

    python spot_cycles.py OUT_FOLDER W H SIZE_DEG BLEND

A floor (10 x 10, a Diffuse BSDF) under one spot light (spot size SIZE_DEG, blend BLEND,
radius 0, soft falloff off, 500 W, 3 m up, pointing down and a little aside) seen by a camera
from above; Cycles on the CPU renders it with direct light only (no bounces, no denoising,
shadows off, a narrow pixel filter) to OUT_FOLDER/cycles.exr (linear), and Blender writes the
scene as OUT_FOLDER/scene.usda (lights and cameras). Prints ``DONE`` last; exits with
os._exit (Blender's Python may crash on the way out)."""

import math
import os
import sys

import bpy
from cycles_direct import add_camera, diffuse_material, direct_light_only

out, w, h, size, blend = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
bpy.ops.mesh.primitive_plane_add(size=10.0, location=(0.0, 0.0, 0.0))
floor = bpy.context.active_object
floor.data.materials.append(diffuse_material("floor"))

light = bpy.data.lights.new("spot", "SPOT")
light.energy = 500.0
light.spot_size = math.radians(size)
light.spot_blend = blend
light.shadow_soft_size = 0.0
light.use_shadow = False
light.use_soft_falloff = False
lamp = bpy.data.objects.new("spot", light)
lamp.location = (0.3, -0.2, 3.0)
lamp.rotation_euler = (math.radians(8.0), math.radians(-5.0), 0.0)
scene.collection.objects.link(lamp)

add_camera(scene, 30.0, (0.0, -3.0, 6.0), (26.0, 0.0, 0.0))
direct_light_only(scene, w, h, 256)
scene.cycles.seed = 1
scene.render.filepath = os.path.join(out, "cycles.exr")
bpy.ops.render.render(write_still=True)
bpy.ops.wm.usd_export(filepath=os.path.join(out, "scene.usda"), export_lights=True, export_cameras=True)
print("DONE", flush=True)
os._exit(0)
