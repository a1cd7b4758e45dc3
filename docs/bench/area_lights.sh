#!/bin/bash
# Issue 41's figure of docs/benchmarks.md: the frame cost of each light with a size against a
# point light of the same intensity at the same place (inverse square), on the showcase at
# 640x360 with an ambient fill: edit frames (bench's time_frames: the light nudged, re-pack,
# upload, draw, encode, ctx.finish()), rounds side by side in one process, the order turned
# each round; medians and the ratio to the point light, with the material's specular (s = 32)
# and Lambert only (the area lights' specular compiled out); and each type's largest difference
# from the float64 reference (reference/area_lights.py) over a 48x36 plane image, relative to
# the value. llvmpipe here.
# With `shininess` (docs/bench/shininess.txt): what a non-integer shininess costs (its bracket:
# the moments tau_lo .. tau_(lo+5) and the Markov-Krein rules, shaders/include/area.glsl) against
# the integer beside it, for the rect and the sphere: s = 8, 7.5, 32, 31.5, the ratio to s = 8.
# With light names (`rect`, `disk`, ...): those lights only, beside the point light (to time one
# light against a tree whose shader has a piece taken out: PYTHONPATH=TREE bash area_lights.sh rect).
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - "$@" <<'PY'
import copy
import json
import statistics
import sys

import numpy as np

import lighteditor as le
from lighteditor.api.rendering import _context
from lighteditor.bench.frames import side_by_side
from lighteditor.gpu.renderer import Renderer
from lighteditor.reference.area_lights import area_light
from lighteditor.reference.plane import _hit_plane, pixel_rays
from lighteditor.scene.lights import AmbientLight, Attenuation, Camera, PointLight, Preset, SpotLight

ctx = _context()
size, frames, rounds = (640, 360), 4, 5
at = (0.5, 2.2, 1.0)
lights = {
    "point": PointLight(position=at, intensity=3.0, attenuation=Attenuation(1e-9, 0.0, 1.0)),
    "rect": le.RectLight(position=at, direction=(0, -1, -0.3), width=1.5, height=0.8, intensity=3.0),
    "disk": le.DiskLight(position=at, direction=(0, -1, -0.3), radius=0.6, intensity=3.0),
    "sphere": le.SphereLight(position=at, radius=0.4, intensity=3.0),
    "tube": le.TubeLight(position=at, direction=(1, 0, 0.3), length=1.5, radius=0.08, intensity=3.0),
    "spot r": SpotLight(position=at, direction=(0, -1, -0.3), radius=0.4, inner_cone_deg=50, outer_cone_deg=80,
                        cone_falloff="smooth", intensity=3.0),
}
if sys.argv[1:] == ["shininess"]:
    for name in ("rect", "sphere"):
        presets = {}
        for s in (8.0, 7.5, 32.0, 31.5):
            presets[s] = Preset(scene="showcase", lights=[AmbientLight(), copy.deepcopy(lights[name])])
            presets[s].material.shininess = s
        times = side_by_side({s: Renderer(ctx, "exact") for s in presets}, presets, size, frames, rounds)
        base = statistics.median(times[8.0])
        for s in presets:
            ms = statistics.median(times[s])
            print(json.dumps({"light": name, "shininess": s, "ms": round(1000 * ms, 1), "ratio_to_s8": round(ms / base, 2),
                              "ratio_rounds": [round(a / b, 2) for a, b in zip(times[s], times[8.0])],
                              "size": list(size), "renderer": ctx.info["GL_RENDERER"]}))
    sys.exit(0)
if sys.argv[1:]:
    unknown = [a for a in sys.argv[1:] if a not in lights]
    if unknown:
        sys.exit(f"area_lights.sh: no light {unknown[0]!r} (the lights: {', '.join(lights)}; or `shininess`)")
    lights = {n: lights[n] for n in ["point"] + [a for a in sys.argv[1:] if a != "point"]}
for spec in (True, False):
    presets = {}
    for name, light in lights.items():
        p = Preset(scene="showcase", lights=[AmbientLight(), copy.deepcopy(light)])
        if not spec:
            p.material.specular = (0.0, 0.0, 0.0)
        presets[name] = p
    times = side_by_side({n: Renderer(ctx, "exact") for n in presets}, presets, size, frames, rounds)
    base = statistics.median(times["point"])
    for n in presets:
        ms = statistics.median(times[n])
        ratios = [round(a / b, 2) for a, b in zip(times[n], times["point"])]
        row = {"light": n, "specular": spec, "ms": round(1000 * ms, 1), "ratio_to_point": round(ms / base, 2),
               "ratio_rounds": ratios}
        if n != "point" and spec:
            plane = Preset(scene="plane", lights=[copy.deepcopy(lights[n])], background=(0, 0, 0),
                           camera=Camera(position=(0.0, 4.0, 6.0), target=(0.0, 0.0, 0.0)))
            img = le.render_linear(plane, (48, 36), samples=1).astype(np.float64)
            P, ok = _hit_plane(plane, pixel_rays(plane, 48, 36))
            idx = np.flatnonzero(ok.reshape(-1))[::4]
            Pp = P.reshape(-1, 3)[idx]
            N = np.tile([0.0, 1.0, 0.0], (len(Pp), 1))
            V = np.asarray(plane.camera.position) - Pp
            V /= np.linalg.norm(V, axis=1, keepdims=True)
            m = plane.material
            ref = area_light(plane.lights[0], Pp, N, V, m.diffuse, np.asarray(m.specular), m.shininess)
            err = np.abs(img.reshape(-1, 3)[idx] - ref).max(axis=1) / np.maximum(ref.max(axis=1), 0.02)
            row["max_rel_error"] = float(f"{err.max():.2e}")
        row.update({"size": list(size), "renderer": ctx.info["GL_RENDERER"]})
        print(json.dumps(row))
PY
