"""Timing frames as the editor draws them after an edit: one light nudged by a hair (or the camera),
then re-pack, upload, draw, encode, ``ctx.finish()``, on a wall clock; medians."""

from __future__ import annotations

import time

import numpy as np

from ..gpu.renderer import Renderer
from ..scene.lights import Preset

__all__ = ['median', 'nudge', 'nudge_camera', 'side_by_side', 'time_frames']


def nudge(preset: Preset, frame: int) -> None:
    """An edit that changes one light (alternately up and down by a hair), as a slider does."""
    if preset.lights:
        light = preset.lights[frame % len(preset.lights)]
        light.intensity = light.intensity * (1.0 + (1e-7 if frame % 2 else -1e-7))


def nudge_camera(preset: Preset, frame: int) -> None:
    """A camera move (a hair sideways, alternately): every view-dependent result is new."""
    c = preset.camera
    c.position = (c.position[0] + (1e-4 if frame % 2 else -1e-4), c.position[1], c.position[2])


def time_frames(renderer: Renderer, preset: Preset, size, frames: int, warmup: int = 1,
                samples: int = 1, edit=nudge) -> list[float]:
    """Wall-clock seconds of ``frames`` edit frames (after ``warmup`` untimed ones); ``edit``
    changes the preset before each (default: one light's intensity by a hair). Each frame is
    opened and closed on the renderer's pass clock (gpu/timing.py: nothing unless it is on)."""
    preset = preset.copy()
    times = []
    for i in range(warmup + frames):
        t0 = time.perf_counter()
        renderer.clock.begin()
        edit(preset, i)
        renderer.mark_dirty()
        renderer.render_frame(preset, size, samples)
        renderer.finish()
        renderer.clock.end()
        if i >= warmup:
            times.append(time.perf_counter() - t0)
    return times


def side_by_side(renderers: dict, presets: dict, size, frames: int, rounds: int) -> dict:
    """Per key of ``presets``, the median edit frame (time_frames) of each of ``rounds`` rounds,
    every key once a round, the order turned each round (drift and warm caches fall on all)."""
    times = {k: [] for k in presets}
    for r in range(rounds):
        for k in (list(presets) if r % 2 == 0 else list(reversed(presets))):
            times[k].append(median(time_frames(renderers[k], presets[k], size, frames)))
    return times


def median(values) -> float:
    return float(np.median(np.asarray(values))) if len(values) else float("nan")
