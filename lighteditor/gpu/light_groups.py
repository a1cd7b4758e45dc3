"""Render passes per light group (lighteditor/scene/groups.py), for compositing: each
group's linear contribution as its own image, the background as one more, and the beauty
as their sum (so the layers add up to it to float32 rounding, by construction).

Each group is one culled pass of only its lights (the renderer's per-light lists and
bounds, kept between the passes), not a full render: a group of 12 of 100 lights shades
about an eighth of the work. Culling drops at most the budget's worth in each pass, and
the drops add up in the beauty, so each pass gets ``budget / groups``: in sRGB the
linear size of one 8-bit step only grows with the level, so a pass's share of a step at
its own (lower) level is at most that share at the beauty's, and the beauty stays within
the budget as a whole render does. The background pass draws no light: 0 on geometry,
the background colour elsewhere. A model that emits (io/surface.py) gets one more pass,
``emission``: its emission alone, no light, on black; the other passes leave it out. Passes are unclamped linear radiance (with several
samples, the plain mean), the exposure not applied (a compositor's to choose)."""

from __future__ import annotations

import numpy as np

from ..scene.groups import light_groups
from ..scene.lights import Preset

BEAUTY, BACKGROUND, EMISSION = "beauty", "background", "emission"


def emits(renderer, preset: Preset) -> bool:
    """Whether the preset's model emits light where it is drawn (its own colours on)."""
    from .surfaces import surface_flags

    if preset.scene != "model":
        return False
    parts = renderer.scene_parts(preset)
    return bool(surface_flags(preset, parts)[1] and parts.mesh.surface.emission)


def group_presets(preset: Preset) -> dict[str, Preset]:
    """Per group (in order), the preset holding only that group's lights on a black
    background; then ``BACKGROUND``: no light, the preset's background."""
    out = {}
    for name, indices in light_groups(preset.lights).items():
        one = _shallow(preset)
        one.lights = [preset.lights[i] for i in indices]
        one.background = (0.0, 0.0, 0.0)
        out[name] = one
    bg = _shallow(preset)
    bg.lights = []
    out[BACKGROUND] = bg
    return out


def _shallow(preset: Preset) -> Preset:
    import copy

    return copy.copy(preset)        # the lights are not changed: a list of its own is enough


def render_passes(renderer, preset: Preset, size: tuple[int, int], samples: int = 1) -> dict[str, np.ndarray]:
    """``{"beauty": ..., <group>: ..., "background": ..., ["emission": ...]}``, each (H, W, 3) float32 linear
    radiance, top row first; the beauty is the float64 sum of the others, rounded once."""
    parts = group_presets(preset)
    budget = renderer.budget
    renderer.budget = budget / max(1, len(parts) - 1)
    out: dict[str, np.ndarray] = {}
    try:
        renderer.emission = False
        for name, one in parts.items():
            renderer.mark_dirty()
            out[name] = renderer.render_float(one, size, samples, clamp=False)
        if emits(renderer, preset):         # the model's emission: a pass of its own, no light
            glow = _shallow(preset)
            glow.lights, glow.background = [], (0.0, 0.0, 0.0)
            renderer.emission = True
            renderer.mark_dirty()
            out[EMISSION] = renderer.render_float(glow, size, samples, clamp=False)
    finally:
        renderer.emission = True
        renderer.budget = budget
        renderer.mark_dirty()
    total = np.zeros(out[BACKGROUND].shape, np.float64)
    for image in out.values():
        total += image
    return {BEAUTY: total.astype(np.float32), **out}
