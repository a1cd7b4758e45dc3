"""Run by Blender's Python (tests/test_blender_exr.py): load an EXR of ours as an image,
list the passes Blender finds in it, and composite its Combined pass (our beauty) into a
32-bit EXR of the given size. Prints one RESULT line before exiting (bpy may crash on
exit after its work is done)."""

import json
import sys

import bpy

src, dst, w, h = sys.argv[-4], sys.argv[-3], int(sys.argv[-2]), int(sys.argv[-1])
img = bpy.data.images.load(src)
sc = bpy.context.scene
sc.render.engine = "BLENDER_WORKBENCH"
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = w, h, 100
sc.render.use_compositing = True
sc.render.image_settings.file_format = "OPEN_EXR"
sc.render.image_settings.color_depth = "32"
sc.render.filepath = dst
sc.use_nodes = True
nt = sc.node_tree
for n in list(nt.nodes):
    nt.nodes.remove(n)
node = nt.nodes.new("CompositorNodeImage")
node.image = img
comp = nt.nodes.new("CompositorNodeComposite")
nt.links.new(node.outputs["Combined"], comp.inputs[0])
outputs = [o.name for o in node.outputs]
bpy.ops.render.render(write_still=True)
print("RESULT " + json.dumps({"type": img.type, "outputs": outputs}), flush=True)
