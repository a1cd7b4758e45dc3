"""The model's own colours at a hit: factors (times COLOR_0), sRGB-decoded texels sampled
as their sampler says (io/texels.py). Mirrors shaders/include/model_kd.glsl."""

from __future__ import annotations

import numpy as np

from ..io.texels import sample_texture


def base_color_texture(mesh, uv: np.ndarray, tex: np.ndarray) -> np.ndarray:
    """The base colour texture with its sampler (tex.w >> 2), decoded, (R, 3)."""
    return sample_texture(mesh.texels, tex, tex[:, 3] >> 2, uv, True)[:, :3]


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
    d = np.asarray(diffuse, dtype=np.float64)
    kd = np.where((tex[:, 3:4] & 1) != 0, color, np.where((tex[:, 3:4] & 2) != 0, d * color, d))
    textured = tex[:, 1] > 0
    if textured.any():
        kd[textured] *= base_color_texture(mesh, uv[textured], tex[textured])
    return kd
