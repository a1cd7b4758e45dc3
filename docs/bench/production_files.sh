#!/bin/bash
# The issue-28 figures of docs/benchmarks.md (python docs/bench/make_production_files.py writes
# the files into /tmp/inst): each file rendered as a process (open, first frame, PNG) by this
# tree; main's tree (git archive MAIN | tar -x -C /tmp/main_tree) run from /tmp so that its
# tree is what Python imports; Blender 4.5 importing the OBJ in its own process
# (bpy.ops.wm.obj_import, .ci/bpy-venv). Five rounds, each file once a round, side by side.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
cat > /tmp/inst/bl_obj.py <<'PY'
import sys, time
t = time.perf_counter()
import bpy
bpy.ops.wm.read_factory_settings(use_empty=True)
t1 = time.perf_counter()
bpy.ops.wm.obj_import(filepath=sys.argv[-1])
print(f"BLENDER import {time.perf_counter() - t1:.2f} s (startup {t1 - t:.2f} s)", flush=True)
PY
render() { /usr/bin/time -f "$1 %e s %M KB" lighteditor render "/tmp/inst/$2.json" -o "/tmp/inst/$2.png" --size 640x360 --samples 1 2>&1 | grep -v wrote; }
for r in 1 2 3 4 5; do
  render "now obj" sphere.obj
  render "now glb" sphere.glb
  (cd /tmp && PYTHONPATH=/tmp/main_tree /usr/bin/time -f "main obj %e s %M KB" python -c "import sys, lighteditor; assert lighteditor.__file__.startswith('/tmp/main_tree'); from lighteditor.cli import main; sys.argv=['lighteditor']+sys.argv[1:]; sys.exit(main())" render /tmp/inst/sphere.obj.json -o /tmp/inst/main.png --size 640x360 --samples 1 2>&1 | grep -v wrote)
  /usr/bin/time -f "blender obj %e s %M KB" .ci/bpy-venv/bin/python /tmp/inst/bl_obj.py /tmp/inst/sphere.obj 2>&1 | grep -E "BLENDER|blender"
done
for n in inst_100000 one_100000 quad_1000000 box_1000000; do render "now $n" $n; done
