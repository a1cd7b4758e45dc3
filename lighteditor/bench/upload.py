"""What it costs the CPU to get edited lights to the GPU: our packing against the seed design's
setting of every field by name."""

from __future__ import annotations

import time

from ..gpu.renderer import Renderer
from .frames import median, nudge
from .scenes import generated_scene

__all__ = ['run_upload_cost']


def run_upload_cost(ctx, n: int = 100, repeats: int = 50) -> dict[str, float]:
    """CPU milliseconds to get n edited lights to the GPU: our pack + one write per array
    (exact and culled: the latter with its light lists) against the seed design's
    setting of every field by name."""
    preset = generated_scene(n)
    out = {}
    for strategy in ("exact", "culled"):
        r = Renderer(ctx, strategy)
        r.render_frame(preset, (64, 36))
        r._aspect = 64 / 36
        ts = []
        for i in range(repeats):
            nudge(preset, i)
            t0 = time.perf_counter()
            r.mark_dirty()
            r._update(preset)
            ts.append(time.perf_counter() - t0)
        out[strategy] = 1000 * median(ts)
    seed = Renderer(ctx, "seed")._seed_renderer()
    prog = seed.program(n)
    ts = []
    for i in range(repeats):
        nudge(preset, i)
        t0 = time.perf_counter()
        seed.set_uniforms(prog, preset)
        ts.append(time.perf_counter() - t0)
    out["seed"] = 1000 * median(ts)
    return out
