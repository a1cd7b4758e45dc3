"""A mesh's surface beyond its base colour, as a reader found it (glTF materials, OBJ/MTL):
which sides are drawn, its normal map and tangents, its emission, metallic-roughness and
occlusion textures, and each texture's coordinates and sampler. Numpy only; the readers
(gltf/surface.py, obj/mesh.py) fill it, models.py packs every mesh's into one table
(surface_table.py), the renderer and the reference read that table.

Texture coordinates here are per vertex, with the texture's own transform applied
(KHR_texture_transform is affine, so transforming the vertices' coordinates and
interpolating equals interpolating and transforming), v pointing up the image (OpenGL's
convention, as models.Mesh.uvs)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["CLAMP", "MIRROR", "REPEAT", "Slot", "Surface", "sampler_bits", "tangents_from_uv", "texture_matrix"]

REPEAT, CLAMP, MIRROR = 0, 1, 2          # wrap modes, as the shader reads them (surface.glsl)
_GL_WRAP = {10497: REPEAT, 33071: CLAMP, 33648: MIRROR}
GL_NEAREST = 9728


def sampler_bits(wrap_s=10497, wrap_t=10497, mag_filter=None) -> int:
    """The sampler as the shader reads it: wrap s | wrap t << 2 | nearest << 4 (glTF's GL
    enums in; unknown values are the spec's defaults: REPEAT, linear)."""
    s = _GL_WRAP.get(wrap_s, REPEAT)
    t = _GL_WRAP.get(wrap_t, REPEAT)
    return s | (t << 2) | (int(mag_filter == GL_NEAREST) << 4)


def texture_matrix(offset=(0.0, 0.0), rotation: float = 0.0, scale=(1.0, 1.0)) -> np.ndarray:
    """KHR_texture_transform's 3x3 matrix T * R * S on glTF coordinates (v down)."""
    c, s = math.cos(rotation), math.sin(rotation)
    t = np.array([[1.0, 0.0, offset[0]], [0.0, 1.0, offset[1]], [0.0, 0.0, 1.0]])
    r = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    sc = np.diag([scale[0], scale[1], 1.0])
    return t @ r @ sc


@dataclass
class Slot:
    """One texture of a mesh: its pixels, its coordinates per vertex and its sampler."""

    image: np.ndarray        # (h, w, 4) uint8, top row first (colour: sRGB bytes; data: linear)
    uv: np.ndarray           # (n, 2) float64 per vertex, transform applied, v up
    sampler: int = 0         # sampler_bits


@dataclass
class Surface:
    """What a mesh adds to its base colour. Defaults: drawn from both sides, nothing else."""

    double_sided: bool = True
    normal: Slot | None = None
    normal_scale: float = 1.0
    tangents: np.ndarray | None = None        # (n, 4) world xyz and handedness w; None: from uv (tangents_from_uv)
    metal_rough: Slot | None = None           # B: metallic, G: roughness (linear), times the factors
    metallic: float = 1.0
    roughness: float = 1.0
    base: tuple | None = None                 # the base colour factor before metallic (for metal_rough)
    occlusion: Slot | None = None             # R (linear), occlusion = 1 + strength * (R - 1)
    occlusion_strength: float = 1.0
    emissive: tuple = (0.0, 0.0, 0.0)         # linear RGB, times strength, times the texture
    emissive_tex: Slot | None = None          # sRGB
    base_sampler: int = 0                     # the base colour texture's sampler
    colors: np.ndarray | None = None          # (n, 3) COLOR_0 (linear), multiplying the base colour
    alpha_mode: str = "OPAQUE"                # glTF alphaMode: OPAQUE, MASK (cut out), BLEND (over)
    alpha_cutoff: float = 0.5                 # MASK: alpha below this is cut out
    base_alpha: float = 1.0                   # baseColorFactor's alpha
    alpha_tex: Slot | None = None             # the base colour texture, for its alpha (MASK, BLEND)
    vertex_alpha: np.ndarray | None = None    # (n,) COLOR_0's alpha
    notes: list = field(default_factory=list)

    def per_vertex(self) -> list[tuple[str, np.ndarray]]:
        """The per-vertex arrays, to carry through the reader's vertex splits."""
        out = []
        for name in ("normal", "metal_rough", "occlusion", "emissive_tex"):
            slot = getattr(self, name)
            if slot is not None:
                out.append((name, slot.uv))
        for name in ("tangents", "colors", "vertex_alpha"):
            if getattr(self, name) is not None:
                out.append((name, getattr(self, name)))
        return out

    def set_per_vertex(self, arrays: list[tuple[str, np.ndarray]]) -> None:
        for name, a in arrays:
            if name in ("tangents", "colors", "vertex_alpha"):
                setattr(self, name, a)
            else:
                getattr(self, name).uv = a

    @property
    def drawn(self) -> bool:
        """Whether it changes anything beyond sides and the base colour's sampler."""
        return (self.normal is not None or self.metal_rough is not None or self.occlusion is not None
                or self.emissive_tex is not None or any(c > 0.0 for c in self.emissive)
                or self.alpha_mode != "OPAQUE")


def tangents_from_uv(pos: np.ndarray, nrm: np.ndarray, tri: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Per-vertex tangents (n, 4) where a file has none, as MikkTSpace builds them for a mesh
    whose vertices are already split at UV seams (glTF's are): each face's tangent dP/du,
    projected into each corner's tangent plane, weighted by the corner's angle and summed per
    vertex, then made orthogonal to the vertex normal; w the handedness, +1 where the
    bitangent cross(N, T) points up the image (dP/dv, v up) as the normal map's +y does.
    Unlike MikkTSpace, a vertex whose faces disagree in handedness is not split: it takes
    the sign of the larger sum. A vertex with no usable UV gets any unit vector orthogonal
    to its normal (its map is then read with an arbitrary turn)."""
    pos = np.asarray(pos, np.float64)
    nrm = np.asarray(nrm, np.float64)
    uv = np.asarray(uv, np.float64)
    p0, p1, p2 = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
    t0, t1, t2 = uv[tri[:, 0]], uv[tri[:, 1]], uv[tri[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    d1, d2 = t1 - t0, t2 - t0
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    ok = np.abs(det) > 1e-30
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)[:, None]
    ft = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * inv           # dP/du
    fb = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * inv           # dP/dv (v up)
    fn = np.cross(e1, e2)
    sign = np.where(np.einsum("ij,ij->i", np.cross(fn, ft), fb) < 0.0, -1.0, 1.0)
    acc = np.zeros((len(pos), 3))
    hand = np.zeros(len(pos))
    corners = ((0, p0, p1, p2), (1, p1, p2, p0), (2, p2, p0, p1))
    for k, a, b, c in corners:
        v = tri[:, k]
        n = nrm[v]
        t = ft - n * np.einsum("ij,ij->i", n, ft)[:, None]
        length = np.linalg.norm(t, axis=1, keepdims=True)
        t = np.where(length > 0, t / np.where(length > 0, length, 1.0), 0.0)
        u1, u2 = b - a, c - a
        l1, l2 = np.linalg.norm(u1, axis=1), np.linalg.norm(u2, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            cosang = np.einsum("ij,ij->i", u1, u2) / (l1 * l2)
        angle = np.where(np.isfinite(cosang), np.arccos(np.clip(cosang, -1.0, 1.0)), 0.0)
        w = np.where(ok, angle, 0.0)
        np.add.at(acc, v, t * w[:, None])
        np.add.at(hand, v, sign * w)
    t = acc - nrm * np.einsum("ij,ij->i", nrm, acc)[:, None]
    length = np.linalg.norm(t, axis=1, keepdims=True)
    bad = ~(length[:, 0] > 1e-20)
    if bad.any():                                   # any unit vector orthogonal to the normal
        n = nrm[bad]
        helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        alt = helper - n * np.einsum("ij,ij->i", n, helper)[:, None]
        t[bad] = alt
        length[bad] = np.linalg.norm(alt, axis=1, keepdims=True)
    t = t / np.where(length > 0, length, 1.0)
    return np.concatenate([t, np.where(hand < 0.0, -1.0, 1.0)[:, None]], axis=1)
