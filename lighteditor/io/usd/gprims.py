"""USD's implicit surfaces (UsdGeom Cube, Sphere, Cylinder, Cylinder_1, Cone, Capsule, Plane)
as triangles in the prim's own space, outward and counter-clockwise seen from outside:

- a **Cube** (``size``, centred) and a **Plane** (``width``, ``length``, ``axis``; width and
  length along x and z for axis Y, x and y for Z, z and y for X) are exactly their faces;
- a **Sphere** (``radius``), a **Cylinder** (``height``, ``radius``, ``axis``; Cylinder_1:
  ``radiusTop``, ``radiusBottom``), a **Cone** (apex at +height/2 along the axis) and a
  **Capsule** (a cylinder of ``height`` between two hemispheres of ``radius``) are
  tessellated with their analytic normals at the vertices. The shader interpolates and
  normalises them, and for a sphere that is exact: the normal drawn at a point of a flat
  triangle is the sphere's own normal where the ray from the centre through it meets the
  sphere (both are the normalised barycentric mean), and likewise around a cylinder's axis.
  What is left is the surface's place: every point of a triangle lies between the sphere and
  the triangle's plane, whose distance from the centre is computed for every triangle of the
  tessellation (not estimated), and the tessellation is the coarsest whose depth is at most
  ``SAG`` of the radius (docs/lighting-model.md, "Implicit surfaces").

A length that is negative or not finite, or an unknown axis: ``gprim_triangles`` returns
(None, the reason) and the caller notes it; the prim is not drawn."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

__all__ = ["GPRIM_TYPES", "SAG", "gprim_triangles", "sphere_sag"]

SAG = 2.5e-4        # the deepest a triangle lies inside the true surface, over its radius
GPRIM_TYPES = ("Cube", "Sphere", "Cylinder", "Cylinder_1", "Cone", "Capsule", "Capsule_1", "Plane")

# a proper rotation (det +1, so the winding stays outward) taking the templates' axis, z, to each
_TO_AXIS = {"Z": np.eye(3), "X": np.array([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]]),
            "Y": np.array([[0.0, 1, 0], [0, 0, 1], [1, 0, 0]])}


def _frozen(*arrays):
    """Arrays a cache hands out: read-only, so that no caller changes what the next one gets."""
    for a in arrays:
        a.setflags(write=False)
    return arrays


def _ring_segments(sag: float) -> int:
    """Sides of the coarsest regular polygon inscribed in a unit circle whose sides lie within
    ``sag`` of it (a side's midpoint is cos(pi/n) from the centre), a multiple of 4."""
    n = math.ceil(math.pi / math.acos(1.0 - sag))
    return 4 * math.ceil(n / 4)


def _grid(n_lat: int, n_lon: int, lat0: float = 0.0, lat1: float = math.pi):
    """A unit sphere's rings from polar angle lat0 to lat1 (n_lat steps) and n_lon meridians:
    (points (n_lat + 1, n_lon + 1, 3), the triangles' indices into them flattened, poles' skipped)."""
    th = np.linspace(lat0, lat1, n_lat + 1)
    ph = np.linspace(0.0, 2.0 * math.pi, n_lon + 1)
    st, ct = np.sin(th)[:, None], np.cos(th)[:, None]
    p = np.stack([st * np.cos(ph)[None], st * np.sin(ph)[None], np.broadcast_to(ct, (n_lat + 1, n_lon + 1))], -1)
    i, j = np.meshgrid(np.arange(n_lat), np.arange(n_lon), indexing="ij")
    a, b = i * (n_lon + 1) + j, (i + 1) * (n_lon + 1) + j          # (i, j) and the ring below it
    t1 = np.stack([a, b, b + 1], -1)[(i < n_lat - 1) | (lat1 < math.pi)]  # (the last ring's are degenerate)
    t2 = np.stack([a, b + 1, a + 1], -1)[(i > 0) | (lat0 > 0.0)]          # (the first's likewise)
    return p, np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)])


def sphere_sag(points: np.ndarray, tri: np.ndarray) -> float:
    """The deepest any point of these triangles lies inside the unit sphere their corners are on:
    1 minus the least distance of a triangle's plane from the centre."""
    a, b, c = points[tri[:, 0]], points[tri[:, 1]], points[tri[:, 2]]
    n = np.cross(b - a, c - a)
    d = np.abs(np.einsum("ij,ij->i", n, a)) / np.linalg.norm(n, axis=1)
    return float(1.0 - d.min())


@lru_cache(maxsize=4)
def _unit_sphere(sag: float):
    """The coarsest UV sphere (rings = meridians / 2) within ``sag``, found by its measured sag."""
    n_lon = _ring_segments(sag)
    while True:
        p, tri = _grid(n_lon // 2, n_lon)
        if sphere_sag(p.reshape(-1, 3), tri) <= sag:
            return _frozen(p, tri)
        n_lon += 4


def _sphere(r: float, sag: float):
    p, tri = _unit_sphere(sag)
    u = p.reshape(-1, 3)
    return r * u, u.copy(), tri


@lru_cache(maxsize=64)
def _capsule(h: float, r: float, sag: float):
    """Two hemispheres of radius r at +-h/2 along z and the band between them."""
    p, _ = _unit_sphere(sag)
    n_lon = p.shape[1] - 1
    half = (p.shape[0] - 1) // 2
    top, t_top = _grid(half, n_lon, 0.0, math.pi / 2)
    bot, t_bot = _grid(half, n_lon, math.pi / 2, math.pi)
    nrm = np.concatenate([top.reshape(-1, 3), bot.reshape(-1, 3)])
    pos = r * nrm + np.where(np.arange(len(nrm)) < top[..., 0].size, 0.5 * h, -0.5 * h)[:, None] * [0, 0, 1]
    k = top[..., 0].size
    eq_top = (top.shape[0] - 1) * (n_lon + 1) + np.arange(n_lon)          # the top's last ring
    eq_bot = k + np.arange(n_lon)                                          # the bottom's first
    band = np.concatenate([np.stack([eq_top, eq_bot, eq_bot + 1], 1), np.stack([eq_top, eq_bot + 1, eq_top + 1], 1)])
    return _frozen(pos, nrm, np.concatenate([t_top, t_bot + k, band if h > 0 else band[:0]]))


@lru_cache(maxsize=64)             # (a stage of many like prims shares one; callers never write into it)
def _frustum(h: float, r_bottom: float, r_top: float, sag: float):
    """The side between radius r_bottom at z = -h/2 and r_top at +h/2 (0: a cone's apex) and
    its caps (those of a radius above 0)."""
    n = _ring_segments(sag)
    ph = np.arange(n + 1) * (2.0 * math.pi / n)
    mid = ph[:-1] + math.pi / n
    radial = np.stack([np.cos(ph), np.sin(ph), np.zeros_like(ph)], 1)
    slope = np.array([0.0, 0.0, r_bottom - r_top])
    side = h * radial + slope
    side /= np.linalg.norm(side, axis=1)[:, None]
    bottom = r_bottom * radial - [0, 0, 0.5 * h]
    j = np.arange(n)
    pos, nrm, tri = [bottom], [side], []
    if r_top > 0.0:
        pos.append(r_top * radial + [0, 0, 0.5 * h])
        nrm.append(side)
        tri += [np.stack([j, j + 1, n + 1 + j + 1], 1), np.stack([j, n + 1 + j + 1, n + 1 + j], 1)]
    else:                                # the apex once a side, with the normal of its middle
        m = np.stack([np.cos(mid), np.sin(mid), np.zeros_like(mid)], 1) * h + slope
        pos.append(np.tile([0.0, 0.0, 0.5 * h], (n, 1)))
        nrm.append(m / np.linalg.norm(m, axis=1)[:, None])
        tri.append(np.stack([j, j + 1, n + 1 + j], 1))
    base = sum(len(x) for x in pos)
    for z, r, up in ((-0.5 * h, r_bottom, -1.0), (0.5 * h, r_top, 1.0)):
        if r <= 0.0:
            continue
        pos += [r * radial[:-1] + [0, 0, z], [[0.0, 0.0, z]]]
        nrm += [np.tile([0.0, 0.0, up], (n + 1, 1))]
        t = np.stack([np.full(n, base + n), base + j, base + (j + 1) % n], 1)
        tri.append(t if up > 0 else t[:, ::-1])
        base += n + 1
    return _frozen(np.concatenate(pos), np.concatenate(nrm), np.concatenate(tri))


def _cube(size: float):
    pos, nrm, tri = _unit_cube()
    return size * pos, nrm, tri


@lru_cache(maxsize=1)
def _unit_cube():
    size = 1.0
    pos, nrm, tri = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = np.zeros(3), np.zeros(3)
            u[(axis + 1) % 3], v[(axis + 2) % 3] = 1.0, 1.0
            if sign < 0:
                u, v = v, u                       # (u x v = n: counter-clockwise seen from outside)
            c = 0.5 * size * n
            k = len(pos) * 4
            pos.append([c + 0.5 * size * (su * u + sv * v) for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
            nrm.append(np.tile(n, (4, 1)))
            tri += [[k, k + 1, k + 2], [k, k + 2, k + 3]]
    return _frozen(np.concatenate(pos), np.concatenate(nrm), np.array(tri))


def _plane(width: float, length: float, axis: str):
    w_axis, l_axis = {"X": (2, 1), "Y": (0, 2), "Z": (0, 1)}[axis]
    n_axis = 3 - w_axis - l_axis
    pos = np.zeros((4, 3))
    for k, (sw, sl) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
        pos[k, w_axis], pos[k, l_axis] = 0.5 * sw * width, 0.5 * sl * length
    nrm = np.zeros((4, 3))
    nrm[:, n_axis] = 1.0
    tri = np.array([[0, 1, 2], [0, 2, 3]])
    e = np.cross(pos[1] - pos[0], pos[2] - pos[0])
    return pos, nrm, tri if e[n_axis] > 0 else tri[:, ::-1]


def _length(prim, name: str):
    v = prim.GetAttribute(name).Get()
    return None if v is None else float(v)


def gprim_triangles(prim, sag: float | None = None):
    """(positions, normals, triangles) of an implicit gprim in its own space, or (None, why);
    ``sag``: the depth allowed over the radius (None: ``SAG``)."""
    sag = SAG if sag is None else float(sag)
    kind = str(prim.GetTypeName())
    names = {"Cube": ("size",), "Sphere": ("radius",), "Plane": ("width", "length"),
             "Cylinder": ("height", "radius"), "Cone": ("height", "radius"), "Capsule": ("height", "radius"),
             "Cylinder_1": ("height", "radiusBottom", "radiusTop"),
             "Capsule_1": ("height", "radiusBottom", "radiusTop")}[kind]
    v = [_length(prim, n) for n in names]
    for n, x in zip(names, v):
        if x is None or not math.isfinite(x) or x < 0.0:
            return None, f"{n} {x}: must be a length >= 0"
    if max(v) == 0.0:
        return None, "of size 0"
    axis = str(prim.GetAttribute("axis").Get() or "Z")
    if axis not in _TO_AXIS:
        return None, f"axis {axis!r}: must be X, Y or Z"
    if kind == "Cube":
        return _cube(v[0])
    if kind == "Sphere":
        return _sphere(v[0], sag)
    if kind == "Plane":
        return _plane(v[0], v[1], axis)
    if kind == "Capsule_1" and v[1] != v[2]:
        return None, f"radiusBottom {v[1]:g} and radiusTop {v[2]:g} differ (a capsule of two radii is not drawn)"
    if kind in ("Capsule", "Capsule_1"):
        pos, nrm, tri = _capsule(v[0], v[1], sag)
    elif kind == "Cone":
        pos, nrm, tri = _frustum(v[0], v[1], 0.0, sag)
    elif kind == "Cylinder":
        pos, nrm, tri = _frustum(v[0], v[1], v[1], sag)
    else:
        pos, nrm, tri = _frustum(v[0], v[1], v[2], sag)
    turn = _TO_AXIS[axis]
    return pos @ turn.T, nrm @ turn.T, tri
