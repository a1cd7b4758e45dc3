"""The model's texture atlas sampled as shaders/include/texels.glsl samples it: wrap modes
(REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT) per axis, nearest or bilinear (texel centres at
half-integers, each texel decoded before it is weighted), float64; and a surface's alpha
and cut-outs at points of its faces (include/surface.glsl's surface_alpha and cut_out). The
float64 reference and picking read textures through these (lighteditor.reference re-exports
them); the GPU path has its own, in GLSL."""

from __future__ import annotations

import numpy as np


def srgb_decode(c: np.ndarray) -> np.ndarray:
    """sRGB-encoded values in [0, 1] to linear (float64); GLSL twin in shaders/include/texels.glsl."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, np.power((c + 0.055) / 1.055, 2.4))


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


def surface_alpha(mesh, m: np.ndarray, uv: np.ndarray, vertex_alpha: np.ndarray) -> np.ndarray:
    """The base colour factor's alpha x COLOR_0's x the base colour texture's, (R,), for
    points of material rows ``m`` at the base colour texture's ``uv``."""
    table = mesh.surface
    a = table.factors[m, 2, 0].astype(np.float64) * vertex_alpha
    s = table.slots[m, 4].astype(np.int64)
    has = s[:, 1] > 0
    if has.any():
        a[has] *= sample_texture(mesh.texels, s[has], s[has, 3], uv[has], True)[:, 3]
    return a


def cut_out(mesh, faces: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Which points (u, v: the barycentrics of the second and third corner) of ``faces``
    their material cuts out (alphaMode MASK, alpha below the cutoff)."""
    table = mesh.surface
    tri = mesh.indices.reshape(-1, 3)[faces].astype(np.int64)
    m = table.mat[tri[:, 0]].astype(np.int64)
    f = table.factors[m, 2].astype(np.float64)
    out = np.zeros(len(faces), bool)
    masked = f[:, 2] == 1.0
    if masked.any():
        t, w = tri[masked], np.stack([1.0 - u[masked] - v[masked], u[masked], v[masked]], 1)[..., None]
        data = np.sum(w * table.uv[t].astype(np.float64), axis=1)
        out[masked] = surface_alpha(mesh, m[masked], data[:, 8:10], data[:, 10]) < f[masked, 1]
    return out
