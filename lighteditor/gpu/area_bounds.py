"""Culling bounds of the lights with a size (rect, disk, sphere, tube, a spot with a radius:
shaders/include/area.glsl) over pieces (gpu/culling.py's boxes), numpy only.

A light of radiance Le whose points all lie within a ball of radius e about its centre c
gives a point x at distance d > e from c

    Le (kd tau_1 + ks tau_s),   tau_1 = int max(N.w, 0) dw <= min(Omega, pi),
                                 tau_s = int max(R.w, 0)^s dw <= min(Omega, 2 pi / (s + 1))

over the solid angle Omega it covers, and Omega is at most both

- the ball's: 2 pi (1 - sqrt(1 - e^2 / d^2)), and
- A_front / (d - e)^2, with A_front the most emitting area x can see (Omega = int cos / r^2 dA
  over it, cos <= 1, r >= d - e): a rect's w h, a disk's pi r^2, a sphere's hemisphere 2 pi r^2,
  a tube's half side pi r l (from outside a cylinder less than half of each circle faces x).

From below (flat pieces, the diffuse term only, the smallest channel): where every point y of
the ball is above the piece's plane, N.w >= (h_min - e) / (d_max + e) for every direction w to
the light (h_min: the least height of c over the piece's points); and Omega is at least a
sphere's 2 pi (1 - sqrt(1 - r^2 / d_max^2)), a rect's or disk's A cos_min / (d_max + e)^2 (its
every point within d_max + e, cos_min = the least D.(x - c) / (d_max + e) of the piece's
points x in front of it). Tubes and spots with a radius: 0. The lights with a size cast no
shadows yet (issue 45): what reaches is sure to arrive.

Flat pieces (one normal N) take three more factors: N.w <= (h_max + e) / (d - e) for every
direction w to the light (h_max: the greatest height of c over the piece's points), so
tau_1 <= Omega (h_max + e) / (d - e); a one-sided rect's or disk's Omega <= A cos_max / (d - e)^2
with cos_max = the greatest D.(x - c) over the piece / (d - e); and with the eye known, the lobe
max(R.w, 0)^s is at most cos(gap)^s, gap the angle between the cone of mirrored view directions
and the cone of directions to the light's ball (as gpu/culling.py's ``_spec_bound`` for a point).

Exact zeros: a flat piece whose plane has the whole ball behind it, and a piece wholly
behind a one-sided rect's or disk's plane. (A spot with a radius: gpu/culling.py multiplies
this by its cone's bound over the piece grown by the radius, as the directions from the
sphere's points to the piece lie in the cone from c to that grown piece.)
"""

from __future__ import annotations

import math

import numpy as np

from ..scene.area_lights import frame, radiance

__all__ = ["area_bounds", "area_lower", "ball_radius", "front_area", "reach"]


def ball_radius(x) -> float:
    """e: the radius of the ball about the light's position that holds all of it."""
    if x.type == "rect":
        return 0.5 * math.hypot(x.width, x.height)
    if x.type == "tube":
        return math.hypot(0.5 * x.length, x.radius)
    return float(x.radius)


def front_area(x) -> float:
    """The most emitting area one point can see (see the module's note)."""
    if x.type == "rect":
        return x.width * x.height
    if x.type == "disk":
        return math.pi * x.radius * x.radius
    if x.type == "tube":
        return math.pi * x.radius * x.length
    return 2.0 * math.pi * x.radius * x.radius          # a sphere, a spot's sphere


def _omega(d: np.ndarray, e: float, area: float) -> np.ndarray:
    """Upper bound of the solid angle the light covers from points at distance >= d from c."""
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip((e / d) ** 2, 0.0, 1.0)
        ball = 2.0 * math.pi * u / (1.0 + np.sqrt(1.0 - u))          # 2 pi (1 - sqrt(1 - u)), no cancellation
        near = area / (d - e) ** 2
    return np.where(d > e, np.minimum(np.minimum(ball, near), 2.0 * math.pi), 2.0 * math.pi)


def _corner_max(v: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """max over each box of v.x (a linear function: at a corner)."""
    return np.sum(np.where(v > 0, v * hi, v * lo), axis=1)


def area_bounds(group, pieces, shininess: float, flat: np.ndarray, kd_hi, ks_hi, peak=None) -> np.ndarray:
    """(L, P) upper bounds of each light with a size in ``group`` over each piece, the largest
    channel: ``flat`` (P,) marks the pieces with one exact normal (they take the material's
    ``shininess`` and the facing factors; the others a lobe of at most 2 pi); ``kd_hi``,
    ``ks_hi``: the largest kd and ks per channel; ``peak`` (L, P): the lobe's largest value
    toward the eye over each piece (gpu/culling.py's ``_spec_bound`` with the light's ball; None: 1)."""
    kd = np.asarray(kd_hi, dtype=np.float64)
    ks = np.asarray(ks_hi, dtype=np.float64)
    lo, hi, n = pieces.lo, pieces.hi, pieces.normal
    flat = np.asarray(flat, bool).reshape(-1)
    lobe = np.where(flat, 2.0 * math.pi / (float(shininess) + 1.0), 2.0 * math.pi)
    out = np.zeros((len(group), len(pieces)))
    # margins for float32 on the GPU: a zero is taken only clearly behind
    for i, x in enumerate(group):
        c = np.asarray(x.position, dtype=np.float64)
        e = ball_radius(x)
        d = np.linalg.norm(c - np.clip(c, lo, hi), axis=1)
        margin = 1e-5 * (1.0 + e + d + np.abs(c).max())
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.where(d > e, 1.0 / (d - e), np.inf)          # 1 / the least distance to the light
        area = front_area(x)
        behind = np.zeros(len(d), bool)
        if x.type in ("rect", "disk"):         # one-sided: nothing behind its own plane, cos_y <= cos_max
            dd = frame(x)[2]
            front = _corner_max(dd, lo, hi) - dd @ c
            behind = front < -margin
            area = area * np.clip((np.maximum(front, 0.0) + margin) * inv, 0.0, 1.0)
        omega = _omega(d, e, area)
        # N.(y - p) <= N.c + e - min over the box of N.p: the greatest height of the ball over the plane
        h_max = n @ c + _corner_max(-n, lo, hi)
        facing = np.where(flat, np.clip((h_max + e + margin) * inv, 0.0, 1.0), 1.0)
        lobe_peak = 1.0 if peak is None else np.where(flat, peak[i], 1.0)
        le = radiance(x)
        up = np.max(le[None, :] * (kd[None, :] * np.minimum(omega * facing, math.pi)[:, None]
                                   + ks[None, :] * (np.minimum(omega, lobe) * lobe_peak)[:, None]), axis=1)
        up = np.where((flat & (h_max + e < -margin)) | behind, 0.0, up)
        out[i] = up
    return out


def area_lower(group, pieces, flat: np.ndarray, kd_lo) -> np.ndarray:
    """(L, P) lower bounds of each light with a size in ``group`` over each piece, the smallest
    channel (see the module's note; ``kd_lo``: the smallest kd per channel)."""
    kd = np.asarray(kd_lo, dtype=np.float64)
    lo, hi, n = pieces.lo, pieces.hi, pieces.normal
    flat = np.asarray(flat, bool).reshape(-1)
    out = np.zeros((len(group), len(pieces)))
    for i, x in enumerate(group):
        if x.type not in ("rect", "disk", "sphere"):
            continue
        c = np.asarray(x.position, dtype=np.float64)
        e = ball_radius(x)
        far = np.where(np.abs(c - lo) > np.abs(c - hi), lo, hi)
        d_max = np.linalg.norm(c - far, axis=1)
        h_min = n @ c - _corner_max(n, lo, hi)           # N.c - max over the box of N.p
        cos_n = np.clip((h_min - e) / (d_max + e), 0.0, 1.0)
        if x.type == "sphere":
            u = np.clip((x.radius / np.maximum(d_max, x.radius)) ** 2, 0.0, 1.0)
            omega = 2.0 * math.pi * u / (1.0 + np.sqrt(1.0 - u))
        else:
            dd = frame(x)[2]
            front = -_corner_max(-dd, lo, hi) - dd @ c     # the least D.(p - c) over the box
            omega = x.width * x.height if x.type == "rect" else math.pi * x.radius * x.radius
            omega = omega * np.clip(front / (d_max + e), 0.0, 1.0) / (d_max + e) ** 2
        low = float(np.min(radiance(x) * kd)) * omega * cos_n * (1.0 - 1e-6)
        out[i] = np.where(flat, low, 0.0)
    return out


def reach(x, response: float, threshold: float) -> float:
    """Distance from the light's centre beyond which its bound (kd + ks at most ``response``)
    stays under ``threshold`` (the gizmo's reach: one 8-bit step above black), by bisection on
    the decreasing bound Le response Omega(d)."""
    e = ball_radius(x)
    area = front_area(x)
    peak = float(np.max(radiance(x))) * response

    def bound(d: float) -> float:
        return peak * float(_omega(np.array([d]), e, area)[0])

    if peak <= 0:
        return 0.0
    lo, hi = e, max(2.0 * e, 1e-6)
    while bound(hi) > threshold and hi < 1e12:
        lo, hi = hi, 2.0 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if bound(mid) > threshold else (lo, mid)
    return hi
