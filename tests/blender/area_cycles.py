"""Run by Blender's Python (the bpy package, its own venv), for tests/test_blender_area.py:

    python area_cycles.py OUT_FOLDER W H SAMPLES

A floor (10 x 10) and a box (1 x 1 x 1), both a Diffuse BSDF, under seven lights, each with
Blender's soft falloff off (USD has no such flag): a rectangle and a square area light, a
disk, a point light with a radius (a sphere), a spot, a spot with a radius and a sun, placed
close enough that their size shows. Cycles on the CPU renders each light alone (the others hidden from the
render) with direct light only (no bounces, no denoising, shadows off, a narrow pixel filter)
twice, with seeds 1 and 2, to OUT_FOLDER/<light>_<seed>.exr (linear); Blender then writes
the scene, every light, as OUT_FOLDER/scene.usda. Prints ``DONE`` last; exits with os._exit
(Blender's Python may crash on the way out)."""

import math
import os
import sys

import bpy
from cycles_direct import add_camera, add_light, direct_light_only, floor_and_box

out, w, h, samples = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
scene = floor_and_box((0.9, 0.6, 0.5), 25.0)

LIGHTS = {}


def add(name, kind, loc, rot=(0.0, 0.0, 0.0), **kw):
    LIGHTS[name] = add_light(scene, name, kind, loc, rot, **kw)


add("rect", "AREA", (-0.8, -0.4, 0.7), (25.0, -30.0, 10.0), energy=60.0, shape="RECTANGLE", size=1.6, size_y=0.5)
add("square", "AREA", (0.2, 0.9, 1.6), (-40.0, 0.0, 0.0), energy=80.0, shape="SQUARE", size=1.2)
add("disk", "AREA", (-0.3, 0.1, 0.45), (15.0, 20.0, 0.0), energy=40.0, shape="DISK", size=1.0)
add("sphere", "POINT", (-0.6, 0.5, 0.55), energy=60.0, shadow_soft_size=0.35)
add("spot", "SPOT", (0.4, -0.6, 2.2), (12.0, -6.0, 0.0), energy=300.0, shadow_soft_size=0.0,
    spot_size=math.radians(70.0), spot_blend=0.3)
add("spot_r", "SPOT", (-0.5, -0.8, 0.8), (-10.0, 8.0, 0.0), energy=120.0, shadow_soft_size=0.3,
    spot_size=math.radians(90.0), spot_blend=0.25)
add("sun", "SUN", (0.0, 0.0, 5.0), (35.0, 20.0, 0.0), energy=2.0, angle=0.0)

add_camera(scene, 28.0, (0.0, -4.2, 4.2), (45.0, 0.0, 0.0))
direct_light_only(scene, w, h, samples)
for name, obj in LIGHTS.items():
    for other in LIGHTS.values():
        other.hide_render = other is not obj
    for seed in (1, 2):
        scene.cycles.seed = seed
        scene.render.filepath = os.path.join(out, f"{name}_{seed}.exr")
        bpy.ops.render.render(write_still=True)
for obj in LIGHTS.values():
    obj.hide_render = False
bpy.ops.wm.usd_export(filepath=os.path.join(out, "scene.usda"), export_lights=True, export_cameras=True)
print("DONE", flush=True)
os._exit(0)
