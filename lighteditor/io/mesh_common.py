"""What the model readers share: the error they raise (load_mesh names the file), face
normals, and the rule for corners without a usable normal."""

from __future__ import annotations

import numpy as np

__all__ = ["FormatError", "bad_normals_note", "face_normals", "split_bad_normals", "unique_rows"]


class FormatError(Exception):
    """A problem in a model file, with where in it; load_mesh prefixes the file."""


def bad_normals_note(n: int) -> str:
    return (f"{n:,} normal{'s were' if n != 1 else ' was'} zero or not finite: "
            f"{'their faces' if n != 1 else 'its face'}' normal{'s are' if n != 1 else ' is'} used there")


def face_normals(pos: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Unit normals of triangles (counter-clockwise front), (0, 0, 0) where degenerate."""
    n = np.cross(pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0)


def split_bad_normals(pos, nrm, tri, extra: list[np.ndarray], authored: np.ndarray | None = None):
    """Give every corner whose vertex normal is ``None`` (all corners: flat), zero-length
    or not finite a vertex of its own with its face's normal. ``extra``: other per-vertex
    arrays (uvs) carried along. Returns (pos, nrm, tri, extra, number of bad normals among
    the ``authored`` vertices: those whose normal the file wrote; default all)."""
    if nrm is None:
        corners = tri.reshape(-1)
        out = [a[corners] for a in extra]
        return (pos[corners], np.repeat(face_normals(pos, tri), 3, axis=0), np.arange(len(corners)).reshape(-1, 3),
                out, 0)
    length = np.sqrt(np.einsum("ij,ij->i", nrm, nrm))
    bad = ~(np.isfinite(length) & (length > 1e-30))
    if not bad.any():
        return pos, nrm / length[:, None], tri, extra, 0
    nrm = np.where(bad[:, None], 0.0, nrm / np.where(bad, 1.0, length)[:, None])
    flat = tri.reshape(-1)
    which = np.flatnonzero(bad[flat])                 # corners on a bad vertex
    new = len(pos) + np.arange(len(which))
    pos = np.concatenate([pos, pos[flat[which]]])
    nrm = np.concatenate([nrm, face_normals(pos, tri[which // 3])])
    extra = [np.concatenate([a, a[flat[which]]]) for a in extra]
    flat = flat.copy()
    flat[which] = new
    count = int(bad.sum() if authored is None else (bad & authored).sum())
    return pos, nrm, flat.reshape(-1, 3), extra, count


def unique_rows(keys) -> tuple[int, np.ndarray, np.ndarray]:
    """(count, first, inverse) of ``np.unique(keys, axis=0, return_index=True,
    return_inverse=True)`` for rows of integers: ``keys`` an (n, k) array or its k columns.

    Columns of one value are left out (they tell no rows apart). Where the first column
    that is left then tells the rows apart (an OBJ's corners whose position decides their
    normal, as most writers number them) and spans little more than the rows, they are
    grouped by a table over that column, without sorting; otherwise the columns are packed
    into one int64 (each shifted to 0, the first the most significant: the same
    lexicographic order, so the same answer) where their ranges allow, which sorts many
    times faster than rows."""
    cols = [np.asarray(c, dtype=np.int64) for c in (keys.T if isinstance(keys, np.ndarray) else keys)]
    n = len(cols[0]) if cols else 0
    if n == 0:
        return 0, np.zeros(0, np.int64), np.zeros(0, np.int64)
    lo = [int(c.min()) for c in cols]
    span = [int(c.max()) - x + 1 for c, x in zip(cols, lo)]
    keep = [k for k in range(len(cols)) if span[k] > 1] or [0]
    cols, lo, span = [cols[k] for k in keep], [lo[k] for k in keep], [span[k] for k in keep]
    if span[0] <= 4 * n + 1024:
        k0 = cols[0] - lo[0]
        seen = np.zeros(span[0], np.int64)
        decided = True
        for c in cols[1:]:
            seen[k0] = c                                  # one row's value per first column
            if not np.array_equal(seen[k0], c):
                decided = False
                break
        if decided:
            present = np.zeros(span[0], bool)
            present[k0] = True
            inv = (np.cumsum(present) - 1)[k0]
            first = np.empty(int(present.sum()), np.int64)
            first[inv[::-1]] = np.arange(n - 1, -1, -1)    # the last write wins: each first row
            return len(first), first, inv
    total = 1
    for x in span:
        total *= x
    if total < 2**62:
        packed = np.zeros(n, np.int64)
        for c, x, low in zip(cols, span, lo):
            packed *= x
            packed += c - low
        u, first, inv = np.unique(packed, return_index=True, return_inverse=True)
    else:
        u, first, inv = np.unique(np.stack(cols, 1), axis=0, return_index=True, return_inverse=True)
    return len(u), first, inv.reshape(-1)
