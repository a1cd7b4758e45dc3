"""Every mesh's Surface (io/surface.py) packed for drawing: the model's textures one after
another in one atlas of RGBA8 texels, per vertex a material row, the slots' coordinates and
tangents, and per material row its slots and factors. shaders/include/surface.glsl reads
the table; lighteditor/reference/surface.py mirrors it. Numpy only."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SLOTS", "Atlas", "SurfaceTable", "pack_surfaces", "twin_faces"]

SLOTS = ("normal", "metal_rough", "occlusion", "emissive_tex", "alpha_tex")   # the table's texture slots
ALPHA_MODES = {"OPAQUE": 0, "MASK": 1, "BLEND": 2}
F_MR = 1.0                # mat_f[:, 1, 3]: metallic and roughness per texel (kd, ks, exponent per fragment)


class Atlas:
    """Textures one after another (row-major, top row first), each stored once."""

    def __init__(self, limit: int, too_large) -> None:
        self.limit, self.too_large = limit, too_large
        self.chunks: list[np.ndarray] = []
        self.seen: dict = {}
        self.size = 0

    def add(self, image: np.ndarray) -> int:
        """The first texel of ``image`` (h, w, 4) uint8 in the atlas."""
        key = (image.shape, hash(image.tobytes()))
        if key not in self.seen:
            n = image.shape[0] * image.shape[1]
            if self.size + n > self.limit:
                raise self.too_large()
            self.seen[key] = self.size
            self.chunks.append(image.reshape(-1, 4))
            self.size += n
        return self.seen[key]

    def texels(self) -> np.ndarray | None:
        return np.concatenate(self.chunks) if self.chunks else None


@dataclass
class SurfaceTable:
    """Per vertex: ``mat`` (its material row), ``uv`` (the five slots' coordinates, then
    COLOR_0's alpha and 0) and ``tangents``; per row: ``slots`` (first texel, width, height
    (0: none), sampler) and ``factors`` ((emissive rgb, normal scale), (occlusion strength,
    metallic, roughness, F_MR where metallic-roughness is per texel), (base alpha, alpha
    cutoff, alpha mode (ALPHA_MODES), 0)). Row 0 has nothing."""

    mat: np.ndarray          # (N,) int32
    uv: np.ndarray           # (N, 12) float32
    tangents: np.ndarray     # (N, 4) float32 (0 where the mesh has no normal map)
    slots: np.ndarray        # (M, 5, 4) int32
    factors: np.ndarray      # (M, 3, 4) float32
    normal_maps: bool        # some mesh has a normal map
    colour_maps: bool        # some mesh has emission, metallic-roughness or occlusion textures
    emission: bool           # some mesh emits
    mask: bool = False       # some mesh is alphaMode MASK
    blend: bool = False      # some mesh is alphaMode BLEND


def _row(surf, atlas: Atlas) -> tuple[np.ndarray, np.ndarray]:
    slots = np.zeros((len(SLOTS), 4), np.int32)
    for k, name in enumerate(SLOTS):
        slot = getattr(surf, name)
        if slot is not None:
            slots[k] = (atlas.add(slot.image), slot.image.shape[1], slot.image.shape[0], slot.sampler)
    factors = np.zeros((3, 4), np.float32)
    factors[0, :3] = surf.emissive
    factors[0, 3] = surf.normal_scale
    factors[1] = (surf.occlusion_strength, surf.metallic, surf.roughness,
                  F_MR if surf.metal_rough is not None else 0.0)
    factors[2] = (surf.base_alpha, surf.alpha_cutoff, ALPHA_MODES.get(surf.alpha_mode, 0), 0.0)
    return slots, factors


def pack_surfaces(surfaces: list, sizes: list[int], atlas: Atlas) -> SurfaceTable | None:
    """The table of the meshes' surfaces (None for those without one), ``sizes`` their vertex
    counts; None when no mesh draws anything beyond its base colour."""
    if not any(s is not None and s.drawn for s in surfaces):
        return None
    n = sum(sizes)
    mat = np.zeros(n, np.int32)
    uv = np.zeros((n, 12), np.float32)
    uv[:, 10] = 1.0                                   # COLOR_0's alpha where there is none
    tangents = np.zeros((n, 4), np.float32)
    rows: dict[bytes, int] = {}
    slots, factors = [np.zeros((len(SLOTS), 4), np.int32)], [np.zeros((3, 4), np.float32)]
    factors[0][0, 3] = 1.0
    factors[0][1, 0] = 1.0
    factors[0][2, :2] = (1.0, 0.5)
    start = 0
    for surf, size in zip(surfaces, sizes):
        sl = slice(start, start + size)
        start += size
        if surf is None or not surf.drawn:
            continue
        s, f = _row(surf, atlas)
        key = s.tobytes() + f.tobytes()
        if key not in rows:
            rows[key] = len(slots)
            slots.append(s)
            factors.append(f)
        mat[sl] = rows[key]
        for k, name in enumerate(SLOTS):
            slot = getattr(surf, name)
            if slot is not None:
                uv[sl, 2 * k: 2 * k + 2] = slot.uv
        if surf.tangents is not None:
            tangents[sl] = surf.tangents
        if surf.vertex_alpha is not None:
            uv[sl, 10] = surf.vertex_alpha
    drawn = [s for s in surfaces if s is not None and s.drawn]
    return SurfaceTable(mat, uv, tangents, np.stack(slots), np.stack(factors),
                        normal_maps=any(s.normal is not None for s in drawn),
                        colour_maps=any(s.metal_rough is not None or s.occlusion is not None
                                        or s.emissive_tex is not None or any(c > 0 for c in s.emissive)
                                        for s in drawn),
                        emission=any(any(c > 0 for c in s.emissive) for s in drawn),
                        mask=any(s.alpha_mode == "MASK" for s in drawn),
                        blend=any(s.alpha_mode == "BLEND" for s in drawn))


def twin_faces(positions: np.ndarray, faces: np.ndarray, candidates: np.ndarray) -> np.ndarray:
    """Among ``candidates`` (bool per face), the faces with a coincident twin of opposite
    winding among the candidates (the same three positions, bit for bit): a sheet modelled
    twice, once per side (each is then drawn from its own side only)."""
    out = np.zeros(len(faces), bool)
    if not candidates.any():
        return out
    # only faces whose corners' sum (exact in float64 for float32 corners, in any order) is
    # shared can have a twin: the exact test below runs on those alone
    corners = np.asarray(positions, dtype=np.float32)[faces].astype(np.float64)
    key = corners.sum(axis=1) @ np.array([1.0, 1.0 / 3.0, 1.0 / 7.0])
    s = np.sort(key[candidates])
    again = s[1:][s[1:] == s[:-1]]
    if not len(again):
        return out                                # (a closed surface: one sort, nothing shared)
    shared = candidates & np.isin(key, again)
    pick = np.flatnonzero(shared)
    out[pick] = _twins(positions, faces[pick])
    return out


def _twins(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Which of ``faces`` have a twin of opposite winding among them, exactly."""
    p = np.ascontiguousarray(np.asarray(positions, dtype=np.float32)[faces.reshape(-1)])    # these faces' corners
    _, pid = np.unique(p.view(np.dtype((np.void, 12))).reshape(-1), return_inverse=True)
    tri = pid.reshape(-1, 3).astype(np.int64)
    r = np.argmin(tri, axis=1)
    rows = np.arange(len(tri))
    fwd = np.stack([tri[rows, r], tri[rows, (r + 1) % 3], tri[rows, (r + 2) % 3]], axis=1)
    rev = fwd[:, [0, 2, 1]]
    distinct = (fwd[:, 0] != fwd[:, 1]) & (fwd[:, 1] != fwd[:, 2]) & (fwd[:, 0] != fwd[:, 2])
    both = np.ascontiguousarray(np.concatenate([fwd, rev]))
    _, inv = np.unique(both.view(np.dtype((np.void, 24))).reshape(-1), return_inverse=True)
    inv = inv.reshape(-1)
    f_ids, r_ids = inv[: len(tri)], inv[len(tri):]
    present = np.zeros(int(inv.max()) + 1, bool)
    present[f_ids[distinct]] = True
    return distinct & present[r_ids]
