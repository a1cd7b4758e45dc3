"""The ground under a user's model (``"scene": {"model": ..., "ground": true}``): a
horizontal square at the model's lowest point, the smallest world y of its vertices
(after the node transforms), centred under the centre of the model's bounding box, its
half-size 5 times the larger of the box's x and z extents (at least ``MIN_HALF`` world
units), normal +y. It is drawn with the preset's material, receives the model's shadows
and casts none (docs/preset-format.md)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_HALF = 1e-3      # world units: the smallest half-size (a model without x and z extent)
SCALE = 5.0          # half-size over the larger of the model's x and z extents


@dataclass(frozen=True)
class Ground:
    centre: tuple[float, float]   # (x, z) world units
    y: float
    half: float

    def contains(self, x, z):
        """Whether (x, z) lies on the square (edges included); floats or arrays."""
        return (abs(x - self.centre[0]) <= self.half) & (abs(z - self.centre[1]) <= self.half)


def ground_under(lo, hi) -> Ground:
    """The ground of a model whose world bounding box is [lo, hi]."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    extent = max(float(hi[0] - lo[0]), float(hi[2] - lo[2]))
    return Ground(centre=(float(0.5 * (lo[0] + hi[0])), float(0.5 * (lo[2] + hi[2]))), y=float(lo[1]),
                  half=max(SCALE * extent, MIN_HALF))
