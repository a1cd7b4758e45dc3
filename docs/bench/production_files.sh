#!/bin/bash
# The issue-28 figures of docs/benchmarks.md (python docs/bench/make_production_files.py writes
# the files): each file rendered as a process (open, first
# frame, PNG); main (9e43cdf, `git archive`) ran the same with PYTHONPATH at its tree; Blender
# 4.5 imported the OBJ in its own process (bpy.ops.wm.obj_import). Files: 100,000 nodes of one
# 12-triangle box, and the same triangles as one mesh) and a 1,310,720-triangle UV sphere
# written as OBJ (v, vn, f v//n) and GLB.
for n in one_100000 inst_100000 sphere.glb sphere.obj; do
  /usr/bin/time -f "now  $n %e s" lighteditor render /tmp/inst/$n.json -o /tmp/inst/$n.png --size 640x360 --samples 1
done
