#!/bin/bash
# The issue-28 figures of docs/benchmarks.md: each file rendered as a process (open, first
# frame, PNG), main (9e43cdf, from `git archive` into $MAIN) beside this tree, and Blender
# 4.5's OBJ import as a process. The files: /tmp/inst/make.py (100,000 nodes of one
# 12-triangle box, and the same triangles as one mesh) and a 1,310,720-triangle UV sphere
# written as OBJ (v, vn, f v//n) and GLB.
for n in one_100000 inst_100000 sphere.glb sphere.obj; do
  /usr/bin/time -f "now  $n %e s" lighteditor render /tmp/inst/$n.json -o /tmp/inst/$n.png --size 640x360 --samples 1
done
