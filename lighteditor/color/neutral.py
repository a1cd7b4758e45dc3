"""Khronos PBR Neutral (Khronos 3D Commerce, 2024), its published closed form, on linear
sRGB-primaries radiance: the reference the OCIO view of that name is checked against
(tests/test_views.py). Output linear in [0, 1]; the display encodes it (sRGB)."""

from __future__ import annotations

import numpy as np

START_COMPRESSION = 0.8 - 0.04
DESATURATION = 0.15


def pbr_neutral(color: np.ndarray) -> np.ndarray:
    """(..., 3) linear radiance >= 0 -> (..., 3) tone-mapped linear values (float64)."""
    c = np.array(color, dtype=np.float64)
    x = c.min(axis=-1, keepdims=True)
    offset = np.where(x < 0.08, x - 6.25 * x * x, 0.04)
    c = c - offset
    peak = c.max(axis=-1, keepdims=True)
    d = 1.0 - START_COMPRESSION
    new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION)
    scaled = c * (new_peak / np.maximum(peak, 1e-300))
    g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0)
    compressed = scaled * (1.0 - g) + new_peak * g
    return np.where(peak < START_COMPRESSION, c, compressed)
