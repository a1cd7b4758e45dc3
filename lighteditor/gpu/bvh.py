"""A bounding-volume hierarchy over a model's triangles, for shadow rays on the GPU
(shaders/include/shadows.glsl, ``model_blocks``). Numpy only; built once per model.

Split on the longest axis of the triangle centroids where the surface-area heuristic is
least (a full sweep), at most ``LEAF`` triangles per leaf. Nodes are stored depth-first with a node's two children side by side, so an
inner node needs only its first child's index. The shader's stack holds 32 entries;
the build stops splitting at depth ``MAX_DEPTH`` (a leaf may then hold more triangles).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LEAF = 4
MAX_DEPTH = 30
TEX_WIDTH = 1024    # texels per row of the node and triangle textures (shadow_tex_coord)


@dataclass
class BVH:
    lo: np.ndarray        # (nodes, 3) float64 box corners
    hi: np.ndarray
    first: np.ndarray     # (nodes,) int: first child (inner) or first triangle (leaf)
    count: np.ndarray     # (nodes,) int: triangles in a leaf, 0 for an inner node
    order: np.ndarray     # (triangles,) the face index of each stored triangle

    @property
    def depth(self) -> int:
        depth = np.zeros(len(self.lo), int)
        for i in range(len(self.lo)):
            if self.count[i] == 0:
                depth[self.first[i]] = depth[self.first[i] + 1] = depth[i] + 1
        return int(depth.max(initial=0))


def build(vertices: np.ndarray, faces: np.ndarray) -> BVH:
    """``vertices`` (V, 3), ``faces`` (F, 3) int. Boxes are padded by a relative hair so
    that float32 rounding on the GPU never lets a segment slip between two boxes."""
    tri = vertices[faces].astype(np.float64)                    # (F, 3, 3)
    t_lo, t_hi = tri.min(axis=1), tri.max(axis=1)
    cent = tri.mean(axis=1)
    pad = 1e-6 * (1.0 + float(np.abs(tri).max()))
    lo, hi, first, count = [], [], [], []
    order = np.arange(len(faces))
    # each task: (node index, start, end, depth) over ``order``
    lo.append(None), hi.append(None), first.append(0), count.append(0)
    tasks = [(0, 0, len(faces), 0)]
    while tasks:
        node, a, b, depth = tasks.pop()
        idx = order[a:b]
        lo[node] = t_lo[idx].min(axis=0) - pad
        hi[node] = t_hi[idx].max(axis=0) + pad
        if b - a <= LEAF or depth >= MAX_DEPTH:
            first[node], count[node] = a, b - a
            continue
        c = cent[idx]
        axis = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
        mid, part = _sah_split(c[:, axis], t_lo[idx], t_hi[idx])
        order[a:b] = idx[part]
        left = len(lo)
        lo += [None, None]
        hi += [None, None]
        first += [0, 0]
        count += [0, 0]
        first[node], count[node] = left, 0
        tasks.append((left + 1, a + mid, b, depth + 1))
        tasks.append((left, a, a + mid, depth + 1))
    return BVH(np.array(lo), np.array(hi), np.array(first), np.array(count), order)


def _area(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    e = np.maximum(hi - lo, 0.0)
    return e[..., 0] * e[..., 1] + e[..., 1] * e[..., 2] + e[..., 2] * e[..., 0]


def _sah_split(key: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[int, np.ndarray]:
    """The split of triangles sorted along ``key`` (centroids on the longest axis) with the
    least surface-area cost: left area * left count + right area * right count. A scene
    of large and small triangles (a floor under a detailed object) gets tight boxes."""
    part = np.argsort(key, kind="stable")
    lo, hi = lo[part], hi[part]
    n = len(key)
    left = _area(np.minimum.accumulate(lo), np.maximum.accumulate(hi))[:-1]
    right = _area(np.minimum.accumulate(lo[::-1])[::-1], np.maximum.accumulate(hi[::-1])[::-1])[1:]
    counts = np.arange(1, n)
    cost = left * counts + right * (n - counts)
    mid = int(np.argmin(cost)) + 1
    return mid, part


def _rows(n_texels: int) -> int:
    return max(1, -(-n_texels // TEX_WIDTH))


def node_texels(bvh: BVH, origin) -> np.ndarray:
    """RGBA32F texels, 2 per node: (lo - origin, first), (hi - origin, count)."""
    o = np.asarray(origin, dtype=np.float64)
    n = len(bvh.lo)
    out = np.zeros((_rows(2 * n) * TEX_WIDTH, 4), np.float32)
    out[0:2 * n:2, :3] = bvh.lo - o
    out[0:2 * n:2, 3] = bvh.first
    out[1:2 * n:2, :3] = bvh.hi - o
    out[1:2 * n:2, 3] = bvh.count
    return out


def triangle_texels(bvh: BVH, vertices: np.ndarray, faces: np.ndarray, origin) -> np.ndarray:
    """RGBA32F texels, 3 per stored triangle: (v0 - origin, face id), (v1 - v0), (v2 - v0),
    with the edges taken in float64 from the float32 vertices the mesh draws."""
    o = np.asarray(origin, dtype=np.float64)
    tri = vertices[faces[bvh.order]].astype(np.float64)
    n = len(tri)
    out = np.zeros((_rows(3 * n) * TEX_WIDTH, 4), np.float32)
    out[0:3 * n:3, :3] = tri[:, 0] - o
    out[0:3 * n:3, 3] = bvh.order
    out[1:3 * n:3, :3] = tri[:, 1] - tri[:, 0]
    out[2:3 * n:3, :3] = tri[:, 2] - tri[:, 0]
    return out
