"""The float64 reference's per-light loops as they were before lighteditor/reference/blocked.py
(commit 7809447, before issue 22): one full-image pass per light. Kept here as the oracle the
blocked evaluation is held to (tests/test_blocked_reference.py), not used by the package."""

from __future__ import annotations

import numpy as np

from lighteditor.reference.light_terms import _att, _dot, _radiance, light_vector
from lighteditor.reference.scene_image import _light_terms
from lighteditor.scene.lighting import cone_cosines, contributes, unit
from lighteditor.scene.lights import AmbientLight, DirectionalLight, Preset, SpotLight


def shade_scene(preset: Preset, hits, geom):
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


def _discontinuities(preset: Preset, P: np.ndarray, N: np.ndarray, ks_max: float | None = None) -> np.ndarray:
    """Where the model itself jumps, so float32 noise on either side is not an error:
    a hard spot edge, grazing light (N.L = 0) where the specular term, which the
    model switches on at N.L > 0, is visible, and R.V = 0 when shininess < 1. ``ks_max``:
    the largest ks where it varies (a model's own specular, whose exponents are >= 1)."""
    out = np.zeros(P.shape[:-1], dtype=bool)
    E = np.asarray(preset.camera.position, dtype=np.float64)
    V = E - P
    V /= np.maximum(np.linalg.norm(V, axis=-1), 1e-300)[..., None]
    ks = max(max(preset.material.specular), ks_max or 0.0)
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
