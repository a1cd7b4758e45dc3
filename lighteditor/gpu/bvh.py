"""A bounding-volume hierarchy over a model's triangles, for shadow rays on the GPU
(shaders/include/shadows.glsl, ``model_blocks``). Numpy only; built once per model.

Up to ``SAH_LIMIT`` triangles: split where the surface-area heuristic is least (a full
sweep of the triangle centroids along each axis), node by node. Larger models (a
million triangles): a linear BVH, built level by level with whole-array numpy: the
centroids' 30-bit Morton codes are sorted once, and each node's range splits where its
codes' highest differing bit changes (the middle where they are all equal). At most
``LEAF`` triangles per leaf either way. A node's two children are stored side by side, so
an inner node needs only its first child's index. The shader's stack holds 32 entries;
the build stops splitting at depth ``MAX_DEPTH`` (a leaf may then hold more triangles).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LEAF = 4
MAX_DEPTH = 30
SAH_LIMIT = 50_000  # triangles; above, the linear BVH (about 20x faster to build at 100,000)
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


def build(vertices: np.ndarray, faces: np.ndarray, sah_limit: int | None = None) -> BVH:
    """``vertices`` (V, 3), ``faces`` (F, 3) int. Boxes are padded by a relative hair so
    that float32 rounding on the GPU never lets a segment slip between two boxes.
    ``sah_limit``: the most triangles built with the SAH sweep (default ``SAH_LIMIT``)."""
    if len(faces) > (SAH_LIMIT if sah_limit is None else sah_limit):
        return build_linear(vertices, faces)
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
        # every axis along which the centroids spread: the least cost of the three (a large
        # floor under a small object splits off along y, not along its own long axes)
        extent = c.max(axis=0) - c.min(axis=0)
        axes = [k for k in range(3) if extent[k] > 0] or [0]
        _, mid, part = min((_sah_split(c[:, k], t_lo[idx], t_hi[idx]) for k in axes), key=lambda x: x[0])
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


def _spread(x: np.ndarray) -> np.ndarray:
    """10-bit integers with two zero bits after each bit (Morton interleaving)."""
    x = x.astype(np.uint64) & 0x3FF
    x = (x | (x << 16)) & 0x30000FF
    x = (x | (x << 8)) & 0x300F00F
    x = (x | (x << 4)) & 0x30C30C3
    return (x | (x << 2)) & 0x9249249


def build_linear(vertices: np.ndarray, faces: np.ndarray) -> BVH:
    """The linear BVH (see the module's docstring): one sort, then each level of nodes
    split at once."""
    v = np.asarray(vertices)                              # the GPU's float32 vertices: exact bounds
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    t_lo, t_hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
    del a, b, c
    pad = 1e-6 * (1.0 + max(float(np.abs(t_lo).max()), float(np.abs(t_hi).max())))
    lo_c = np.array([float(t_lo[:, k].min()) for k in range(3)])
    hi_c = np.array([float(t_hi[:, k].max()) for k in range(3)])
    scale = 1023.0 / np.maximum(hi_c - lo_c, 1e-300)
    q = np.clip(((0.5 * (t_lo.astype(np.float64) + t_hi)) - lo_c) * scale, 0, 1023).astype(np.int64)
    codes = (_spread(q[:, 0]) << 2) | (_spread(q[:, 1]) << 1) | _spread(q[:, 2])
    order = np.argsort(codes, kind="stable")
    codes = codes[order].astype(np.int32)                 # 30 bits
    n = len(faces)
    # the frontier: each node's range [a, b) of ``order``, and its id; ``levels`` keeps the ids
    i32 = np.int32 if 2 * n + 1 < 2**31 else np.int64
    a, b, ids, next_id, depth = np.zeros(1, i32), np.array([n], i32), np.zeros(1, i32), 1, 0
    first_all = np.zeros(2 * n + 1, i32)
    count_all = np.zeros(2 * n + 1, i32)
    count_all[0] = n
    levels = [ids]
    while len(ids):
        split = (b - a > LEAF) & (depth < MAX_DEPTH)
        leaf = ~split
        first_all[ids[leaf]] = a[leaf]
        count_all[ids[leaf]] = b[leaf] - a[leaf]
        a, b, ids = a[split], b[split], ids[split]
        if not len(ids):
            break
        x = codes[a] ^ codes[b - 1]
        same = x == 0
        bit = np.where(same, 0, np.floor(np.log2(np.maximum(x, 1)))).astype(np.int32)
        target = (codes[b - 1] >> bit) << bit
        mid = np.searchsorted(codes, target, side="left").astype(i32)
        mid = np.where(same | (mid <= a) | (mid >= b), (a + b) // 2, mid)
        kids = (next_id + 2 * np.arange(len(ids))).astype(i32)
        next_id += 2 * len(ids)
        first_all[ids] = kids
        count_all[ids] = 0
        a, b, ids = np.concatenate([a, mid]), np.concatenate([mid, b]), np.concatenate([kids, kids + 1])
        depth += 1
        levels.append(ids)
    total = next_id
    first_all, count_all = first_all[:total], count_all[:total]
    lo = np.empty((total, 3))
    hi = np.empty((total, 3))
    leaves = np.flatnonzero(count_all > 0)
    by_start = leaves[np.argsort(first_all[leaves])]
    starts = first_all[by_start]
    for k in range(3):                            # one contiguous column at a time (fast reduceat)
        lo[by_start, k] = np.minimum.reduceat(np.ascontiguousarray(t_lo[:, k])[order], starts)
        hi[by_start, k] = np.maximum.reduceat(np.ascontiguousarray(t_hi[:, k])[order], starts)
    for ids in reversed(levels):                  # inner nodes, deepest first
        inner = ids[count_all[ids] == 0]
        k = first_all[inner]
        lo[inner] = np.minimum(lo[k], lo[k + 1])
        hi[inner] = np.maximum(hi[k], hi[k + 1])
    return BVH(lo - pad, hi + pad, first_all.astype(np.int64), count_all.astype(np.int64), order)


def _area(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    e = np.maximum(hi - lo, 0.0)
    return e[..., 0] * e[..., 1] + e[..., 1] * e[..., 2] + e[..., 2] * e[..., 0]


def _sah_split(key: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[float, int, np.ndarray]:
    """(cost, count on the left, order) of the split of triangles sorted along ``key``
    (centroids on one axis) with the least surface-area cost: left area * left count +
    right area * right count. A scene of large and small triangles (a floor under a
    detailed object) gets tight boxes."""
    part = np.argsort(key, kind="stable")
    lo, hi = lo[part], hi[part]
    n = len(key)
    left = _area(np.minimum.accumulate(lo), np.maximum.accumulate(hi))[:-1]
    right = _area(np.minimum.accumulate(lo[::-1])[::-1], np.maximum.accumulate(hi[::-1])[::-1])[1:]
    counts = np.arange(1, n)
    cost = left * counts + right * (n - counts)
    best = int(np.argmin(cost))
    return float(cost[best]), best + 1, part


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
    f = faces[bvh.order]
    v = np.asarray(vertices)
    v0 = v[f[:, 0]]
    n = len(f)
    out = np.zeros((_rows(3 * n) * TEX_WIDTH, 4), np.float32)
    out[0:3 * n:3, :3] = v0 - o
    out[0:3 * n:3, 3] = bvh.order
    # float32 - float32 rounds the exact difference once: the same as float64 then float32
    out[1:3 * n:3, :3] = v[f[:, 1]] - v0
    out[2:3 * n:3, :3] = v[f[:, 2]] - v0
    return out
