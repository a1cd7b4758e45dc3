"""Picking: the first surface a pixel's ray meets, in float64, against the geometry that is
drawn: the floor square (y = 0, normal +y), the showcase's boxes (face normals) and spheres
(exact), or the user's model (its triangles through a BVH of them, the normal interpolated
from the vertex normals the GPU draws) and the ground under it (scene/ground.py). Only hits
beyond the camera's near plane count."""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np

from ..scene import camera as cam
from ..scene.builtin import BUILTIN, FLOOR_ID, MODEL_ID
from ..scene.lights import Preset

__all__ = ["Hit", "cast", "pick", "pixel_ray"]


@dataclass(frozen=True)
class Hit:
    """A picked surface point: world position, unit normal (the interpolated one on a
    model), ray distance and what was hit (scene/builtin.py occluder id; MODEL_ID)."""

    point: np.ndarray
    normal: np.ndarray
    t: float
    object_id: int


def pixel_ray(preset: Preset, x: float, y: float, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """(origin, unit direction) through pixel coordinates (x right, y down from the top-left
    corner; the top-left pixel's centre is (0.5, 0.5)) of an image of ``size`` from the
    preset's camera: the rays the renderer's pixels sample."""
    w, h = size
    r, u, b = cam.basis(preset.camera)
    t = math.tan(math.radians(preset.camera.fov_y_deg) / 2.0)
    d = (x / w * 2.0 - 1.0) * t * (w / h) * r + (1.0 - y / h * 2.0) * t * u - b
    return cam.eye(preset.camera), d / np.linalg.norm(d)


def pick(preset: Preset, x: float, y: float, size: tuple[int, int]) -> Hit | None:
    """The surface under pixel (x, y), or None where the ray meets nothing."""
    origin, d = pixel_ray(preset, x, y, size)
    return cast(preset, origin, d)


def cast(preset: Preset, origin: np.ndarray, d: np.ndarray, t_min: float | None = None) -> Hit | None:
    """The first surface along a ray (unit ``d``) beyond ``t_min`` (default: the camera's
    near plane, for rays from the camera)."""
    if t_min is None:
        fwd = -cam.basis(preset.camera)[2]
        t_min = preset.camera.near / max(float(np.dot(d, fwd)), 1e-12)
    best: Hit | None = None

    def offer(t: float, normal, oid: int) -> None:
        nonlocal best
        if t >= t_min and (best is None or t < best.t):
            best = Hit(origin + t * d, np.asarray(normal, dtype=np.float64), float(t), oid)

    if preset.scene == "model":
        for t, n in _model_hits(preset, origin, d, t_min):
            offer(t, n, MODEL_ID)
        if preset.ground and abs(d[1]) > 1e-300:          # the ground square under it
            from ..io.models import load_mesh
            from ..scene.ground import ground_under

            g = ground_under(*load_mesh(preset.model_path()).bounds)
            t = (g.y - origin[1]) / d[1]
            p = origin + t * d
            if g.contains(p[0], p[2]):
                offer(t, (0.0, 1.0, 0.0), FLOOR_ID)
        return best
    scene = BUILTIN[preset.scene]
    if abs(d[1]) > 1e-300:
        t = -origin[1] / d[1]
        p = origin + t * d
        if abs(p[0]) <= scene.floor_half and abs(p[2]) <= scene.floor_half:
            offer(t, (0.0, 1.0, 0.0), FLOOR_ID)
    for k, box in enumerate(scene.boxes):
        hit = _box(origin, d, np.array(box.lo), np.array(box.hi))
        if hit is not None:
            offer(hit[0], hit[1], scene.box_id(k))
    for k, sph in enumerate(scene.spheres):
        c = np.asarray(sph.centre, dtype=np.float64)
        oc = origin - c
        bq = float(np.dot(oc, d))
        disc = bq * bq - (float(np.dot(oc, oc)) - sph.radius ** 2)
        if disc >= 0:
            for t in (-bq - math.sqrt(disc), -bq + math.sqrt(disc)):
                if t >= t_min:
                    offer(t, (origin + t * d - c) / sph.radius, scene.sphere_id(k))
                    break
    return best


def _box(origin, d, lo, hi):
    """(t, outward face normal) where a ray enters an axis-aligned box (or leaves it, from inside)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / np.where(d == 0.0, 1e-300, d)
    t1, t2 = (lo - origin) * inv, (hi - origin) * inv
    tn, tf = np.minimum(t1, t2), np.maximum(t1, t2)
    t_near, t_far = float(tn.max()), float(tf.min())
    if t_far < max(t_near, 0.0):
        return None
    inside = t_near < 0.0
    t = t_far if inside else t_near
    axis = int(np.argmin(tf)) if inside else int(np.argmax(tn))
    n = np.zeros(3)
    n[axis] = 1.0 if (origin[axis] + t * d[axis]) > 0.5 * (lo[axis] + hi[axis]) else -1.0
    return t, n


_TREES: dict[int, tuple] = {}


def _tree(mesh):
    """The model's BVH (gpu/bvh.py, built once per loaded mesh) and its triangles."""
    key = id(mesh)
    if key not in _TREES:
        from ..gpu import bvh

        faces = mesh.indices.reshape(-1, 3).astype(np.int64)
        _TREES[key] = (bvh.build(mesh.positions, faces), faces)
        weakref.finalize(mesh, _TREES.pop, key, None)
    return _TREES[key]


def _model_hits(preset: Preset, origin: np.ndarray, d: np.ndarray, t_min: float):
    """(t, interpolated unit normal) of the nearest model triangle along the ray, if any."""
    from ..io.models import load_mesh
    from ..io.texels import cut_out

    mesh = load_mesh(preset.model_path())
    tree, faces = _tree(mesh)
    V = mesh.positions
    origin = np.asarray(origin, dtype=np.float64) - mesh.origin     # (the vertices are relative to mesh.origin)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / np.where(d == 0.0, 1e-300, d)
    best_t, best = math.inf, None
    stack = [0]
    while stack:
        node = stack.pop()
        t1, t2 = (tree.lo[node] - origin) * inv, (tree.hi[node] - origin) * inv
        t_near = float(np.minimum(t1, t2).max())
        t_far = float(np.maximum(t1, t2).min())
        if t_far < max(t_near, 0.0) or t_near > best_t:
            continue
        if tree.count[node] == 0:
            stack += [int(tree.first[node]), int(tree.first[node]) + 1]
            continue
        ids = tree.order[tree.first[node]: tree.first[node] + tree.count[node]]
        tri = faces[ids]
        v0 = V[tri[:, 0]].astype(np.float64)
        e1 = V[tri[:, 1]].astype(np.float64) - v0
        e2 = V[tri[:, 2]].astype(np.float64) - v0
        pv = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, pv)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_det = 1.0 / det
            tv = origin - v0
            u = np.einsum("ij,ij->i", tv, pv) * inv_det
            qv = np.cross(tv, e1)
            v = (qv @ d) * inv_det
            t = np.einsum("ij,ij->i", e2, qv) * inv_det
        # a single-sided face (the first mesh.single) is not drawn from behind: not picked there
        ok = (det != 0) & ~((ids < mesh.single) & (det < 0)) & (u >= 0) & (v >= 0) & (u + v <= 1) \
            & (t >= t_min) & (t < best_t)
        if ok.any() and mesh.surface is not None and mesh.surface.mask:   # a click goes through a cut-out
            ok[ok] = ~cut_out(mesh, ids[ok], u[ok], v[ok])
        if ok.any():
            k = int(np.argmin(np.where(ok, t, np.inf)))
            best_t = float(t[k])
            best = (tri[k], float(u[k]), float(v[k]), bool(det[k] < 0))
    if best is None:
        return []
    tri, u, v, behind = best
    N = mesh.normals.astype(np.float64)
    n = (1.0 - u - v) * N[tri[0]] + u * N[tri[1]] + v * N[tri[2]]
    if behind:                      # a double-sided face seen from behind: shaded with the normal reversed
        n = -n
    length = float(np.linalg.norm(n))
    return [(best_t, n / length if length > 0 else np.array([0.0, 1.0, 0.0]))]
