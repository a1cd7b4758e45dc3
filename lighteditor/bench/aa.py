"""Anti-aliasing: the shipped jittered passes against hardware MSAA with as many samples, frame
time and the error at object outlines."""

from __future__ import annotations

import time

import numpy as np

from .. import reference as ref
from ..gpu.renderer import Renderer, read_rgb8
from ..scene.lights import Preset
from .frames import median, nudge

__all__ = ['run_aa']


def run_aa(ctx, preset: Preset, size=(640, 360), frames: int = 5, repeats: int = 3) -> list[dict]:
    """Frame time and outline quality of the shipped anti-aliasing (the mean of N jittered
    passes) against hardware MSAA with N samples (draw into a multisampled float target,
    resolve). Quality: the mean error in steps at object outlines against the reference
    averaged over N samples; MSAA's coverage cannot see the impostor spheres' outlines
    (their fragments are discarded whole), so it measures what MSAA would give here."""
    r = Renderer(ctx)
    rows = []
    for n in (1, 4, 8):
        expected = ref.render_scene(preset, *size, samples=n) if n > 1 else ref.render_scene(preset, *size)
        outline = ref._edges(ref.primary_hits(preset, ref.Geometry.of(preset), *size).obj[..., None])
        plans = [("jittered passes", n)] + ([("hardware MSAA", n)] if 1 < n <= ctx.max_samples else [])
        times = {p: [] for p in plans}
        images = {}
        for _ in range(repeats):
            for plan in plans:
                for i in range(frames + 1):
                    t0 = time.perf_counter()
                    nudge(preset, i)
                    r.mark_dirty()
                    fbo = (_msaa_frame(r, preset, size, n) if plan[0] == "hardware MSAA"
                           else r.render_frame(preset, size, n))
                    r.finish()
                    if i:
                        times[plan].append(time.perf_counter() - t0)
                images[plan] = read_rgb8(fbo)
        for plan in plans:
            diff = np.abs(images[plan].astype(int) - expected.image8.astype(int)).max(axis=2)
            rows.append({"method": plan[0], "samples": n, "ms": 1000 * median(times[plan]),
                         "outline_mean_steps": float(diff[outline].mean()),
                         "outline_max_steps": int(diff[outline].max())})
    return rows


def _msaa_frame(r: Renderer, preset: Preset, size, samples: int):
    """One frame through a multisampled float target (measurement only)."""
    key = (size, samples)
    if getattr(r, "_msaa_key", None) != key:
        colour = r.ctx.renderbuffer(size, 4, samples=samples, dtype="f4")
        depth = r.ctx.depth_renderbuffer(size, samples=samples)
        r._msaa = r.ctx.framebuffer(color_attachments=[colour], depth_attachment=depth)
        r._msaa_key = key
    tex, _, single = r._radiance_target(size)
    r._aspect = size[0] / size[1]
    r.draw_pass(preset, r._update(preset), size, r._msaa, tex)     # the usual pass, multisampled
    r.ctx.copy_framebuffer(single, r._msaa)                         # resolve into the float target
    out = r.offscreen_target(size)
    r.encode_to(out, preset.encoding, exposure_ev=preset.exposure_ev)
    return out
