"""The plane scene without shadows, ray-cast at pixel centres as GL rasterisation samples
it (``render_plane``), and the mask of pixels whose 8-bit value is stable under a
sub-pixel shift (``smooth_mask``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..scene.camera import basis
from ..scene.lighting import contributes
from ..scene.lights import AmbientLight, PointLight, Preset, SpotLight
from .encode import encode, output_encoding, to_8bit
from .light_terms import _dot, shade

PLANE_HALF = 50.0


@dataclass
class PlaneImage:
    """Reference of the plane scene, rows top to bottom."""

    linear: np.ndarray      # (H, W, 3) float64 radiance on the plane, background elsewhere
    covered: np.ndarray     # (H, W) bool: the pixel centre sees the plane
    reliable: np.ndarray    # (H, W) bool: away from the plane's edges and hard spot edges
    encoding: object        # "srgb", "linear" or a view transform (reference/encode.py)
    exposure: float = 1.0   # 2^exposure_ev: radiance times this before the encoding

    @property
    def encoded(self) -> np.ndarray:
        return encode(self.linear * self.exposure, self.encoding)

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
    reliable &= ~_discontinuities(preset, Ps, N, where=covered)
    bg = np.asarray(preset.background, dtype=np.float64)
    linear = np.where(covered[..., None], lit, bg)
    return PlaneImage(linear=linear, covered=covered, reliable=reliable, encoding=output_encoding(preset),
                      exposure=2.0 ** preset.exposure_ev)


def _discontinuities(preset: Preset, P: np.ndarray, N: np.ndarray, ks_max: float | None = None,
                     where: np.ndarray | None = None, progress=None) -> np.ndarray:
    """Where the model itself jumps, so float32 noise on either side is not an error:
    a hard spot edge, grazing light (N.L = 0) where the specular term, which the
    model switches on at N.L > 0, is visible, and R.V = 0 when shininess < 1. ``ks_max``:
    the largest ks where it varies (a model's own specular, whose exponents are >= 1).
    ``where``: only these pixels are looked at (the others are False)."""
    from .blocked import discontinuities

    pick = np.ones(P.shape[:-1], bool) if where is None else np.asarray(where, bool)
    out = np.zeros(P.shape[:-1], bool)
    out[pick] = discontinuities(preset.lights, P[pick], N[pick], preset.camera.position, preset.material, ks_max,
                                progress)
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
        moved = encode(np.where(covered[..., None], lit, bg) * base.exposure, base.encoding)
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
        here = encode(shade(one, P, Nb) * base.exposure, base.encoding)
        for sign in (1.0, -1.0):
            moved = encode(shade(one, P + sign * delta, Nb) * base.exposure, base.encoding)
            ok &= ~covered | (np.abs(moved - here).max(axis=-1) * 255.0 < tolerance_steps)
    return ok
