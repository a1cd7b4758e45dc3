#!/bin/bash
# Issue 41's culling figure of docs/benchmarks.md: 40 lights with a size (rects, disks, spheres,
# tubes and spots with a radius, a few W each, a lamp's) scattered over an 80 x 80 part of the
# plane under an ambient fill, seen from above at 640x360: the exact strategy (every light at
# every pixel) against the culled one (per-piece lists, gpu/area_bounds.py), edit frames timed
# side by side in one process (bench's time_frames: a light nudged, re-pack, cull, upload, draw,
# encode, ctx.finish()), 5 rounds of 4, the order turned each round; medians and the ratio; the
# lights a visible piece shades (mean, most); the culled image's largest difference from the
# exact one in 8-bit steps. llvmpipe here.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
import json
import statistics

import numpy as np

import lighteditor as le
from lighteditor.api.rendering import _context
from lighteditor.bench import time_frames
from lighteditor.gpu.renderer import Renderer
from lighteditor.scene.lights import AmbientLight, Camera, Preset, SpotLight

ctx = _context()
size, frames, rounds, n = (640, 360), 4, 5, 40
rng = np.random.default_rng(1)
lights = [AmbientLight(intensity=0.1)]
for i in range(n):
    x, z = rng.uniform(-40, 40, 2)
    lights.append([le.RectLight(position=(x, 1.0, z), direction=(0.2, -1, 0), width=1.0, height=0.5, intensity=3.0),
                   le.DiskLight(position=(x, 0.8, z), radius=0.4, intensity=3.0),
                   le.SphereLight(position=(x, 0.7, z), radius=0.2, intensity=3.0),
                   le.TubeLight(position=(x, 0.6, z), direction=(1, 0, 0), length=1.0, radius=0.05, intensity=3.0),
                   SpotLight(position=(x, 1.2, z), direction=(0, -1, 0.2), radius=0.2, intensity=3.0,
                             outer_cone_deg=60, inner_cone_deg=40)][i % 5])
for spec in (True, False):
    p = Preset(scene="plane", lights=lights, camera=Camera(position=(0, 30, 34), target=(0, 0, -4)))
    if not spec:
        p.material.specular = (0.0, 0.0, 0.0)
    renderers = {s: Renderer(ctx, s) for s in ("exact", "culled")}
    times = {s: [] for s in renderers}
    for k in range(rounds):
        for s in (list(renderers) if k % 2 == 0 else list(reversed(renderers))):
            times[s].append(statistics.median(time_frames(renderers[s], p, size, frames)))
    images = {s: r.render_image(p, size) for s, r in renderers.items()}
    culled = renderers["culled"]
    kept = culled.lists.keep_area.sum(axis=1)[culled.visible]
    base = statistics.median(times["exact"])
    for s in renderers:
        ms = statistics.median(times[s])
        row = {"strategy": s, "specular": spec, "lights": n, "ms": round(1000 * ms, 1),
               "ratio_to_exact": round(ms / base, 2),
               "ratio_rounds": [round(a / b, 2) for a, b in zip(times[s], times["exact"])]}
        if s == "culled":
            row.update({"lights_per_piece_mean": round(float(kept.mean()), 2), "lights_per_piece_max": int(kept.max()),
                        "max_diff_from_exact_steps": int(np.abs(images[s].astype(int)
                                                                 - images["exact"].astype(int)).max())})
        row.update({"size": list(size), "renderer": ctx.info["GL_RENDERER"]})
        print(json.dumps(row))
PY
