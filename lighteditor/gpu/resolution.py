"""Adaptive resolution while the view moves: the resolution scale that holds a frame budget,
picked from what the last full frames cost per pixel. No GL; the editor and ``bench
--orbit`` use it, and the encode pass upscales (gpu/passes.py). At rest the caller draws
at scale 1, which is exactly ``render_image``."""

from __future__ import annotations

import math

__all__ = ["MIN_SCALE", "ResolutionScaler", "scaled_size"]

MIN_SCALE = 0.25
STEP = 1.0 / 16.0        # scales are multiples of this: fewer target sizes to allocate


def scaled_size(size: tuple[int, int], scale: float) -> tuple[int, int]:
    return max(1, int(round(size[0] * scale))), max(1, int(round(size[1] * scale)))


class ResolutionScaler:
    """``choose`` the scale for the next moving frame; ``record`` each full frame's cost."""

    def __init__(self, budget_ms: float = 33.0) -> None:
        self.budget_ms = budget_ms
        self.ms_per_pixel: float | None = None     # a running estimate from full frames
        self.scale = 1.0

    def record(self, ms: float, size: tuple[int, int]) -> None:
        """A full frame (not a relit one) of ``size`` pixels took ``ms``."""
        per = ms / max(1, size[0] * size[1])
        self.ms_per_pixel = per if self.ms_per_pixel is None else 0.5 * self.ms_per_pixel + 0.5 * per

    def choose(self, size: tuple[int, int]) -> float:
        """The scale for a frame of ``size`` while moving: 1 until a frame has been measured,
        and whenever full frames fit the budget (a fast GPU never drops resolution)."""
        if self.ms_per_pixel is None or self.budget_ms <= 0:
            self.scale = 1.0
            return 1.0
        full = self.ms_per_pixel * size[0] * size[1]
        if full <= self.budget_ms:
            self.scale = 1.0
            return 1.0
        s = math.sqrt(self.budget_ms / full)
        self.scale = min(1.0, max(MIN_SCALE, math.floor(s / STEP) * STEP))
        return self.scale
