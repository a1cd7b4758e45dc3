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

out, w, h, size, blend = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
bpy.ops.mesh.primitive_plane_add(size=10.0, location=(0.0, 0.0, 0.0))
floor = bpy.context.active_object
mat = bpy.data.materials.new("floor")
mat.use_nodes = True
nodes = mat.node_tree.nodes
nodes.clear()
bsdf = nodes.new("ShaderNodeBsdfDiffuse")
bsdf.inputs["Color"].default_value = (0.8, 0.8, 0.8, 1.0)
outp = nodes.new("ShaderNodeOutputMaterial")
mat.node_tree.links.new(bsdf.outputs["BSDF"], outp.inputs["Surface"])
floor.data.materials.append(mat)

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

cam = bpy.data.cameras.new("camera")
cam.lens = 30.0
camera = bpy.data.objects.new("camera", cam)
camera.location = (0.0, -3.0, 6.0)
camera.rotation_euler = (math.radians(26.0), 0.0, 0.0)
scene.collection.objects.link(camera)
scene.camera = camera

scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 256
scene.cycles.use_denoising = False
scene.cycles.max_bounces = 0
scene.cycles.filter_width = 0.01
scene.cycles.seed = 1
scene.render.resolution_x, scene.render.resolution_y = w, h
scene.render.resolution_percentage = 100
scene.view_settings.view_transform = "Standard"
scene.world = bpy.data.worlds.new("black")
scene.world.color = (0.0, 0.0, 0.0)
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.filepath = os.path.join(out, "cycles.exr")
bpy.ops.render.render(write_still=True)
bpy.ops.wm.usd_export(filepath=os.path.join(out, "scene.usda"), export_lights=True, export_cameras=True)
print("DONE", flush=True)
os._exit(0)
