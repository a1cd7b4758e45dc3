"""View transforms (issue 42): what a view costs a frame. The encode pass alone (the float
image read, the view applied, 8 bits written) and the whole edit frame (a light nudged,
re-pack, draw, encode, ``ctx.finish()``), each view against standard side by side in one
process, rounds interleaved, medians; and each view's largest difference from OCIO's CPU
processor over that frame (the reference's radiance through it), in codes."""

from __future__ import annotations

import time

import numpy as np

from .. import reference as ref
from ..color import ViewSpec, resolve
from ..gpu.renderer import Renderer
from ..gpu.view_transform import ViewTextures
from ..scene.lights import Preset
from .frames import median, nudge

__all__ = ["VIEWS", "run_views"]

VIEWS = (("standard", "", ""), ("ACES 2.0 - SDR 100 nits (Rec.709)", "", "builtin"), ("AgX", "", "blender"),
         ("AgX", "AgX - Punchy", "blender"), ("Filmic", "", "blender"), ("Khronos PBR Neutral", "", "blender"))


def _with(preset: Preset, view, look, config) -> Preset:
    p = preset.copy()
    p.view, p.look, p.color_config = view, look, config
    return p


def run_views(ctx, preset: Preset, size=(640, 360), frames: int = 5, rounds: int = 5) -> list[dict]:
    """One row per view the configs here have: the encode pass's and the whole frame's median
    ms, their ratios to standard's, the 3D LUT edges OCIO's GLSL samples, and the largest
    difference in codes from the reference through OCIO's CPU processor."""
    r = Renderer(ctx)
    views = []
    for v, look, cfg in VIEWS:
        try:
            views.append((v, look, cfg, resolve(ViewSpec(v, look=look, config=cfg))))
        except Exception:  # noqa: BLE001 - a config that is not here (Blender's): not measured
            continue
    encode_ms = {k: [] for k in range(len(views))}
    frame_ms = {k: [] for k in range(len(views))}
    tex = r.draw_radiance(preset, size)
    fbo = ctx.framebuffer(color_attachments=[ctx.texture(size, 4)])
    stages = [None if view is None else ViewTextures(ctx, view) for *_, view in views]
    for rnd in range(rounds):
        order = list(range(len(views)))
        if rnd % 2:
            order.reverse()
        for k in order:
            for i in range(frames + 1):
                t0 = time.perf_counter()
                r._passes.encode(tex, 1.0, fbo, preset.encoding, view=stages[k])
                ctx.finish()
                if i:
                    encode_ms[k].append(1000 * (time.perf_counter() - t0))
            p = _with(preset, *views[k][:3])
            for i in range(frames + 1):
                t0 = time.perf_counter()
                nudge(p, i)
                r.mark_dirty()
                r.render_frame(p, size)
                ctx.finish()
                if i:
                    frame_ms[k].append(1000 * (time.perf_counter() - t0))
    rows = []
    base_e, base_f = median(encode_ms[0]), median(frame_ms[0])
    for k, (v, look, cfg, view) in enumerate(views):
        p = _with(preset, v, look, cfg)
        got = r.render_image(p, size).astype(int)
        want = ref.render_scene(p, *size)
        err = int(np.abs(got - want.image8.astype(int))[want.reliable].max())
        luts = [] if stages[k] is None else [t.edgeLen for t in stages[k].view.gpu_shader().get3DTextures()]
        rows.append({"view": v + (f" / {look}" if look else ""), "config": cfg or "-",
                     "encode_ms": round(median(encode_ms[k]), 3), "encode_ratio": round(median(encode_ms[k]) / base_e, 2),
                     "frame_ms": round(median(frame_ms[k]), 2), "frame_ratio": round(median(frame_ms[k]) / base_f, 2),
                     "lut_edges": luts, "max_codes_vs_reference": err})
    for s in stages:
        if s is not None:
            s.release()
    fbo.release()
    return rows
