"""Dragging one light: each frame moves it a step along a small circle, then does what the
editor does for that edit (relight or re-render, encode, ``ctx.finish()``)."""

from __future__ import annotations

import math
import time

from ..gpu.renderer import Renderer, read_rgb8
from ..scene.lights import Preset
from .scenes import drag_light_index

__all__ = ['drag_step', 'run_drag']


def drag_step(preset: Preset, index: int, frame: int, start) -> None:
    """Light ``index`` at frame ``frame`` of a gizmo drag: a small circle (radius 0.4 world
    units, 64 frames a turn) around where it started."""
    a = 2.0 * math.pi * frame / 64.0
    x0, y0, z0 = start
    preset.lights[index].position = (x0 + 0.4 * math.sin(a), y0, z0 + 0.4 * (1.0 - math.cos(a)))


def run_drag(renderer: Renderer, preset: Preset, size, frames: int = 30, light: int | None = None,
             samples: int = 1):
    """Time ``frames`` drag frames of one light: each moves it a step, then does what the
    editor does for that edit (relight or re-render, encode, ``ctx.finish()``). The preset is
    opened first (one untimed frame). Returns (first frame ms, per-frame ms list, the last
    frame's RGB image, the preset as it was for that frame)."""
    preset = preset.copy()
    index = drag_light_index(preset, light)
    start = tuple(preset.lights[index].position)
    out = renderer.offscreen_target(size)

    def frame():
        renderer.clock.begin()
        if samples > 1:
            renderer.draw_samples(preset, size, samples)
        else:
            renderer.draw_edit(preset, size, {index})      # the editor's commands say which light
        renderer.encode_to(out, preset.encoding, exposure_ev=preset.exposure_ev)
        renderer.finish()
        renderer.clock.end()

    frame()                                    # the preset as opened
    times = []
    for i in range(frames + 1):
        t0 = time.perf_counter()
        drag_step(preset, index, i + 1, start)
        frame()
        times.append(time.perf_counter() - t0)
    return 1000 * times[0], [1000 * t for t in times[1:]], read_rgb8(out), preset
