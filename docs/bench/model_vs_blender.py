"""Opening a million-triangle GLB: lighteditor beside Blender 4.5's glTF import, in one run.

    python docs/bench/model_vs_blender.py [--triangles 1000000] [--repeats 3] [--bpy PYTHON]

Writes a UV sphere GLB with authored normals (lighteditor.bench_model.sphere_glb), then
alternates, ``--repeats`` times, a fresh ``lighteditor bench --model`` process (load,
first frame without shadows, the shadow BVH, the first frame with a shadow-casting light)
and a fresh Blender process importing the same file (``bpy.ops.import_scene.gltf``, timed
inside Blender around the import only). Prints one JSON line with the medians."""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BPY_SCRIPT = """
import sys, time
import bpy
bpy.ops.wm.read_factory_settings(use_empty=True)
t = time.perf_counter()
bpy.ops.import_scene.gltf(filepath=sys.argv[-1])
dt = time.perf_counter() - t
n = sum(len(o.data.polygons) for o in bpy.data.objects if o.type == "MESH")
print("BLENDER", dt * 1000.0, n, flush=True)
"""


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--triangles", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--bpy", default=os.environ.get("LIGHTEDITOR_BPY_PYTHON", str(ROOT / ".ci/bpy-venv/bin/python")))
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT))
    from lighteditor.bench.model import sphere_glb

    work = Path(tempfile.mkdtemp())
    model = sphere_glb(work / "sphere.glb", args.triangles)
    script = work / "import.py"
    script.write_text(BPY_SCRIPT)
    ours, blender = [], []
    for _ in range(args.repeats):
        out = subprocess.run([sys.executable, "-m", "lighteditor", "bench", "--model", str(model)], cwd=ROOT,
                             capture_output=True, text=True, check=True).stdout
        ours.append(json.loads(out.strip().splitlines()[-1]))
        r = subprocess.run([args.bpy, str(script), str(model)], capture_output=True, text=True)
        line = [x for x in r.stdout.splitlines() if x.startswith("BLENDER ")]   # bpy may crash on exit
        if not line:
            raise SystemExit(f"Blender printed no result: {r.stderr[-500:]}")
        blender.append(float(line[0].split()[1]))
    med = {k: statistics.median(r[k] for r in ours) for k in
           ("load_ms", "first_frame_ms", "open_ms", "bvh_ms", "first_shadow_frame_ms")}
    b = statistics.median(blender)
    print(json.dumps({"triangles": ours[0]["triangles"], "repeats": args.repeats, **{k: round(v, 1) for k, v in med.items()},
                      "blender_import_ms": round(b, 1), "open_over_blender": round(med["open_ms"] / b, 3),
                      "bvh_over_blender": round(med["bvh_ms"] / b, 3), "renderer": ours[0]["renderer"],
                      "runs": {"ours": ours, "blender_import_ms": blender}}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
