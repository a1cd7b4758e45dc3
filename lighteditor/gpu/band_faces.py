"""A band's faces: of a model's faces, only the runs that can reach the band's rows.

A frame drawn in bands (gpu/bands.py) repeats every pass once a band (three on a casting
model: the shadow cache's two and the Phong pass), and on llvmpipe each draw shades and sets up
every face of the model on the CPU whatever the scissor keeps. That is a band's fixed work: on
chair_model.obj (12,756 faces) at 900x780, 4 rows drawn again with their shadow rays known
took 3.1-5.7 ms drawing every face, 2.2-3.6 ms drawing these (most of a band's cost is its
pixels' shadow rays, which this leaves as they are).

``BandFaces`` projects the model's vertices once per view (float64, the matrices the vertex
shader is given), keeps each face's box in pixels, and for a band (``Renderer.region``) gives
``draw_sides`` the runs of faces whose box, widened by ``MARGIN`` pixels, meets the region.
A face it leaves out puts no fragment in the region, so every pixel there is the one the
whole draw gives (the depth test sees the same faces there, in the same order); face ids
stay the model's (each run's first face is its ``u_face_base``). A face with a vertex on or
behind the eye's plane is always kept (its projection is not a box). Runs closer than
``GAP`` faces are joined, and at most ``MAX_RUNS`` are drawn (the nearest joined first), so
the draw calls stay few."""

from __future__ import annotations

import numpy as np

__all__ = ["GAP", "MARGIN", "MAX_RUNS", "BandFaces", "runs"]

MARGIN = 2.0     # pixels: float32 against float64 projection, and an anti-aliasing sample's jitter (< 1 pixel)
GAP = 64         # faces: runs nearer than this are drawn as one
MAX_RUNS = 32    # draw calls a range may become


def runs(mask: np.ndarray, gap: int = GAP, most: int = MAX_RUNS) -> list[tuple[int, int]]:
    """The runs (first, count) of True in ``mask``, those ``gap`` or fewer apart joined, then
    the nearest joined until at most ``most`` are left."""
    m = np.concatenate(([False], np.asarray(mask, bool), [False]))
    edges = np.flatnonzero(m[1:] != m[:-1])
    if not len(edges):
        return []
    starts, ends = edges[0::2], edges[1::2]
    gaps = starts[1:] - ends[:-1]
    keep = gaps > gap
    if keep.sum() >= most:                   # join the nearest until ``most`` runs are left
        keep[:] = False
        keep[np.argsort(gaps, kind="stable")[len(gaps) - (most - 1):]] = True
    firsts = np.concatenate(([starts[0]], starts[1:][keep]))
    lasts = np.concatenate((ends[:-1][keep], [ends[-1]]))
    return [(int(a), int(b - a)) for a, b in zip(firsts, lasts)]


class BandFaces:
    """Each model face's pixel box for the view last bound (``Renderer._vp_key``), kept until
    the view or the scene changes."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self._box: np.ndarray | None = None    # (faces, 4): x lo, x hi, y lo, y hi (GL pixels, y up)

    def _boxes(self, r, parts, mats) -> np.ndarray:
        key = (id(parts.mesh), r._vp_key, mats[0])
        if key != self._key:
            size = r._vp_key[6]
            vp = np.frombuffer(r._vp_bytes, dtype="f4").reshape(4, 4).astype(np.float64)
            model = np.frombuffer(mats[0], dtype="f4").reshape(4, 4).astype(np.float64)
            mesh = parts.mesh
            p = np.asarray(mesh.positions, np.float64)
            # the matrices are column-major in the bytes (GL's order): a row vector times them
            clip = np.hstack([p, np.ones((len(p), 1))]) @ model @ vp
            w = clip[:, 3]
            front = w > 1e-9
            safe = np.where(front, w, 1.0)
            x = (clip[:, 0] / safe + 1.0) * 0.5 * size[0]
            y = (clip[:, 1] / safe + 1.0) * 0.5 * size[1]
            tri = np.asarray(mesh.indices, np.int64).reshape(-1, 3)
            box = np.stack([x[tri].min(axis=1), x[tri].max(axis=1), y[tri].min(axis=1), y[tri].max(axis=1)], axis=1)
            behind = ~front[tri].all(axis=1)
            box[behind] = (-np.inf, np.inf, -np.inf, np.inf)
            box[:, 0::2] -= MARGIN
            box[:, 1::2] += MARGIN
            self._key, self._box = key, box
        return self._box

    def ranges(self, r, parts, i: int, mats, ranges=None):
        """``draw_sides``' ranges for item ``i`` (``ranges``: those it would draw, default its
        opaque faces) cut to the faces that can reach ``r.region``; None where it draws all."""
        item = parts.items[i]
        if r.region is None or item.sides is None or parts.mesh is None or r._vp_key is None:
            return ranges
        box = self._boxes(r, parts, mats)
        x0, y0, w, h = r.region
        near = (box[:, 1] >= x0) & (box[:, 0] <= x0 + w) & (box[:, 3] >= y0) & (box[:, 2] <= y0 + h)
        out = []
        for first, single, total in ranges if ranges is not None else [(0, *item.sides)]:
            for a, n in runs(near[first:first + single]):          # single-sided faces first, as drawn whole
                out.append((first + a, n, n))
            for a, n in runs(near[first + single:first + total]):
                out.append((first + single + a, 0, n))
        return out
