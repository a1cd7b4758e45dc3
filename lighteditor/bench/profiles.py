"""What an IES profile costs (issue 32): a preset timed with its profiles and again with
them cleared (the same lights, unshaped), round by round side by side in one process, as
medians; with the culled strategy, how many lights each piece still evaluates in both (the
profile never exceeds 1, so the bound holds and culling still skips)."""

from __future__ import annotations

import numpy as np

from ..gpu.renderer import Renderer
from ..io.ies.lights import attach_profiles
from ..scene.lights import Preset

__all__ = ["unprofiled", "run_profiles"]


def unprofiled(preset: Preset) -> Preset:
    """A copy with every light's profile cleared (a profiled point light's direction unused)."""
    out = preset.copy()
    for x in out.lights:
        if getattr(x, "ies", None):
            x.ies, x.profile, x.ies_rotation_deg = None, None, 0.0
    return out


def _per_piece(r: Renderer) -> float | None:
    if r.lists is None:
        return None
    counts = r.lists.counts()
    return float(counts[counts > 0].mean()) if (counts > 0).any() else 0.0


def run_profiles(renderer: Renderer, preset: Preset, size, frames: int = 10, repeats: int = 5) -> dict:
    """Median ms per edit frame with and without the profiles (``repeats`` rounds of
    ``frames``, alternating which goes first), their ratio per round, and the lights
    evaluated per piece."""
    from .frames import median, time_frames

    attach_profiles(preset)
    shaped = sum(1 for x in preset.lights if getattr(x, "profile", None) is not None)
    if not shaped:
        raise ValueError("the preset has no light with an IES profile")
    plain = unprofiled(preset)
    rounds = {"profiled": [], "unprofiled": []}
    pieces = {}
    for k in range(repeats):
        order = (("profiled", preset), ("unprofiled", plain))
        for name, p in (order if k % 2 == 0 else order[::-1]):
            rounds[name].append(1000.0 * median(time_frames(renderer, p, size, frames, warmup=1)))
            pieces[name] = _per_piece(renderer)
    ratios = [a / b for a, b in zip(rounds["profiled"], rounds["unprofiled"])]
    return {"profiled_ms": round(median(rounds["profiled"]), 3), "unprofiled_ms": round(median(rounds["unprofiled"]), 3),
            "ratio_median": round(median(ratios), 3), "ratio_rounds": [round(x, 3) for x in ratios],
            "ratio_max": round(float(np.max(ratios)), 3),
            "lights": len(preset.lights), "profiled_lights": shaped,
            "lights_per_piece": {k: (None if v is None else round(v, 2)) for k, v in pieces.items()}}
