"""A model's surface beyond its base colour at ray hits (lighteditor/io/surface_table.py's
table): the normal map, metallic-roughness per texel, occlusion and emission. Mirrors
shaders/include/surface.glsl function by function."""

from __future__ import annotations

import numpy as np

from ..io.texels import cut_out, sample_texture, surface_alpha
from .light_terms import _dot

__all__ = ["cut_out", "normal_mapped", "pbr_exponent", "surface_alpha", "surface_colours"]


def _slot(table, m: np.ndarray, k: int) -> np.ndarray:
    return table.slots[m, k].astype(np.int64)


def normal_mapped(mesh, n: np.ndarray, tangent: np.ndarray, uv: np.ndarray, m: np.ndarray) -> np.ndarray:
    """The unit normals n (R, 3) turned by each point's material's normal map at uv."""
    table = mesh.surface
    slot = _slot(table, m, 0)
    out = n.copy()
    has = slot[:, 1] > 0
    if not has.any():
        return out
    n, tg, s = n[has], tangent[has], slot[has]
    t = tg[:, :3] - n * _dot(n, tg[:, :3])[:, None]
    tl = np.linalg.norm(t, axis=1)
    ok = tl > 0.0
    t = t / np.where(ok, tl, 1.0)[:, None]
    b = np.cross(n, t) * np.where(tg[:, 3] < 0.0, -1.0, 1.0)[:, None]
    c = sample_texture(mesh.texels, s, s[:, 3], uv[has], False)[:, :3] * 2.0 - 1.0
    scale = table.factors[m[has], 0, 3].astype(np.float64)[:, None]
    p = t * (c[:, :1] * scale) + b * (c[:, 1:2] * scale) + n * c[:, 2:3]
    pl = np.linalg.norm(p, axis=1)
    good = ok & (pl > 0.0)
    out[has] = np.where(good[:, None], p / np.where(good, pl, 1.0)[:, None], n)
    return out


def pbr_exponent(roughness: np.ndarray) -> np.ndarray:
    alpha = np.maximum(roughness * roughness, 1e-4)
    return np.clip((2.0 / (alpha * alpha) - 2.0) / 4.0, 1.0, 10000.0)


def surface_colours(mesh, m: np.ndarray, uv_mr, uv_occ, uv_em, kd, ks, shininess):
    """After model_kd and model_specular: (kd, ks, exponent, occlusion (R,), emission (R, 3))."""
    table = mesh.surface
    f = table.factors[m].astype(np.float64)
    kd, ks, shininess = kd.copy(), ks.copy(), np.array(shininess, dtype=np.float64, copy=True)
    per = f[:, 1, 3] > 0.5
    if per.any():
        s = _slot(table, m[per], 1)
        t = sample_texture(mesh.texels, s, s[:, 3], uv_mr[per], False)
        metal = (f[per, 1, 1] * t[:, 2])[:, None]
        base = kd[per]
        kd[per] = base * (1.0 - metal)
        ks[per] = 0.04 * (1.0 - metal) + base * metal
        shininess[per] = pbr_exponent(f[per, 1, 2] * t[:, 1])
    occ = np.ones(len(m))
    s = _slot(table, m, 2)
    has = s[:, 1] > 0
    if has.any():
        r = sample_texture(mesh.texels, s[has], s[has, 3], uv_occ[has], False)[:, 0]
        occ[has] = 1.0 + f[has, 1, 0] * (r - 1.0)
    emission = f[:, 0, :3].copy()
    s = _slot(table, m, 3)
    has = s[:, 1] > 0
    if has.any():
        emission[has] *= sample_texture(mesh.texels, s[has], s[has, 3], uv_em[has], True)[:, :3]
    return kd, ks, shininess, occ, emission
