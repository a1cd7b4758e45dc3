"""The float64 twin of shaders/include/area.glsl's ``area_light``, by another route: not the
closed forms over the light's image, but quadrature over the light's own surface,

    Le * integral over the emitting surface facing P of (kd max(N.w, 0) + ks [N.w > 0] max(R.w, 0)^s)
         * cos_l / d^2 dA,        w = (q - P) / d, cos_l = n_q . (P - q) / d,

with composite Gauss-Legendre (``PANELS`` panels of ``NODES`` points a side, more as the
lobe narrows) in the surface's own coordinates: a rect's (x, y), a disk's polar (rho, phi),
the cap of a sphere that faces P (polar about the axis to P, out to acos(r / d)), the strip of
a tube's side that faces P (phi within acos(r / rho) of P's side, the whole length). Each is
exactly the part of the surface P sees (a convex emitter hides nothing of its own front), so
the integrand is smooth but for the horizon's and the lobe's kinks; the quadrature's own error
is measured by halving the panels (tests/test_area_lights.py)."""

from __future__ import annotations

import math

import numpy as np

from ..scene.area_lights import frame, perpendicular, radiance
from ..scene.lighting import cone_cosines, spot_ramp, unit

NODES = 4
PANELS = 24


def _cone(cos_theta: np.ndarray, light) -> np.ndarray:
    """A spot's factor at cos_theta from its axis (docs/lighting-model.md's spot column)."""
    ci, co, hard = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
    if hard:
        return (cos_theta >= co).astype(np.float64)
    return spot_ramp((cos_theta - co) / (ci - co), light.cone_falloff == "smooth")


def _rule(panels: int) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre on [0, 1]: (nodes, weights)."""
    x, w = np.polynomial.legendre.leggauss(NODES)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    k = np.arange(panels)[:, None]
    return ((k + x[None, :]) / panels).reshape(-1), np.tile(w / panels, panels)


MAX_PANELS = 160


def extent(light) -> float:
    """The radius of a ball about the light's centre that holds it."""
    if light.type == "rect":
        return 0.5 * math.hypot(light.width, light.height)
    if light.type == "tube":
        return math.hypot(0.5 * light.length, light.radius)
    return light.radius


def _panels(light, s: float, P: np.ndarray, panels: int | None) -> int:
    """Panels a side: more as the lobe narrows (its width goes as 1 / sqrt(s)) and as the light
    comes near the points (the integrand's peak is as wide as the nearest distance)."""
    if panels is not None:
        return panels
    e = extent(light)
    near = np.linalg.norm(P - np.asarray(light.position, dtype=np.float64), axis=-1).min() - e
    k = PANELS + 4.0 * math.sqrt(s) + 3.0 * e / max(near, 1e-3 * e)
    return int(min(k, MAX_PANELS))


def _unit_rows(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _surface(light, P: np.ndarray, panels: int):
    """Quadrature points on the part of the light's surface that faces each of the points P
    (m, 3): (q (m, k, 3), their unit normals (m, k, 3) or (k, 3), weights dA (m, k) or (k,))."""
    x, w = _rule(panels)
    X, Y = np.meshgrid(x, x, indexing="ij")
    W = np.outer(w, w).reshape(-1)
    X, Y = X.reshape(-1), Y.reshape(-1)
    c = np.asarray(light.position, dtype=np.float64)
    T, B, D = frame(light)
    if light.type == "rect":
        a, b = (X - 0.5) * light.width, (Y - 0.5) * light.height
        q = c + a[:, None] * T + b[:, None] * B
        return np.broadcast_to(q, (len(P),) + q.shape), D, W * light.width * light.height
    if light.type == "disk":
        rho, phi = X * light.radius, Y * 2.0 * math.pi
        q = c + rho[:, None] * (np.cos(phi)[:, None] * T + np.sin(phi)[:, None] * B)
        return np.broadcast_to(q, (len(P),) + q.shape), D, W * rho * light.radius * 2.0 * math.pi
    if light.type in ("sphere", "spot"):                  # (a spot with a radius: a sphere)
        r = light.radius
        to_p = P - c
        d = np.linalg.norm(to_p, axis=-1)
        A = to_p / d[:, None]
        E1 = np.array([perpendicular(a) for a in A])
        E2 = np.cross(A, E1)
        top = np.arctan2(np.sqrt(np.maximum(d * d - r * r, 0.0)), r)       # acos(r / d)
        beta = X[None, :] * top[:, None]
        phi = Y * 2.0 * math.pi
        n = (np.cos(beta)[..., None] * A[:, None, :]
             + np.sin(beta)[..., None] * (np.cos(phi)[None, :, None] * E1[:, None, :]
                                          + np.sin(phi)[None, :, None] * E2[:, None, :]))
        dA = W[None, :] * r * r * np.sin(beta) * top[:, None] * 2.0 * math.pi
        return c + r * n, n, dA
    # tube: its side, the arc facing P
    r, half = light.radius, 0.5 * light.length
    to_p = P - c
    along = to_p @ D
    rho = to_p - along[:, None] * D
    rl = np.linalg.norm(rho, axis=-1)
    E1 = rho / np.where(rl > 0, rl, 1.0)[:, None]
    E2 = np.cross(D, E1)
    delta = np.arctan2(np.sqrt(np.maximum(rl * rl - r * r, 0.0)), r)       # acos(r / rho)
    delta = np.where(rl > r, delta, 0.0)
    phi = (2.0 * X[None, :] - 1.0) * delta[:, None]
    z = (2.0 * Y - 1.0) * half
    n = np.cos(phi)[..., None] * E1[:, None, :] + np.sin(phi)[..., None] * E2[:, None, :]
    q = c + z[None, :, None] * D + r * n
    dA = W[None, :] * r * 2.0 * delta[:, None] * 2.0 * half
    return q, n, dA


def area_light(light, P: np.ndarray, N: np.ndarray, V: np.ndarray, kd, ks, shininess: float,
               panels: int | None = None, chunk: int = 64) -> np.ndarray:
    """The light's unshadowed term (m, 3) at points P (m, 3) with unit normals N and unit
    view vectors V (toward the eye); kd, ks (3,) or (m, 3)."""
    P = np.asarray(P, dtype=np.float64).reshape(-1, 3)
    N = np.asarray(N, dtype=np.float64).reshape(-1, 3)
    V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
    R = 2.0 * np.sum(N * V, axis=-1, keepdims=True) * N - V
    spec_on = np.any(np.asarray(ks) > 0)
    diff = np.zeros(len(P))
    spec = np.zeros(len(P))
    for i in range(0, len(P), chunk):
        sl = slice(i, i + chunk)
        q, n, dA = _surface(light, P[sl], _panels(light, shininess, P[sl], panels))
        v = q - P[sl, None, :]
        d2 = np.sum(v * v, axis=-1)
        d = np.sqrt(d2)
        w = v / d[..., None]
        cos_l = -np.sum(w * n, axis=-1) if n.ndim == 3 else -(w @ n)
        g = np.where(cos_l > 0.0, cos_l, 0.0) * dA / d2
        ndw = np.einsum("mkj,mj->mk", w, N[sl])
        lit = ndw > 0.0
        if light.type == "spot":          # the cone's factor of each direction (Cycles' sampled ray's)
            g = g * _cone(-(w @ unit(light.direction)), light)
        diff[sl] = np.sum(np.where(lit, ndw, 0.0) * g, axis=-1)
        if spec_on:
            rdw = np.einsum("mkj,mj->mk", w, R[sl])
            with np.errstate(invalid="ignore", divide="ignore"):
                lobe = np.where(lit & (rdw > 0.0), np.power(np.maximum(rdw, 0.0), shininess), 0.0)
            spec[sl] = np.sum(lobe * g, axis=-1)
    kd = np.asarray(kd, dtype=np.float64)
    ks = np.asarray(ks, dtype=np.float64)
    return radiance(light) * (kd * diff[:, None] + ks * spec[:, None])


def area_terms(light, P, N, V, kd, ks, shininess, panels: int | None = None) -> np.ndarray:
    """:func:`area_light` where the material may vary per point (a model's own kd, ks and
    exponents: ``shininess`` a number or (m,) array, grouped by its distinct values)."""
    s = np.asarray(shininess, dtype=np.float64)
    if s.ndim == 0:
        return area_light(light, P, N, V, kd, ks, float(s), panels)
    out = np.zeros((len(P), 3))
    kd = np.broadcast_to(np.asarray(kd, dtype=np.float64), (len(P), 3))
    ks = np.broadcast_to(np.asarray(ks, dtype=np.float64), (len(P), 3))
    for value in np.unique(s):
        at = s == value
        out[at] = area_light(light, P[at], N[at], V[at], kd[at], ks[at], float(value), panels)
    return out
