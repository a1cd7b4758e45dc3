"""The Phong terms of one light: attenuation, spot cone, direct light, the light vector
(with the near-light rule), and ``shade``, every light of a preset at points P with normals N.
Mirrors shaders/include/light_terms.glsl function by function, with the same names."""

from __future__ import annotations

import numpy as np

from ..scene.area_lights import drawn_with_size
from ..scene.lighting import NEAR_LIGHT_EPS, cone_cosines, contributes, profile_frame, unit
from ..scene.lights import AmbientLight, DirectionalLight, Material, PointLight, Preset, SpotLight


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


def spot_factor(cos_theta: np.ndarray, inner_deg: float, outer_deg: float, falloff: str = "linear") -> np.ndarray:
    """The cone: 1 inside the inner cone, 0 outside the outer; between, the linear ramp t in
    cos(theta), or for a ``smooth`` falloff Blender's smoothstep t^2 (3 - 2t)."""
    ci, co, hard = cone_cosines(inner_deg, outer_deg)
    if hard:
        return (cos_theta >= co).astype(np.float64)
    t = np.clip((cos_theta - co) / (ci - co), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t) if falloff == "smooth" else t


def direct_light(radiance: np.ndarray, L: np.ndarray, N: np.ndarray, V: np.ndarray,
                 material: Material, kd: np.ndarray | None = None, ks: np.ndarray | None = None,
                 shininess: np.ndarray | None = None) -> np.ndarray:
    """radiance: (..., 3) or (3,); L, N, V unit (..., 3). Returns (..., 3). ``kd``, ``ks``
    (..., 3) and ``shininess`` (...): per point where they vary (the GLSL's g_kd, g_ks,
    g_shininess: a model's own colours and specular), else the material's."""
    n_dot_l = _dot(N, L)
    R = 2.0 * n_dot_l[..., None] * N - L            # reflect(-L, N)
    r_dot_v = np.maximum(_dot(R, V), 0.0)
    lit = n_dot_l > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = material.shininess if shininess is None else shininess
        spec = np.where(lit & (r_dot_v > 0.0), np.power(r_dot_v, s), 0.0)
    diff = np.where(lit, n_dot_l, 0.0)
    kd = np.asarray(material.diffuse if kd is None else kd, dtype=np.float64)
    ks = np.asarray(material.specular if ks is None else ks, dtype=np.float64)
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


def ies_factor(light, out_dir: np.ndarray) -> np.ndarray:
    """A profiled light's IES profile (over its peak) toward unit ``out_dir`` (light to point):
    the angles in the light's frame (scene/lighting.profile_frame), the table as written, folded
    by its symmetry (io/ies/lm63.py's IesProfile.shape). 1 without a profile."""
    if light.profile is None:
        return np.ones(out_dir.shape[:-1])
    X, Z, D = profile_frame(light.direction, light.ies_rotation_deg)
    along, x, z = out_dir @ D, out_dir @ X, out_dir @ Z
    theta = np.degrees(np.arctan2(np.hypot(x, z), along))
    phi = np.mod(np.degrees(np.arctan2(z, x)), 360.0)
    return light.profile.shape(theta, phi)


def point_light(light: PointLight, P, N, V, material: Material, kd=None, ks=None, shininess=None) -> np.ndarray:
    L, d = light_vector(light.position, P, N)
    att = _att(light, d) * ies_factor(light, -L)
    return direct_light(_radiance(light) * att[..., None], L, N, V, material, kd, ks, shininess)


def spot_light(light: SpotLight, P, N, V, material: Material, kd=None, ks=None, shininess=None) -> np.ndarray:
    L, d = light_vector(light.position, P, N)
    spot = spot_factor(_dot(-L, unit(light.direction)), light.inner_cone_deg, light.outer_cone_deg,
                       light.cone_falloff)
    spot = spot * ies_factor(light, -L)
    return direct_light(_radiance(light) * (_att(light, d) * spot)[..., None], L, N, V, material, kd, ks,
                        shininess)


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
        elif isinstance(light, SpotLight) and not drawn_with_size(light):
            c = c + spot_light(light, P, N, V, m)
        elif drawn_with_size(light):                      # over the light's surface (area_lights.py)
            from .area_lights import area_light

            shape = np.broadcast_shapes(P.shape, N.shape)
            Pb, Nb, Vb = (np.broadcast_to(a, shape).reshape(-1, 3) for a in (P, N, V))
            c = c + area_light(light, Pb, Nb, Vb, kd, np.asarray(m.specular, dtype=np.float64),
                               m.shininess).reshape(shape)
    return c
