"""The model's texture atlas sampled as shaders/include/texels.glsl samples it: wrap modes
(REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT) per axis, nearest or bilinear (texel centres at
half-integers, each texel decoded before it is weighted), float64."""

from __future__ import annotations

import numpy as np


def srgb_decode(c: np.ndarray) -> np.ndarray:
    from ..io.models import srgb_decode as decode

    return decode(c)


def atlas_texel(texels: np.ndarray, tex: np.ndarray, x: np.ndarray, y: np.ndarray, srgb: bool) -> np.ndarray:
    """RGBA of texel (x, y) (y from the top row) of each point's texture, raw 0..1 or with
    ``srgb`` its rgb decoded."""
    i = tex[:, 0] + y * tex[:, 1] + x
    t = texels[i].astype(np.float64) / 255.0
    if srgb:
        t[:, :3] = srgb_decode(t[:, :3])
    return t


def wrap(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    return (i - n * np.floor(i / n)).astype(np.int64)


def wrap_mode(i: np.ndarray, n: np.ndarray, mode: np.ndarray) -> np.ndarray:
    clamp = np.clip(i, 0.0, n - 1).astype(np.int64)
    m = wrap(i, 2 * n)
    mirror = np.where(m < n, m, 2 * n - 1 - m)
    return np.where(mode == 1, clamp, np.where(mode == 2, mirror, wrap(i, n))).astype(np.int64)


def sample_texture(texels: np.ndarray, tex: np.ndarray, sampler: np.ndarray, uv: np.ndarray, srgb: bool) -> np.ndarray:
    """(R, 4) of the textures ``tex`` (R, >= 3: first, width, height) with ``sampler`` (R,) at ``uv`` (v up)."""
    tex = np.asarray(tex, dtype=np.int64)
    sampler = np.asarray(sampler, dtype=np.int64)
    w, h = tex[:, 1].astype(np.float64), tex[:, 2].astype(np.float64)
    x = uv[:, 0] * w
    y = (1.0 - uv[:, 1]) * h
    ws, wt = sampler & 3, (sampler >> 2) & 3
    nearest = (sampler & 16) != 0
    out = np.zeros((len(tex), 4))
    if nearest.any():
        k = nearest
        out[k] = atlas_texel(texels, tex[k], wrap_mode(np.floor(x[k]), w[k], ws[k]),
                             wrap_mode(np.floor(y[k]), h[k], wt[k]), srgb)
    k = ~nearest
    if k.any():
        xs, ys = x[k] - 0.5, y[k] - 0.5
        fx, fy = np.floor(xs), np.floor(ys)
        tx, ty = (xs - fx)[:, None], (ys - fy)[:, None]
        t = tex[k]
        x0, x1 = wrap_mode(fx, w[k], ws[k]), wrap_mode(fx + 1.0, w[k], ws[k])
        y0, y1 = wrap_mode(fy, h[k], wt[k]), wrap_mode(fy + 1.0, h[k], wt[k])
        top = atlas_texel(texels, t, x0, y0, srgb) * (1.0 - tx) + atlas_texel(texels, t, x1, y0, srgb) * tx
        bottom = atlas_texel(texels, t, x0, y1, srgb) * (1.0 - tx) + atlas_texel(texels, t, x1, y1, srgb) * tx
        out[k] = top * (1.0 - ty) + bottom * ty
    return out
