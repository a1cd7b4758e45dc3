"""What the Cycles harnesses (spot_cycles.py, area_cycles.py) share, run by Blender's Python:
a Diffuse BSDF material, a camera, and Cycles set to direct light only (CPU, no bounces, no
denoising, a narrow pixel filter, Standard view, a black world, 32-bit linear EXR)."""

import math

import bpy


def diffuse_material(name: str, colour=(0.8, 0.8, 0.8)):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    bsdf.inputs["Color"].default_value = (*colour, 1.0)
    outp = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(bsdf.outputs["BSDF"], outp.inputs["Surface"])
    return mat


def add_camera(scene, lens: float, location, rotation_deg) -> None:
    cam = bpy.data.cameras.new("camera")
    cam.lens = lens
    camera = bpy.data.objects.new("camera", cam)
    camera.location = location
    camera.rotation_euler = tuple(math.radians(a) for a in rotation_deg)
    scene.collection.objects.link(camera)
    scene.camera = camera


def direct_light_only(scene, w: int, h: int, samples: int) -> None:
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 0
    scene.cycles.filter_width = 0.01
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    scene.world = bpy.data.worlds.new("black")
    scene.world.color = (0.0, 0.0, 0.0)
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"


def add_light(scene, name, kind, loc, rot=(0.0, 0.0, 0.0), **kw):
    """A light of ``kind`` ("AREA", "POINT", "SPOT", "SUN") with ``kw`` set on its data, shadows
    and Blender's soft falloff off (USD has no such flag), placed and linked into ``scene``."""
    data = bpy.data.lights.new(name, kind)
    for k, v in kw.items():
        setattr(data, k, v)
    data.use_shadow = False
    if hasattr(data, "use_soft_falloff"):
        data.use_soft_falloff = False
    obj = bpy.data.objects.new(name, data)
    obj.location = loc
    obj.rotation_euler = tuple(math.radians(a) for a in rot)
    scene.collection.objects.link(obj)
    return obj


def floor_and_box(box_location, box_turn_deg: float):
    """Blender's empty scene with a floor (10 x 10 at z = 0) and a unit box on it, both one
    Diffuse BSDF; returns the scene."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    mat = diffuse_material("diffuse")
    bpy.ops.mesh.primitive_plane_add(size=10.0, location=(0.0, 0.0, 0.0))
    bpy.context.active_object.data.materials.append(mat)
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=box_location, rotation=(0.0, 0.0, math.radians(box_turn_deg)))
    bpy.context.active_object.data.materials.append(mat)
    return bpy.context.scene
