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


def attenuation(att, d: np.ndarray) -> np.ndarray:
    kc, kl, kq = att.constant, att.linear, att.quadratic
    return 1.0 / (kc + kl * d + kq * d * d)


def spot_factor(cos_theta: np.ndarray, inner_deg: float, outer_deg: float) -> np.ndarray:
    ci, co, hard = cone_cosines(inner_deg, outer_deg)
    if hard:
        return (cos_theta >= co).astype(np.float64)
    return np.clip((cos_theta - co) / (ci - co), 0.0, 1.0)


def direct_light(radiance: np.ndarray, L: np.ndarray, N: np.ndarray, V: np.ndarray,
                 material: Material) -> np.ndarray:
    """radiance: (..., 3) or (3,); L, N, V unit (..., 3). Returns (..., 3)."""
    n_dot_l = _dot(N, L)
    R = 2.0 * n_dot_l[..., None] * N - L            # reflect(-L, N)
    r_dot_v = np.maximum(_dot(R, V), 0.0)
    lit = n_dot_l > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        spec = np.where(lit & (r_dot_v > 0.0), np.power(r_dot_v, material.shininess), 0.0)
    diff = np.where(lit, n_dot_l, 0.0)
    kd = np.asarray(material.diffuse, dtype=np.float64)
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
    return np.where(near, 1.0 / light.attenuation.constant, attenuation(light.attenuation, d))


def point_light(light: PointLight, P, N, V, material: Material) -> np.ndarray:
    L, d = light_vector(light.position, P, N)
    return direct_light(_radiance(light) * _att(light, d)[..., None], L, N, V, material)


def spot_light(light: SpotLight, P, N, V, material: Material) -> np.ndarray:
    L, d = light_vector(light.position, P, N)
    spot = spot_factor(_dot(-L, unit(light.direction)), light.inner_cone_deg, light.outer_cone_deg)
    return direct_light(_radiance(light) * (_att(light, d) * spot)[..., None], L, N, V, material)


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
