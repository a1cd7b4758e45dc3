"""Adaptive resolution while the view moves: the resolution scale that holds a frame budget,
picked from what the last full frames cost per pixel. No GL; the editor and ``bench
--orbit`` use it, and the encode pass upscales (gpu/passes.py). At rest the caller draws
at scale 1, which is exactly ``render_image``."""

from __future__ import annotations

import math
from collections import deque

import numpy as np

__all__ = ["MIN_SCALE", "ResolutionScaler", "scaled_size"]

MIN_SCALE = 1.0 / 16.0     # (a 5 ms budget at 640x360 on llvmpipe needs about this)
STEP = 1.0 / 128.0       # scales are multiples of this: fewer target sizes to allocate
WINDOW = 8               # frames the cost model is fitted to
SPREAD = 1.5             # pixel counts this far apart separate the fixed cost from the per-pixel one


def scaled_size(size: tuple[int, int], scale: float) -> tuple[int, int]:
    return max(1, int(round(size[0] * scale))), max(1, int(round(size[1] * scale)))


class ResolutionScaler:
    """``choose`` the scale for the next moving frame; ``record`` each measured frame.

    A frame's cost is modelled as ``fixed_ms + ms_per_pixel * pixels``: the fixed part
    (the upscaling encode at full size, packing, culling, the finish) does not shrink with
    the resolution, so a model of pixels alone overshoots small budgets (a 1.5x-the-drag
    budget gave 2.1x). Both are fitted (least squares) to the last ``WINDOW`` frames when
    their sizes differ enough (``SPREAD``), else the per-pixel part follows the last frame
    with the fixed part kept; the scale is the one whose predicted cost meets the budget,
    rounded to ``STEP``."""

    def __init__(self, budget_ms: float = 33.0) -> None:
        self.budget_ms = budget_ms
        self.ms_per_pixel: float | None = None     # what a pixel adds
        self.fixed_ms = 0.0                         # what a frame costs whatever its size
        self.scale = 1.0
        self._frames: deque[tuple[int, float]] = deque(maxlen=WINDOW)

    def record(self, ms: float, size: tuple[int, int]) -> None:
        """A frame (not a relit one) of ``size`` pixels took ``ms``."""
        px = max(1, size[0] * size[1])
        self._frames.append((px, ms))
        pxs = np.array([f[0] for f in self._frames], dtype=np.float64)
        mss = np.array([f[1] for f in self._frames], dtype=np.float64)
        if len(pxs) >= 2 and pxs.max() >= SPREAD * pxs.min():
            k, fixed = np.polyfit(pxs, mss, 1)
            if k > 0:
                self.fixed_ms = float(min(max(fixed, 0.0), 0.95 * mss.min()))
                self.ms_per_pixel = float(max((mss - self.fixed_ms).mean() / pxs.mean(), 1e-12))
                return
        self.fixed_ms = min(self.fixed_ms, 0.95 * ms)
        self.ms_per_pixel = max(ms - self.fixed_ms, 0.05 * ms) / px

    def predict(self, size: tuple[int, int], scale: float = 1.0) -> float:
        """The model's ms for a frame of ``size`` at ``scale``."""
        w, h = scaled_size(size, scale)
        return self.fixed_ms + (self.ms_per_pixel or 0.0) * w * h

    def choose(self, size: tuple[int, int]) -> float:
        """The scale for a frame of ``size`` while moving: 1 until a frame has been measured,
        and whenever full frames fit the budget (a fast GPU never drops resolution)."""
        if self.ms_per_pixel is None or self.budget_ms <= 0:
            self.scale = 1.0
            return 1.0
        if self.predict(size) <= self.budget_ms:
            self.scale = 1.0
            return 1.0
        room = self.budget_ms - self.fixed_ms
        px = room / self.ms_per_pixel if room > 0 else 0.0
        s = math.sqrt(max(px, 0.0) / max(1, size[0] * size[1]))
        self.scale = min(1.0, max(MIN_SCALE, round(s / STEP) * STEP))
        return self.scale
