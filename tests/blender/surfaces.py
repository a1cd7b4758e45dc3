"""Run by tests/test_blender_surfaces.py in Blender's Python: glTF files as Blender's exporter
writes them, for the surface tests. argv: OUT_DIR. Prints one JSON line: the files written."""

import json
import sys
from pathlib import Path

import bpy

out = Path(sys.argv[-1])
out.mkdir(parents=True, exist_ok=True)
TILT = (0.70, 0.38, 0.92)            # the normal map's constant texel (a tilted normal)


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def plane(name, turn=False):
    bpy.ops.mesh.primitive_plane_add(size=2.0)
    ob = bpy.context.active_object
    ob.name = name
    if turn:                          # the UVs turned a quarter about their centre
        for loop in ob.data.uv_layers.active.data:
            u, v = loop.uv
            loop.uv = (1.0 - v, u)
    return ob


def material(ob, name, normal=False, emission=None, culling=True):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    mat.use_backface_culling = culling
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (0.6, 0.6, 0.6, 1.0)
    bsdf.inputs["Metallic"].default_value = 0.0
    bsdf.inputs["Roughness"].default_value = 0.5
    if normal:
        img = bpy.data.images.new("tilt", 4, 4)
        img.colorspace_settings.name = "Non-Color"
        img.pixels = [*TILT, 1.0] * 16
        img.filepath_raw = str(out / "tilt.png")
        img.file_format = "PNG"
        img.save()
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = img
        nm = nodes.new("ShaderNodeNormalMap")
        links.new(tex.outputs["Color"], nm.inputs["Color"])
        links.new(nm.outputs["Normal"], bsdf.inputs["Normal"])
    if emission is not None:
        bsdf.inputs["Emission Color"].default_value = (*emission[:3], 1.0)
        bsdf.inputs["Emission Strength"].default_value = emission[3]
    ob.data.materials.append(mat)


def export(name, tangents=False):
    path = out / f"{name}.glb"
    bpy.ops.export_scene.gltf(filepath=str(path), export_format="GLB", export_tangents=tangents,
                              export_lights=False, export_cameras=False)
    return str(path)


files = {}
for turn in (False, True):
    for tangents in (True, False):
        reset()
        ob = plane("sheet", turn)
        material(ob, "mapped", normal=True)
        files[f"normal_t{int(tangents)}_r{int(turn)}"] = export(f"normal_t{int(tangents)}_r{int(turn)}", tangents)
reset()
material(plane("glow"), "glow", emission=(0.8, 0.4, 0.1, 2.0))
files["emissive"] = export("emissive")
reset()
material(plane("one"), "one", culling=True)
files["one_sided"] = export("one_sided")
reset()
material(plane("two"), "two", culling=False)
files["two_sided"] = export("two_sided")
print("FILES " + json.dumps(files), flush=True)
