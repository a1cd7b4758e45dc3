"""The output encoding: linear radiance clamped, sRGB-encoded (or not) and rounded to 8
bits. Mirrors shaders/include/encode_srgb.glsl and shaders/encode.glsl."""

from __future__ import annotations

import numpy as np


def encode_srgb(c: np.ndarray) -> np.ndarray:
    c = np.asarray(c, dtype=np.float64)
    return np.where(c < 0.0031308, c * 12.92, 1.055 * np.power(np.maximum(c, 0.0031308), 1 / 2.4) - 0.055)


def encode(linear: np.ndarray, encoding) -> np.ndarray:
    """Clamp to [0, 1] and encode; float in [0, 1]. ``encoding``: "srgb", "linear", or a view
    transform (color.View: OCIO's CPU processor of the unclamped radiance, >= 0)."""
    if not isinstance(encoding, str):
        return encoding.apply(np.maximum(np.nan_to_num(np.asarray(linear, dtype=np.float64), nan=0.0), 0.0))
    c = np.clip(linear, 0.0, 1.0)
    return encode_srgb(c) if encoding == "srgb" else c


def to_8bit(encoded: np.ndarray) -> np.ndarray:
    return np.rint(np.clip(encoded, 0.0, 1.0) * 255.0).astype(np.uint8)


def output_encoding(preset):
    """What ``preset``'s 8-bit images go through: its view transform (color.View, resolved in
    its OCIO config; ViewError where it cannot be) or, for "standard", its ``encoding``."""
    from ..color import resolve, spec_of

    view = resolve(spec_of(preset))
    return preset.encoding if view is None else view
