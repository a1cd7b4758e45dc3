#!/bin/bash
# Issue 42's figure of docs/benchmarks.md ("View transforms"): the shipped three_lights preset at
# +1.5 EV (its floor clips in standard) at 640x360, every view of OCIO's built-in config and of
# Blender's (where .ci/bpy-venv or a Blender install has it) against standard, side by side in
# one process (lighteditor/bench/views.py): the encode pass alone and the whole edit frame
# (a light nudged, re-pack, draw, encode, ctx.finish()), 5 rounds of 5, the order turned each
# round; medians and ratios; the 3D LUT edges OCIO's GLSL samples; the largest difference from
# the reference through OCIO's CPU processor, in codes. llvmpipe here.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
import json

import lighteditor as le
from lighteditor.api.rendering import _context
from lighteditor.bench.views import run_views

ctx = _context()
print("renderer:", ctx.info["GL_RENDERER"])
preset = le.load("presets/three_lights.json")
preset.exposure_ev = 1.5
for row in run_views(ctx, preset):
    print(json.dumps(row))
PY
