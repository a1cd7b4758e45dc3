"""Shadow rays against the whole scene: the floor, boxes and spheres analytically and the
model's triangles through a hierarchy of its own (independent of gpu/bvh.py).
Mirrors shaders/include/shadows.glsl (floor_blocks, box_blocks, sphere_blocks,
model_blocks, visibility)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scene.lights import Preset
from .light_terms import _dot

# ---- the whole scene: primary and shadow rays -----------------------------------------
# Mirrors shaders/include/shadows.glsl (floor_blocks, box_blocks, sphere_blocks,
# model_blocks, visibility) and the impostor spheres of shaders/phong.glsl. The geometry
# comes from lighteditor/scene/builtin.py (the built-in scenes) or the model file's triangles
# (lighteditor/io/models.py, the float32 vertices and normals the renderer draws).

SHADOW_VISIBLE = 1e-4   # linear radiance: a light weaker than this hides no visible shadow edge


@dataclass
class Geometry:
    """What the rays meet: the built-in scene's floor, boxes and spheres, or a model."""

    builtin: object = None          # scenes.BuiltinScene
    vertices: np.ndarray | None = None   # (V, 3) float64 of the model's float32 vertices
    normals: np.ndarray | None = None    # (V, 3)
    faces: np.ndarray | None = None      # (F, 3) int
    model_eps: float = 0.0
    tree: object = None                  # TriangleTree over the model's triangles
    mesh: object = None                  # the models.Mesh (its own colours, for model_kd)
    single: int = 0                      # faces below this are single-sided (culled from behind)
    cut: object = None                   # cut(faces, u, v): the hits a face's alpha cuts out (MASK)
    opaque: int | None = None            # faces from this one on are blended (BLEND; None: none)
    ground: tuple | None = None          # (centre x, centre z, y, half size) of the ground square

    @classmethod
    def of(cls, preset: Preset) -> Geometry:
        from ..scene.builtin import BUILTIN

        if preset.scene != "model":
            return cls(builtin=BUILTIN[preset.scene])
        from ..io.models import load_mesh

        mesh = load_mesh(preset.model_path())
        cut = None
        if mesh.surface is not None and mesh.surface.mask:
            from .surface import cut_out

            cut = lambda f, u, v: cut_out(mesh, f, u, v)         # noqa: E731
        return cls.of_triangles(mesh.world_positions(), mesh.normals, mesh.indices.reshape(-1, 3), mesh, preset.ground,
                                mesh.single, cut, mesh.opaque if mesh.blended else None)

    @classmethod
    def of_triangles(cls, vertices, normals, faces, mesh=None, ground: bool = False, single: int = 0,
                     cut=None, opaque: int | None = None) -> Geometry:
        """A model given by its triangles (world space): tests build it from their own
        reading of a file, so that the reference does not share the loader it checks.
        ``mesh``: the models.Mesh whose own colours model_kd reads (None: the preset's).
        ``ground``: the square under it, as docs/preset-format.md defines it (computed
        here from these vertices: the lowest y, centred under the box's centre, half-size 5
        times the larger of its x and z extents, at least 1e-3). ``single``: the first
        ``single`` faces are single-sided (glTF's ``doubleSided`` false: not seen from behind;
        they still cast shadows); the rest are seen from both sides, the normal reversed
        behind. ``cut(faces, u, v)``: which hits (barycentrics u, v of the second and third
        corner) a face's alpha cuts out, for primary and shadow rays alike. ``opaque``: the faces
        from this one on are blended over the rest (``mesh``'s materials give their alpha);
        they cast shadows as opaque faces do."""
        vertices = np.asarray(vertices, dtype=np.float64)
        faces = np.asarray(faces).reshape(-1, 3).astype(np.int64)
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        eps = 1e-5 * float(np.linalg.norm(hi - lo) + 1e-30)
        square = None
        if ground:
            square = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[2] + hi[2]), lo[1],
                      max(5.0 * max(hi[0] - lo[0], hi[2] - lo[2]), 1e-3))
        return cls(vertices=vertices, normals=np.asarray(normals, dtype=np.float64), faces=faces, model_eps=eps,
                   tree=TriangleTree(vertices, faces), mesh=mesh, ground=square, single=int(single), cut=cut,
                   opaque=opaque)


def _safe_inverse(D: np.ndarray) -> np.ndarray:
    s = np.where(D >= 0.0, 1.0, -1.0)
    return 1.0 / np.where(np.abs(D) < 1e-30, s * 1e-30, D)


def box_blocks(lo, hi, P, invD, tmax) -> np.ndarray:
    t0 = (np.asarray(lo) - P) * invD
    t1 = (np.asarray(hi) - P) * invD
    enter = np.minimum(t0, t1).max(axis=-1)
    leave = np.maximum(t0, t1).min(axis=-1)
    return (enter <= leave) & (leave > 0.0) & (enter < tmax)


def sphere_blocks(centre, radius, P, D, tmax) -> np.ndarray:
    h = np.asarray(centre, dtype=np.float64) - P
    tca = _dot(h, D)
    q = h - tca[..., None] * D
    d2 = _dot(q, q)
    r2 = radius * radius
    thc = np.sqrt(np.maximum(r2 - d2, 0.0))
    return (d2 < r2) & (tca + thc > 0.0) & (tca - thc < tmax)


def floor_blocks(half, P, D, tmax) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -P[..., 1] / D[..., 1]
    x = P[..., 0] + t * D[..., 0]
    z = P[..., 2] + t * D[..., 2]
    return (D[..., 1] != 0.0) & (t > 0.0) & (t < tmax) & (np.abs(x) <= half) & (np.abs(z) <= half)


def _moller_trumbore(O, D, v0, e1, e2, cull=None):
    """t, u, v of rays (R, 3) against triangles (T, 3) as (R, T); t = inf where missed, and
    where ``cull`` (T,) marks a triangle seen from behind (det < 0: the ray meets its
    clockwise side)."""
    pv = np.cross(D[:, None, :], e2[None])
    det = _dot(e1[None], pv)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        inv = 1.0 / det
        tv = O[:, None, :] - v0[None]
        u = _dot(tv, pv) * inv
        qv = np.cross(tv, e1[None])
        v = _dot(D[:, None, :], qv) * inv
        t = _dot(e2[None], qv) * inv
    ok = (det != 0.0) & (u >= 0.0) & (u <= 1.0) & (v >= 0.0) & (u + v <= 1.0)
    if cull is not None:
        ok &= ~(cull[None] & (det < 0.0))
    return np.where(ok, t, np.inf), u, v


class TriangleTree:
    """The reference's own hierarchy over the model's triangles (independent of
    lighteditor/gpu/bvh.py, which feeds the GPU): median splits down to 16 triangles, and rays
    traverse it in batches, each node testing only the rays that reached it."""

    LEAF = 16

    def __init__(self, vertices: np.ndarray, faces: np.ndarray) -> None:
        tri = vertices[faces]
        self.v0, self.e1, self.e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
        self.lo_t, self.hi_t = tri.min(axis=1), tri.max(axis=1)
        self.cent = tri.mean(axis=1)
        self.root = self._build(np.arange(len(faces)))

    def _build(self, idx):
        lo, hi = self.lo_t[idx].min(axis=0), self.hi_t[idx].max(axis=0)
        if len(idx) <= self.LEAF:
            return (lo, hi, idx, None)
        c = self.cent[idx]
        axis = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
        order = idx[np.argsort(c[:, axis], kind="stable")]
        mid = len(order) // 2
        return (lo, hi, None, (self._build(order[:mid]), self._build(order[mid:])))

    @staticmethod
    def _reach(node, O, D, tmax):
        lo, hi = node[0], node[1]
        with np.errstate(divide="ignore", invalid="ignore"):
            invD = _safe_inverse(D)
            t0, t1 = (lo - O) * invD, (hi - O) * invD
        enter = np.minimum(t0, t1).max(axis=1)
        leave = np.maximum(t0, t1).min(axis=1)
        return (enter <= leave * (1 + 1e-12) + 1e-12) & (leave >= 0.0) & (enter <= tmax)

    def _leaves(self, O, D, limit, done=None):
        """Yield (rays, faces) for each leaf and the batch of rays that reach its box within
        ``limit`` (read as the caller updates it); rays flagged in ``done`` stop early."""
        stack = [(self.root, np.arange(len(O)))]
        while stack:
            node, rays = stack.pop()
            if done is not None:
                rays = rays[~done[rays]]
            rays = rays[self._reach(node, O[rays], D[rays], limit[rays])]
            if not len(rays):
                continue
            if node[3] is not None:
                stack += [(node[3][0], rays), (node[3][1], rays)]
                continue
            yield rays, node[2]

    @staticmethod
    def _uncut(t, f, u, v, cut):
        """t with the hits ``cut(faces, u, v)`` cuts out (alpha MASK) set to inf."""
        if cut is None:
            return t
        hit = np.isfinite(t)
        if hit.any():
            r, c = np.nonzero(hit)
            out = cut(f[c], u[r, c], v[r, c])
            t = t.copy()
            t[r[out], c[out]] = np.inf
        return t

    def nearest(self, O, D, accept, single: int = 0, cut=None):
        """Nearest hit per ray among those ``accept(rays, t)`` allows: (t, face, u, v); faces
        below ``single`` are single-sided (not met from behind); ``cut(faces, u, v)`` says
        which hits a face's alpha cuts out."""
        n = len(O)
        best = np.full(n, np.inf)
        face = np.full(n, -1)
        uv = np.zeros((n, 2))
        for rays, f in self._leaves(O, D, best):
            t, u, v = _moller_trumbore(O[rays], D[rays], self.v0[f], self.e1[f], self.e2[f],
                                       f < single if single else None)
            t = self._uncut(np.where(accept(rays, t), t, np.inf), f, u, v, cut)
            j = t.argmin(axis=1)
            rows = np.arange(len(rays))
            tj = t[rows, j]
            better = tj < best[rays]
            r = rays[better]
            best[r] = tj[better]
            face[r] = f[j[better]]
            uv[r, 0] = u[rows, j][better]
            uv[r, 1] = v[rows, j][better]
        return best, face, uv

    def any_hit(self, O, D, tmin, tmax, self_face, cut=None):
        """Rays meeting a triangle other than ``self_face`` at t in (tmin, tmax) (where
        ``cut`` does not cut the hit out)."""
        out = np.zeros(len(O), bool)
        for rays, f in self._leaves(O, D, tmax, out):
            t, u, v = _moller_trumbore(O[rays], D[rays], self.v0[f], self.e1[f], self.e2[f])
            t = np.where((t > tmin) & (t < tmax[rays, None]) & (f[None] != self_face[rays, None]), t, np.inf)
            hit = np.isfinite(self._uncut(t, f, u, v, cut))
            out[rays] |= hit.any(axis=1)
        return out


def model_blocks(geom: Geometry, P, D, tmax, self_face) -> np.ndarray:
    shape = P.shape[:-1]
    O, Dd = P.reshape(-1, 3), np.broadcast_to(D, P.shape).reshape(-1, 3)
    tm = np.broadcast_to(tmax, shape).reshape(-1).astype(np.float64)
    sf = np.broadcast_to(self_face, shape).reshape(-1)
    return geom.tree.any_hit(O, Dd, geom.model_eps, tm, sf, geom.cut).reshape(shape)


def visibility(geom: Geometry, P, L, dist, self_id, self_face) -> np.ndarray:
    """1 where the segment from P along unit L of length ``dist`` is free, else 0
    (the drawn object ``self_id`` skipped, as the shader's u_self)."""
    from ..scene.builtin import FLOOR_ID

    L = np.broadcast_to(L, P.shape)
    blocked = np.zeros(P.shape[:-1], bool)
    desc = geom.builtin
    if desc is not None:
        blocked |= (self_id != FLOOR_ID) & floor_blocks(desc.floor_half, P, L, dist)
        invL = _safe_inverse(L)
        for k, box in enumerate(desc.boxes):
            blocked |= (self_id != desc.box_id(k)) & box_blocks(box.lo, box.hi, P, invL, dist)
        for k, sph in enumerate(desc.spheres):
            blocked |= (self_id != desc.sphere_id(k)) & sphere_blocks(sph.centre, sph.radius, P, L, dist)
    else:
        todo = ~blocked
        if todo.any():
            d = np.broadcast_to(dist, blocked.shape)
            sf = np.broadcast_to(self_face, blocked.shape)
            blocked[todo] = model_blocks(geom, P[todo], L[todo], d[todo], sf[todo])
    return np.where(blocked, 0.0, 1.0)
