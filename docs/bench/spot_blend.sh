#!/bin/bash
# Issue 41's figure of docs/benchmarks.md: what Blender's smooth spot edge costs. Each preset's
# spots timed with the seed's linear edge and with the smooth one (the same lights otherwise),
# alternating which goes first, rounds side by side in one process: medians of edit frames
# (bench's time_frames: one light nudged, re-pack, upload, draw, encode, ctx.finish()), the
# ratio per round, and the lights culling evaluates per piece for both. 640x360, llvmpipe.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
import json
import statistics

import lighteditor as le
from lighteditor.api.rendering import _context
from lighteditor.bench import time_frames
from lighteditor.gpu.renderer import Renderer

ctx = _context()
size, frames, rounds = (640, 360), 8, 7
for name in ("spot_stage", "hundred_short", "many_lights"):
    for strategy in ("culled", "exact"):
        base = le.load(le.shipped_preset(name))
        presets = {}
        for edge in ("linear", "smooth"):
            p = base.copy()
            for x in p.lights:
                if x.type == "spot":
                    x.cone_falloff = edge
            presets[edge] = p
        renderers = {e: Renderer(ctx, strategy) for e in presets}
        times = {e: [] for e in presets}
        ratios = []
        for k in range(rounds):
            order = ("linear", "smooth") if k % 2 == 0 else ("smooth", "linear")
            got = {e: statistics.median(time_frames(renderers[e], presets[e], size, frames)) for e in order}
            for e in got:
                times[e].append(got[e])
            ratios.append(round(got["smooth"] / got["linear"], 3))
        per_piece = {}
        for e, r in renderers.items():
            per_piece[e] = None if r.lists is None else round(float(r.lists.counts().mean()), 2)
        print(json.dumps({"preset": name, "strategy": strategy, "spots": sum(x.type == "spot" for x in base.lights),
                          "lights": len(base.lights),
                          "linear_ms": round(1000 * statistics.median(times["linear"]), 2),
                          "smooth_ms": round(1000 * statistics.median(times["smooth"]), 2),
                          "ratio_median": statistics.median(ratios), "ratio_rounds": ratios,
                          "lights_per_piece": per_piece, "size": list(size),
                          "renderer": ctx.info["GL_RENDERER"]}))
PY
