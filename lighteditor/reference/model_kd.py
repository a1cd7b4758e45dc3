"""The model's own colours at a hit: factors, bilinear sRGB-decoded texels, REPEAT
wrapping. Mirrors shaders/include/model_kd.glsl."""

from __future__ import annotations

import numpy as np


def srgb_decode(c: np.ndarray) -> np.ndarray:
    from ..io.models import srgb_decode as decode

    return decode(c)


def texel(mesh, tex: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear RGB of texel (x, y) (y from the top row) of each point's texture."""
    i = tex[:, 0] + y * tex[:, 1] + x
    return srgb_decode(mesh.texels[i, :3] / 255.0)


def wrap(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    return (i - n * np.floor(i / n)).astype(np.int64)


def base_color_texture(mesh, uv: np.ndarray, tex: np.ndarray) -> np.ndarray:
    """Bilinear (texel centres at half-integers, REPEAT) of the decoded texels, (R, 3)."""
    w, h = tex[:, 1].astype(np.float64), tex[:, 2].astype(np.float64)
    x = uv[:, 0] * w - 0.5
    y = (1.0 - uv[:, 1]) * h - 0.5
    fx, fy = np.floor(x), np.floor(y)
    tx, ty = (x - fx)[:, None], (y - fy)[:, None]
    x0, x1, y0, y1 = wrap(fx, w), wrap(fx + 1.0, w), wrap(fy, h), wrap(fy + 1.0, h)
    top = texel(mesh, tex, x0, y0) * (1.0 - tx) + texel(mesh, tex, x1, y0) * tx
    bottom = texel(mesh, tex, x0, y1) * (1.0 - tx) + texel(mesh, tex, x1, y1) * tx
    return top * (1.0 - ty) + bottom * ty


def model_specular(mesh, tri: np.ndarray, specular, shininess: float) -> tuple[np.ndarray, np.ndarray]:
    """(ks (R, 3), exponent (R,)) on triangles ``tri``: the mesh's own where it has them
    (spec rgb >= 0, w > 0, from the first vertex: all three are equal), else the preset's."""
    spec = mesh.spec[tri[:, 0]].astype(np.float64)
    ks = np.where(spec[:, :1] >= 0.0, spec[:, :3], np.asarray(specular, dtype=np.float64))
    return ks, np.where(spec[:, 3] > 0.0, spec[:, 3], float(shininess))


def model_kd(mesh, tri: np.ndarray, bary: np.ndarray, diffuse) -> np.ndarray:
    """kd at points on triangles ``tri`` (R, 3) vertex indices with barycentrics ``bary``
    (R, 2: the weights of the second and third vertex): the vertex colours and UVs
    interpolated, the mesh's flags and texture from its first vertex (all equal)."""
    w = np.stack([1.0 - bary[:, 0] - bary[:, 1], bary[:, 0], bary[:, 1]], axis=1)[..., None]
    color = np.sum(w * mesh.colors[tri].astype(np.float64), axis=1)
    uv = np.sum(w * mesh.uvs[tri].astype(np.float64), axis=1)
    tex = mesh.tex[tri[:, 0]].astype(np.int64)
    kd = np.where(tex[:, 3:4] != 0, color, np.asarray(diffuse, dtype=np.float64))
    textured = tex[:, 1] > 0
    if textured.any():
        kd[textured] *= base_color_texture(mesh, uv[textured], tex[textured])
    return kd
