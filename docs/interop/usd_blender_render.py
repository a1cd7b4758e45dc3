import bpy, sys
# Blender renders a USD stage (Cycles, CPU, 32 samples, Standard view) for docs/interop.md:
#   .ci/bpy-venv/bin/python docs/interop/usd_blender_render.py STAGE.usda OUT.png
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.usd_import(filepath=sys.argv[-2])
sc = bpy.context.scene
cams = [o for o in bpy.data.objects if o.type == 'CAMERA']
sc.camera = cams[0]
sc.render.engine = 'CYCLES'
sc.cycles.device = 'CPU'
sc.cycles.samples = 32
sc.render.resolution_x, sc.render.resolution_y = 640, 360
sc.view_settings.view_transform = 'Standard'
sc.render.filepath = sys.argv[-1]
bpy.ops.render.render(write_still=True)
print("RENDERED", flush=True)
import os; os._exit(0)
