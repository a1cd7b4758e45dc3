"""Anti-aliasing sample positions, shared by the renderer and the reference.

An anti-aliased image is the mean, per pixel, of ``n`` passes whose pixels sample at
these offsets from the pixel centre (in pixels, x right, y down), each pass's linear
radiance clamped to [0, 1] before the mean; then it is encoded. For 2, 4, 8 and 16 the
positions are the standard MSAA patterns (Direct3D's, in sixteenths of a pixel); other
counts use the Halton (2, 3) sequence. ``n`` = 1 samples the centre: the exact image.
"""

from __future__ import annotations

DEFAULT_SAMPLES = 4     # render, screenshots and the viewport at rest
MAX_SAMPLES = 64

_STANDARD = {
    2: ((4, 4), (-4, -4)),
    4: ((-2, -6), (6, -2), (-6, 2), (2, 6)),
    8: ((1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)),
    16: ((1, 1), (-1, -3), (-3, 2), (4, -1), (-5, -2), (2, 5), (5, 3), (3, -5),
         (-2, 6), (0, -7), (-4, -6), (-6, 4), (-8, 0), (7, -4), (6, 7), (-7, -8)),
}


def _halton(i: int, base: int) -> float:
    f, r = 1.0, 0.0
    while i > 0:
        f /= base
        r += f * (i % base)
        i //= base
    return r


def sample_offsets(n: int) -> list[tuple[float, float]]:
    """The ``n`` sample offsets (pixels from the centre, each in [-0.5, 0.5))."""
    if not 1 <= n <= MAX_SAMPLES:
        raise ValueError(f"samples must be between 1 and {MAX_SAMPLES}, got {n}")
    if n == 1:
        return [(0.0, 0.0)]
    if n in _STANDARD:
        return [(x / 16.0, y / 16.0) for x, y in _STANDARD[n]]
    return [(_halton(i + 1, 2) - 0.5, _halton(i + 1, 3) - 0.5) for i in range(n)]
