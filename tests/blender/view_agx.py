"""Run by Blender's Python (the bpy package, its own venv), for tests/test_blender_view.py:

    python view_agx.py OUT_FOLDER W H SAMPLES

Blender's default scene as a user lights it: a floor (10 x 10) and a box (a Diffuse BSDF)
under a 500 W spot and a sun of 4 W/m^2, bright enough that the Standard view clips the floor.
Cycles on the CPU renders it with direct light only (no bounces, no denoising, shadows off, a
narrow pixel filter) once, and Blender saves that render twice: as OUT_FOLDER/agx.png through
its AgX view (8 bits, no dither: what a user sees and saves) and as OUT_FOLDER/linear.exr
(scene-linear: no view). Blender then writes the scene as OUT_FOLDER/scene.usda. Prints
``DONE`` last; exits with os._exit (Blender's Python may crash on the way out)."""

import math
import os
import sys

import bpy
from cycles_direct import add_camera, add_light, direct_light_only, floor_and_box

out, w, h, samples = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
scene = floor_and_box((0.3, 0.4, 0.5), 20.0)
add_light(scene, "spot", "SPOT", (0.5, -0.8, 3.0), (15.0, -8.0, 0.0), energy=500.0, shadow_soft_size=0.0,
          spot_size=math.radians(75.0), spot_blend=0.3)
add_light(scene, "sun", "SUN", (0.0, 0.0, 5.0), (35.0, 20.0, 0.0), energy=4.0, angle=0.0)
add_camera(scene, 28.0, (0.0, -4.5, 4.0), (48.0, 0.0, 0.0))
direct_light_only(scene, w, h, samples)
scene.render.dither_intensity = 0.0
scene.cycles.seed = 1
scene.render.filepath = os.path.join(out, "linear.exr")
bpy.ops.render.render(write_still=True)
scene.view_settings.view_transform = "AgX"
scene.view_settings.look = "None"
scene.view_settings.exposure = 0.0
scene.view_settings.gamma = 1.0
scene.display_settings.display_device = "sRGB"
settings = scene.render.image_settings
settings.file_format = "PNG"
settings.color_depth = "8"
settings.color_mode = "RGB"
bpy.data.images["Render Result"].save_render(os.path.join(out, "agx.png"), scene=scene)
bpy.ops.wm.usd_export(filepath=os.path.join(out, "scene.usda"), export_lights=True, export_cameras=True)
print("DONE", flush=True)
os._exit(0)
