"""Float64 reference of the lighting model, mirroring shaders/include/*.glsl.

Each function has the name of its GLSL twin and works on arrays of points
(shape (..., 3)), so a mismatch with the GPU points at one function. It reads
the light objects directly (world space, not the packed origin-relative arrays)
so that it checks the packing as well. ``render_plane`` ray-casts the "plane"
scene at pixel centres, as GL rasterisation samples it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .camera import basis
from .lights import AmbientLight, DirectionalLight, Material, PointLight, Preset, SpotLight
from .packing import NEAR_LIGHT_EPS, cone_cosines, contributes, unit

PLANE_HALF = 50.0


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def attenuation(att, d: np.ndarray, range_: float | None = None) -> np.ndarray:
    """1 / (Kc + Kl d + Kq d^2), times glTF's window clamp(1 - (d/range)^4, 0, 1)^2 where the
    light has a range (the GLSL packs "none" as 1e30, where the window is exactly 1)."""
    kc, kl, kq = att.constant, att.linear, att.quadratic
    a = 1.0 / (kc + kl * d + kq * d * d)
    if range_ is None:
        return a
    x = d / range_
    w = np.clip(1.0 - x * x * x * x, 0.0, 1.0)
    return a * (w * w)


def spot_factor(cos_theta: np.ndarray, inner_deg: float, outer_deg: float) -> np.ndarray:
    ci, co, hard = cone_cosines(inner_deg, outer_deg)
    if hard:
        return (cos_theta >= co).astype(np.float64)
    return np.clip((cos_theta - co) / (ci - co), 0.0, 1.0)


def direct_light(radiance: np.ndarray, L: np.ndarray, N: np.ndarray, V: np.ndarray,
                 material: Material, kd: np.ndarray | None = None) -> np.ndarray:
    """radiance: (..., 3) or (3,); L, N, V unit (..., 3). Returns (..., 3). ``kd``: per point
    (..., 3) where it varies (the GLSL's g_kd: a model's own colours), else the diffuse."""
    n_dot_l = _dot(N, L)
    R = 2.0 * n_dot_l[..., None] * N - L            # reflect(-L, N)
    r_dot_v = np.maximum(_dot(R, V), 0.0)
    lit = n_dot_l > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        spec = np.where(lit & (r_dot_v > 0.0), np.power(r_dot_v, material.shininess), 0.0)
    diff = np.where(lit, n_dot_l, 0.0)
    kd = np.asarray(material.diffuse if kd is None else kd, dtype=np.float64)
    ks = np.asarray(material.specular, dtype=np.float64)
    return radiance * (kd * diff[..., None] + ks * spec[..., None])


def light_vector(light_pos, P: np.ndarray, N: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    Lv = np.asarray(light_pos, dtype=np.float64) - P
    d = np.linalg.norm(Lv, axis=-1)
    near = d < NEAR_LIGHT_EPS
    with np.errstate(divide="ignore", invalid="ignore"):
        L = np.where(near[..., None], N, Lv / np.where(near, 1.0, d)[..., None])
    return L, d


def _radiance(light) -> np.ndarray:
    return light.intensity * np.asarray(light.color, dtype=np.float64)


def _att(light, d: np.ndarray) -> np.ndarray:
    near = d < NEAR_LIGHT_EPS
    return np.where(near, 1.0 / light.attenuation.constant, attenuation(light.attenuation, d, light.range))


def point_light(light: PointLight, P, N, V, material: Material, kd=None) -> np.ndarray:
    L, d = light_vector(light.position, P, N)
    return direct_light(_radiance(light) * _att(light, d)[..., None], L, N, V, material, kd)


def spot_light(light: SpotLight, P, N, V, material: Material, kd=None) -> np.ndarray:
    L, d = light_vector(light.position, P, N)
    spot = spot_factor(_dot(-L, unit(light.direction)), light.inner_cone_deg, light.outer_cone_deg)
    return direct_light(_radiance(light) * (_att(light, d) * spot)[..., None], L, N, V, material, kd)


def shade(preset: Preset, P: np.ndarray, N: np.ndarray) -> np.ndarray:
    """Linear radiance (unclamped) at world points P with unit normals N."""
    E = np.asarray(preset.camera.position, dtype=np.float64)
    Vv = E - P
    dist = np.linalg.norm(Vv, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        V = np.where((dist > 0)[..., None], Vv / np.where(dist > 0, dist, 1.0)[..., None], N)
    m = preset.material
    kd = np.asarray(m.diffuse, dtype=np.float64)
    c = np.zeros(np.broadcast_shapes(P.shape, N.shape), dtype=np.float64)
    for light in preset.lights:
        if not contributes(light):
            continue
        if isinstance(light, AmbientLight):
            c = c + _radiance(light) * kd
        elif isinstance(light, DirectionalLight):
            L = np.broadcast_to(-unit(light.direction), c.shape)
            c = c + direct_light(_radiance(light), L, N, V, m)
        elif isinstance(light, PointLight):
            c = c + point_light(light, P, N, V, m)
        elif isinstance(light, SpotLight):
            c = c + spot_light(light, P, N, V, m)
    return c


def encode_srgb(c: np.ndarray) -> np.ndarray:
    c = np.asarray(c, dtype=np.float64)
    return np.where(c < 0.0031308, c * 12.92, 1.055 * np.power(np.maximum(c, 0.0031308), 1 / 2.4) - 0.055)


def encode(linear: np.ndarray, encoding: str) -> np.ndarray:
    """Clamp to [0, 1] and encode; float in [0, 1]."""
    c = np.clip(linear, 0.0, 1.0)
    return encode_srgb(c) if encoding == "srgb" else c


def to_8bit(encoded: np.ndarray) -> np.ndarray:
    return np.rint(np.clip(encoded, 0.0, 1.0) * 255.0).astype(np.uint8)


@dataclass
class PlaneImage:
    """Reference of the plane scene, rows top to bottom."""

    linear: np.ndarray      # (H, W, 3) float64 radiance on the plane, background elsewhere
    covered: np.ndarray     # (H, W) bool: the pixel centre sees the plane
    reliable: np.ndarray    # (H, W) bool: away from the plane's edges and hard spot edges
    encoding: str

    @property
    def encoded(self) -> np.ndarray:
        return encode(self.linear, self.encoding)

    @property
    def image8(self) -> np.ndarray:
        return to_8bit(self.encoded)


def pixel_rays(preset: Preset, width: int, height: int, jitter: tuple[float, float] = (0.0, 0.0)):
    """World-space ray directions (H, W, 3) through pixel centres, top row first."""
    r, u, b = basis(preset.camera)
    t = math.tan(math.radians(preset.camera.fov_y_deg) / 2.0)
    aspect = width / height
    xs = (np.arange(width) + 0.5 + jitter[0]) / width * 2.0 - 1.0
    ys = 1.0 - (np.arange(height) + 0.5 + jitter[1]) / height * 2.0
    X, Y = np.meshgrid(xs * t * aspect, ys * t)
    return X[..., None] * r + Y[..., None] * u - b


def _hit_plane(preset: Preset, rays: np.ndarray):
    E = np.asarray(preset.camera.position, dtype=np.float64)
    _, _, b = basis(preset.camera)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -E[1] / rays[..., 1]
    P = E + t[..., None] * rays
    depth = t * _dot(rays, -b)                     # distance along the view axis
    cam = preset.camera
    ok = (np.isfinite(t) & (t > 0) & (np.abs(P[..., 0]) <= PLANE_HALF)
          & (np.abs(P[..., 2]) <= PLANE_HALF) & (depth >= cam.near) & (depth <= cam.far))
    return P, ok


def render_plane(preset: Preset, width: int, height: int) -> PlaneImage:
    rays = pixel_rays(preset, width, height)
    P, covered = _hit_plane(preset, rays)
    # a pixel whose coverage changes under a tiny shift of its centre is on an edge
    all_covered, any_covered = covered.copy(), covered.copy()
    for jit in ((0.02, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.0, -0.02)):
        _, c2 = _hit_plane(preset, pixel_rays(preset, width, height, jit))
        all_covered &= c2
        any_covered |= c2
    reliable = all_covered | ~any_covered
    N = np.broadcast_to(np.array([0.0, 1.0, 0.0]), P.shape)
    Ps = np.where(covered[..., None], P, 0.0)
    lit = shade(preset, Ps, N)
    reliable &= ~_discontinuities(preset, Ps, N)
    bg = np.asarray(preset.background, dtype=np.float64)
    linear = np.where(covered[..., None], lit, bg)
    return PlaneImage(linear=linear, covered=covered, reliable=reliable, encoding=preset.encoding)


def _discontinuities(preset: Preset, P: np.ndarray, N: np.ndarray) -> np.ndarray:
    """Where the model itself jumps, so float32 noise on either side is not an error:
    a hard spot edge, grazing light (N.L = 0) where the specular term, which the
    model switches on at N.L > 0, is visible, and R.V = 0 when shininess < 1."""
    out = np.zeros(P.shape[:-1], dtype=bool)
    E = np.asarray(preset.camera.position, dtype=np.float64)
    V = E - P
    V /= np.maximum(np.linalg.norm(V, axis=-1), 1e-300)[..., None]
    ks = max(preset.material.specular)
    for light in preset.lights:
        if not contributes(light) or isinstance(light, AmbientLight):
            continue
        if isinstance(light, DirectionalLight):
            L = np.broadcast_to(-unit(light.direction), P.shape)
            scale = np.ones(P.shape[:-1])
        else:
            L, d = light_vector(light.position, P, N)
            scale = _att(light, d)
            if isinstance(light, SpotLight):
                ci, co, hard = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
                cos_theta = _dot(-L, unit(light.direction))
                if hard:
                    out |= np.abs(cos_theta - co) < 1e-4
                scale = scale * np.clip((cos_theta - co) / max(ci - co, 1e-6) + 1.0, 0.0, 1.0)
        n_dot_l = _dot(N, L)
        R = 2.0 * n_dot_l[..., None] * N - L
        r_dot_v = _dot(R, V)
        s = preset.material.shininess
        with np.errstate(under="ignore"):
            spec = np.power(np.maximum(r_dot_v, 0.0), s)
        radiance = light.intensity * max(light.color) * ks * scale
        # 1e-4 linear: a third of a step near black in sRGB
        out |= (np.abs(n_dot_l) < 1e-5) & (radiance * spec > 1e-4)
        # with s < 1, pow(x, s) jumps from 0 at R.V = 0 to visible values just above it
        out |= (n_dot_l > 0) & (np.abs(r_dot_v) < 1e-4) & (radiance * 1e-4**s > 1e-4)
    return out


def smooth_mask(preset: Preset, width: int, height: int, jitter_px: float = 1e-4,
                tolerance_steps: float = 0.25) -> np.ndarray:
    """Pixels where the reference is smooth at the scale of float32 positions.

    Two perturbations, each of a few float32 ulps: the sample moves by ``jitter_px``
    pixels across the surface, and off the surface along N by 2^-21 of its distance to
    the shading origin plus the light's (float32 positions relative to the origin carry
    that error; a light closer to a surface than that cannot be resolved). Where either
    changes the 8-bit value by ``tolerance_steps`` or more, the reference is not smooth."""
    base = render_plane(preset, width, height)
    enc = base.encoded
    ok = base.reliable.copy()
    N = np.array([0.0, 1.0, 0.0])
    bg = np.asarray(preset.background)
    for jit in ((jitter_px, 0.0), (-jitter_px, 0.0), (0.0, jitter_px), (0.0, -jitter_px)):
        P, covered = _hit_plane(preset, pixel_rays(preset, width, height, jit))
        lit = shade(preset, np.where(covered[..., None], P, 0.0), np.broadcast_to(N, P.shape))
        moved = encode(np.where(covered[..., None], lit, bg), preset.encoding)
        ok &= (np.abs(moved - enc).max(axis=-1) * 255.0 < tolerance_steps) & (covered == base.covered)
    P, covered = _hit_plane(preset, pixel_rays(preset, width, height))
    P = np.where(covered[..., None], P, 0.0)
    Nb = np.broadcast_to(N, P.shape)
    O = np.zeros(3)   # the shading origin of the built-in scenes
    to_origin = np.linalg.norm(P - O, axis=-1)
    for light in preset.lights:
        if not contributes(light) or isinstance(light, AmbientLight):
            continue
        one = Preset(scene=preset.scene, camera=preset.camera, material=preset.material,
                     encoding=preset.encoding, lights=[light])
        reach = to_origin + (np.linalg.norm(np.asarray(light.position) - O)
                          if isinstance(light, (PointLight, SpotLight)) else 0.0)
        delta = (2.0 ** -21 * reach)[..., None] * N
        here = encode(shade(one, P, Nb), preset.encoding)
        for sign in (1.0, -1.0):
            moved = encode(shade(one, P + sign * delta, Nb), preset.encoding)
            ok &= ~covered | (np.abs(moved - here).max(axis=-1) * 255.0 < tolerance_steps)
    return ok


# ---- the whole scene: primary and shadow rays -----------------------------------------
# Mirrors shaders/include/shadows.glsl (floor_blocks, box_blocks, sphere_blocks,
# model_blocks, visibility) and the impostor spheres of shaders/phong.glsl. The geometry
# comes from lighteditor/scenes.py (the built-in scenes) or the model file's triangles
# (lighteditor/models.py, the float32 vertices and normals the renderer draws).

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

    @classmethod
    def of(cls, preset: Preset) -> Geometry:
        from .scenes import BUILTIN

        if preset.scene != "model":
            return cls(builtin=BUILTIN[preset.scene])
        from .models import load_mesh

        mesh = load_mesh(preset.model_path())
        faces = mesh.indices.reshape(-1, 3).astype(np.int64)
        lo, hi = mesh.bounds
        eps = 1e-5 * float(np.linalg.norm(hi - lo) + 1e-30)
        vertices = mesh.positions.astype(np.float64)
        return cls(vertices=vertices, normals=mesh.normals.astype(np.float64), faces=faces, model_eps=eps,
                   tree=TriangleTree(vertices, faces), mesh=mesh)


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


def _moller_trumbore(O, D, v0, e1, e2):
    """t, u, v of rays (R, 3) against triangles (T, 3) as (R, T); t = inf where missed."""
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
    return np.where(ok, t, np.inf), u, v


class TriangleTree:
    """The reference's own hierarchy over the model's triangles (independent of
    lighteditor/bvh.py, which feeds the GPU): median splits down to 16 triangles, and rays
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

    def nearest(self, O, D, accept):
        """Nearest hit per ray among those ``accept(rays, t)`` allows: (t, face, u, v)."""
        n = len(O)
        best = np.full(n, np.inf)
        face = np.full(n, -1)
        uv = np.zeros((n, 2))
        for rays, f in self._leaves(O, D, best):
            t, u, v = _moller_trumbore(O[rays], D[rays], self.v0[f], self.e1[f], self.e2[f])
            t = np.where(accept(rays, t), t, np.inf)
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

    def any_hit(self, O, D, tmin, tmax, self_face):
        """Rays meeting a triangle other than ``self_face`` at t in (tmin, tmax)."""
        out = np.zeros(len(O), bool)
        for rays, f in self._leaves(O, D, tmax, out):
            t, _, _ = _moller_trumbore(O[rays], D[rays], self.v0[f], self.e1[f], self.e2[f])
            hit = (t > tmin) & (t < tmax[rays, None]) & (f[None] != self_face[rays, None])
            out[rays] |= hit.any(axis=1)
        return out


def model_blocks(geom: Geometry, P, D, tmax, self_face) -> np.ndarray:
    shape = P.shape[:-1]
    O, Dd = P.reshape(-1, 3), np.broadcast_to(D, P.shape).reshape(-1, 3)
    tm = np.broadcast_to(tmax, shape).reshape(-1).astype(np.float64)
    sf = np.broadcast_to(self_face, shape).reshape(-1)
    return geom.tree.any_hit(O, Dd, geom.model_eps, tm, sf).reshape(shape)


def visibility(geom: Geometry, P, L, dist, self_id, self_face) -> np.ndarray:
    """1 where the segment from P along unit L of length ``dist`` is free, else 0
    (the drawn object ``self_id`` skipped, as the shader's u_self)."""
    from .scenes import FLOOR_ID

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


@dataclass
class Hits:
    """Primary rays: per pixel the nearest surface in [near, far] of the view depth."""

    P: np.ndarray          # (H, W, 3) world point (0 where nothing is hit)
    N: np.ndarray          # (H, W, 3) unit shading normal
    obj: np.ndarray        # (H, W) occluder id (scenes.py), -1: background
    face: np.ndarray       # (H, W) model face, -1 elsewhere
    kd: np.ndarray | None = None   # (H, W, 3) kd per pixel (a model's own colours), None: the diffuse


def primary_hits(preset: Preset, geom: Geometry, width: int, height: int,
                 offset: tuple[float, float] = (0.0, 0.0)) -> Hits:
    E = np.asarray(preset.camera.position, dtype=np.float64)
    _, _, back = basis(preset.camera)
    fwd = -back
    rays = pixel_rays(preset, width, height, offset)
    D = rays / np.linalg.norm(rays, axis=-1, keepdims=True)
    cos_f = _dot(D, fwd)                                   # view depth per unit t
    near, far = preset.camera.near, preset.camera.far
    shape = D.shape[:-1]
    best = np.full(shape, np.inf)
    N = np.zeros(D.shape)
    obj = np.full(shape, -1)
    face = np.full(shape, -1)
    kd_img = None

    def offer(t, normal, oid, fid=None):
        nonlocal best
        depth = t * cos_f
        ok = np.isfinite(t) & (depth >= near) & (depth <= far) & (t < best)
        best = np.where(ok, t, best)
        N[ok] = np.broadcast_to(normal, D.shape)[ok]
        obj[ok] = oid
        if fid is not None:
            face[ok] = fid[ok]

    desc = geom.builtin
    if desc is not None:
        from .scenes import FLOOR_ID

        with np.errstate(divide="ignore", invalid="ignore"):
            t = -E[1] / D[..., 1]
        P = E + t[..., None] * D
        inside = (t > 0) & (np.abs(P[..., 0]) <= desc.floor_half) & (np.abs(P[..., 2]) <= desc.floor_half)
        offer(np.where(inside, t, np.inf), np.array([0.0, 1.0, 0.0]), FLOOR_ID)
        invD = _safe_inverse(D)
        for k, box in enumerate(desc.boxes):
            t0 = (np.asarray(box.lo) - E) * invD
            t1 = (np.asarray(box.hi) - E) * invD
            tn, tf = np.minimum(t0, t1), np.maximum(t0, t1)
            enter, leave = tn.max(axis=-1), tf.min(axis=-1)
            hit = enter <= leave
            ax_in, ax_out = tn.argmax(axis=-1), tf.argmin(axis=-1)
            for t_face, ax, sign in ((enter, ax_in, -1.0), (leave, ax_out, 1.0)):
                normal = np.zeros(D.shape)
                np.put_along_axis(normal, ax[..., None],
                                  (sign * np.sign(np.take_along_axis(D, ax[..., None], -1))), axis=-1)
                # the outward normal of the face: -sign(D) where the ray enters, +sign(D) where it leaves
                offer(np.where(hit, t_face, np.inf), normal, desc.box_id(k))
        for k, sph in enumerate(desc.spheres):
            C = np.asarray(sph.centre, dtype=np.float64)
            h = C - E
            tca = _dot(h, D)
            q = h - tca[..., None] * D
            d2 = _dot(q, q)
            miss = d2 >= sph.radius ** 2
            thc = np.sqrt(np.maximum(sph.radius ** 2 - d2, 0.0))
            for t_s in (tca - thc, tca + thc):      # the nearer in front of the near plane, else the farther
                t_s = np.where(miss, np.inf, t_s)
                Ps = E + t_s[..., None] * D
                normal = (Ps - C) / sph.radius
                offer(t_s, np.where(np.isfinite(Ps), normal, 0.0), desc.sphere_id(k))
    else:
        from .scenes import MODEL_ID

        flatD = D.reshape(-1, 3)
        O = np.ascontiguousarray(np.broadcast_to(E, flatD.shape))
        cf = cos_f.reshape(-1)

        def in_view(rays, t):
            depth = t * cf[rays, None]
            return (depth >= near) & (depth <= far)

        t_best, f_best, uv = geom.tree.nearest(O, flatD, in_view)
        hit = f_best >= 0
        nv = geom.normals[geom.faces[np.maximum(f_best, 0)]]           # (R, 3, 3)
        n = (1.0 - uv[:, 0] - uv[:, 1])[:, None] * nv[:, 0] + uv[:, 0:1] * nv[:, 1] + uv[:, 1:2] * nv[:, 2]
        length = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.where(length > 0, n / np.where(length > 0, length, 1.0), [0.0, 1.0, 0.0])
        best = np.where(hit, t_best, np.inf).reshape(shape)
        N = np.where(hit[:, None], n, 0.0).reshape(D.shape)
        obj = np.where(hit, MODEL_ID, -1).reshape(shape)
        face = f_best.reshape(shape)
        if preset.material.model_colors and geom.mesh is not None and geom.mesh.colors is not None:
            kd = model_kd(geom.mesh, geom.faces[np.maximum(f_best, 0)], uv, preset.material.diffuse)
            kd_img = np.where(hit[:, None], kd, 0.0).reshape(D.shape)
    covered = np.isfinite(best)
    P = np.where(covered[..., None], E + np.where(covered, best, 0.0)[..., None] * D, 0.0)
    return Hits(P=P, N=N, obj=obj, face=face, kd=kd_img)


# ---- the model's own colours: shaders/include/model_kd.glsl ------------------------------
def srgb_decode(c: np.ndarray) -> np.ndarray:
    from .models import srgb_decode as decode

    return decode(c)


def texel(mesh, tex: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear RGB of texel (x, y) (y from the top row) of each point's texture."""
    i = tex[:, 0] + y * tex[:, 1] + x
    return srgb_decode(mesh.texels[i, :3] / 255.0)


def wrap(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    return (i - n * np.floor(i / n)).astype(np.int64)


def base_color_texture(mesh, uv: np.ndarray, tex: np.ndarray) -> np.ndarray:
    """Bilinear (texel centres at half-integers, REPEAT) of the decoded texels, (R, 3)."""
    w, h = tex[:, 1].astype(np.float64), tex[:, 2].astype(np.float64)
    x = uv[:, 0] * w - 0.5
    y = (1.0 - uv[:, 1]) * h - 0.5
    fx, fy = np.floor(x), np.floor(y)
    tx, ty = (x - fx)[:, None], (y - fy)[:, None]
    x0, x1, y0, y1 = wrap(fx, w), wrap(fx + 1.0, w), wrap(fy, h), wrap(fy + 1.0, h)
    top = texel(mesh, tex, x0, y0) * (1.0 - tx) + texel(mesh, tex, x1, y0) * tx
    bottom = texel(mesh, tex, x0, y1) * (1.0 - tx) + texel(mesh, tex, x1, y1) * tx
    return top * (1.0 - ty) + bottom * ty


def model_kd(mesh, tri: np.ndarray, bary: np.ndarray, diffuse) -> np.ndarray:
    """kd at points on triangles ``tri`` (R, 3) vertex indices with barycentrics ``bary``
    (R, 2: the weights of the second and third vertex): the vertex colours and UVs
    interpolated, the mesh's flags and texture from its first vertex (all equal)."""
    w = np.stack([1.0 - bary[:, 0] - bary[:, 1], bary[:, 0], bary[:, 1]], axis=1)[..., None]
    color = np.sum(w * mesh.colors[tri].astype(np.float64), axis=1)
    uv = np.sum(w * mesh.uvs[tri].astype(np.float64), axis=1)
    tex = mesh.tex[tri[:, 0]].astype(np.int64)
    kd = np.where(tex[:, 3:4] != 0, color, np.asarray(diffuse, dtype=np.float64))
    textured = tex[:, 1] > 0
    if textured.any():
        kd[textured] *= base_color_texture(mesh, uv[textured], tex[textured])
    return kd


def _light_terms(preset: Preset, light, P, N, V, geom: Geometry | None, hits: Hits | None):
    """(contribution, L, dist, shadow bit or None) of one direct light at P."""
    m = preset.material
    kd = None if hits is None else hits.kd
    if isinstance(light, DirectionalLight):
        L = np.broadcast_to(-unit(light.direction), P.shape)
        c = direct_light(_radiance(light), L, N, V, m, kd)
        dist = np.full(P.shape[:-1], 3.0e38)
    elif isinstance(light, PointLight):
        L, dist = light_vector(light.position, P, N)
        c = point_light(light, P, N, V, m, kd)
    else:
        L, dist = light_vector(light.position, P, N)
        c = spot_light(light, P, N, V, m, kd)
    vis = None
    if geom is not None and light.cast_shadows:
        vis = np.ones(P.shape[:-1])
        need = (c.max(axis=-1) > 0.0) & (hits.obj >= 0)
        if need.any():
            vis[need] = visibility(geom, P[need], L[need], dist[need], hits.obj[need], hits.face[need])
        visible = c.max(axis=-1) > SHADOW_VISIBLE
        c = c * vis[..., None]
        vis = np.where(visible, vis, 1.0)     # for the boundary mask: only shadows that show
    return c, L, dist, vis


def shade_scene(preset: Preset, hits: Hits, geom: Geometry | None):
    """Linear radiance at the hit points (background elsewhere), with shadows where
    ``geom`` is given, and per casting light its visibility (for the boundary mask)."""
    P, N = hits.P, hits.N
    covered = hits.obj >= 0
    Nn = np.where(covered[..., None], N, [0.0, 1.0, 0.0])
    E = np.asarray(preset.camera.position, dtype=np.float64)
    Vv = E - P
    dist = np.linalg.norm(Vv, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        V = np.where((dist > 0)[..., None], Vv / np.where(dist > 0, dist, 1.0)[..., None], Nn)
    kd = np.asarray(preset.material.diffuse, dtype=np.float64) if hits.kd is None else hits.kd
    c = np.zeros(P.shape)
    bits = []
    for light in preset.lights:
        if not contributes(light):
            continue
        if isinstance(light, AmbientLight):
            c = c + _radiance(light) * kd
            continue
        term, _, _, vis = _light_terms(preset, light, P, Nn, V, geom, hits)
        c = c + term
        if vis is not None:
            bits.append(vis)
    bg = np.asarray(preset.background, dtype=np.float64)
    return np.where(covered[..., None], c, bg), bits


@dataclass
class SceneImage:
    """Reference of any scene (rows top to bottom); with several samples, ``linear`` is the
    mean of the samples' radiance clamped to [0, 1]."""

    linear: np.ndarray
    covered: np.ndarray     # (H, W) the pixel centre sees geometry
    reliable: np.ndarray    # (H, W) where the test compares (see render_scene)
    encoding: str
    samples: int = 1

    encoded = PlaneImage.encoded
    image8 = PlaneImage.image8


def _edges(a: np.ndarray) -> np.ndarray:
    """Pixels whose value differs from a 4-neighbour's."""
    out = np.zeros(a.shape[:2], bool)
    dx = np.any((a[:, 1:] != a[:, :-1]).reshape(a.shape[0], a.shape[1] - 1, -1), axis=-1)
    dy = np.any((a[1:] != a[:-1]).reshape(a.shape[0] - 1, a.shape[1], -1), axis=-1)
    out[:, 1:] |= dx
    out[:, :-1] |= dx
    out[1:] |= dy
    out[:-1] |= dy
    return out


def _dilate(mask: np.ndarray, r: int) -> np.ndarray:
    h, w = mask.shape
    out = mask.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            shifted = np.zeros_like(mask)
            ys = slice(max(0, dy), h + min(0, dy))
            xs = slice(max(0, dx), w + min(0, dx))
            yd = slice(max(0, -dy), h + min(0, -dy))
            xd = slice(max(0, -dx), w + min(0, -dx))
            shifted[yd, xd] = mask[ys, xs]
            out |= shifted
    return out


def _fold_lines(hits: Hits, width: int) -> np.ndarray:
    """Within one object, neighbours on different surfaces (a model occluding itself):
    the neighbour's point lies far off this pixel's tangent plane."""
    P, N = hits.P, hits.N
    out = np.zeros(P.shape[:2], bool)
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(1, None), slice(None, -1)
        d = P[tuple(a)] - P[tuple(b)]
        dist = np.linalg.norm(d, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            off = np.maximum(np.abs(_dot(d, N[tuple(a)])), np.abs(_dot(d, N[tuple(b)]))) / dist
        both = (hits.obj[tuple(a)] >= 0) & (hits.obj[tuple(b)] >= 0)
        fold = both & (dist > 0) & (off > 0.3)
        out[tuple(a)] |= fold
        out[tuple(b)] |= fold
    return out


def render_scene(preset: Preset, width: int, height: int, samples: int = 1, shadows: bool = True,
                 margin_px: int = 2) -> SceneImage:
    """Ray-cast the whole scene (floor, boxes, spheres or the model) with shadow rays.

    With one sample: ``reliable`` excludes pixels within ``margin_px`` of an object's
    outline, of a shadow's boundary and of a hard spot edge, and where the model itself is
    discontinuous (see ``_discontinuities``). With several, ``linear`` is the mean over
    the same sample positions as the renderer (lighteditor/samples.py) of the clamped
    radiance, and ``reliable`` excludes only pixels where a sample lies within 0.02 px of
    an outline or shadow boundary, or on a discontinuity (outlines themselves are compared)."""
    from .samples import sample_offsets

    geom = Geometry.of(preset)
    shadow_geom = geom if shadows else None
    offsets = sample_offsets(samples)
    acc = np.zeros((height, width, 3))
    reliable = np.ones((height, width), bool)
    covered = None
    for off in offsets:
        hits = primary_hits(preset, geom, width, height, off)
        linear, bits = shade_scene(preset, hits, shadow_geom)
        bad = _discontinuities(preset, np.where((hits.obj >= 0)[..., None], hits.P, 0.0),
                               np.where((hits.obj >= 0)[..., None], hits.N, [0.0, 1.0, 0.0])) & (hits.obj >= 0)
        if samples == 1:
            ident = np.stack([hits.obj] + [b for b in bits], axis=-1)
            edge = _edges(ident) | _fold_lines(hits, width) | _spot_edges(preset, hits)
            reliable = ~_dilate(edge | bad, margin_px)
            covered = hits.obj >= 0
            return SceneImage(linear, covered, reliable, preset.encoding, 1)
        acc += np.clip(linear, 0.0, 1.0)
        if covered is None:
            covered = hits.obj >= 0
        reliable &= ~bad
        for jit in ((0.02, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.0, -0.02)):
            h2 = primary_hits(preset, geom, width, height, (off[0] + jit[0], off[1] + jit[1]))
            _, bits2 = shade_scene(preset, h2, shadow_geom)
            same = h2.obj == hits.obj
            for b1, b2 in zip(bits, bits2):
                same &= b1 == b2
            reliable &= same
    return SceneImage(acc / len(offsets), covered, reliable, preset.encoding, samples)


def _spot_edges(preset: Preset, hits: Hits) -> np.ndarray:
    """Pixels on either side of a hard spot edge (the cone's inside bit changes)."""
    bits = []
    for light in preset.lights:
        if isinstance(light, SpotLight) and contributes(light):
            _, co, hard = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
            if hard:
                L, _ = light_vector(light.position, hits.P, hits.N)
                bits.append(_dot(-L, unit(light.direction)) >= co)
    if not bits:
        return np.zeros(hits.obj.shape, bool)
    return _edges(np.stack(bits, axis=-1))
