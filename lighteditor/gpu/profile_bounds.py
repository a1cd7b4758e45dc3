"""Culling's bounds of an IES profile over a piece (issue 32): the largest and smallest
value the profile takes at any direction from the light into the piece's bounding sphere.
The directions into a sphere lie within an angle ``half`` of the axis to its centre, so their
vertical angles lie in [theta - half, theta + half]; over a vertical interval the profile (its
planes' values interpolated, bilinearly) lies between the smallest and the largest table value
of the cells the interval touches, and is 0 outside the table's vertical range. The light's
lists then skip it where its profile is dark, and its lower bound is kept where it is sure."""

from __future__ import annotations

import numpy as np

from ..scene.lighting import unit

__all__ = ["profile_bounds"]

MARGIN_DEG = 1e-3        # the GPU's vertical angle is float32 (atan): a margin past it


def _envelope(profile):
    """(vertical angles, per vertical angle the largest and smallest value over every plane),
    over the peak; cached on the profile (it never changes once read)."""
    env = getattr(profile, "_envelope", None)
    if env is None:
        t = profile.candela / profile.peak
        vmax, vmin = t.max(axis=0), t.min(axis=0)
        n = len(vmax)
        # hi[a, b] / lo[a, b]: the largest / smallest of vmax / vmin over vertices a..b (b >= a)
        hi, lo = np.zeros((n, n)), np.ones((n, n))
        for a in range(n):
            hi[a, a:] = np.maximum.accumulate(vmax[a:])
            lo[a, a:] = np.minimum.accumulate(vmin[a:])
        env = (profile.vertical, hi, lo)
        profile._envelope = env
    return env


def profile_bounds(group, pieces) -> tuple[np.ndarray, np.ndarray]:
    """(upper, lower) bounds (L, P) of each light's profile over each piece; 1 and 1 for a
    light without a profile."""
    L, P = len(group), len(pieces)
    up, low = np.ones((L, P)), np.ones((L, P))
    c, r = pieces.centre, pieces.radius
    for k, light in enumerate(group):
        prof = getattr(light, "profile", None)
        if prof is None:
            continue
        p = np.asarray(light.position, dtype=np.float64)
        d = unit(light.direction)
        v = c - p
        dist = np.linalg.norm(v, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            cos_c = (v @ d) / dist
            half = np.degrees(np.arcsin(np.clip(r / dist, 0.0, 1.0)))
        theta = np.degrees(np.arccos(np.clip(np.nan_to_num(cos_c, nan=1.0), -1.0, 1.0)))
        inside = dist <= r * (1 + 1e-9)
        lo_t = np.where(inside, 0.0, np.maximum(theta - half - MARGIN_DEG, 0.0))
        hi_t = np.where(inside, 180.0, np.minimum(theta + half + MARGIN_DEG, 180.0))
        vs, hi, lo = _envelope(prof)
        # the cells [vs[i], vs[i + 1]] the interval touches: vertices i0..i1
        i0 = np.clip(np.searchsorted(vs, lo_t, side="right") - 1, 0, len(vs) - 1)
        i1 = np.clip(np.searchsorted(vs, hi_t, side="left"), 0, len(vs) - 1)
        outside = (hi_t < vs[0]) | (lo_t > vs[-1])
        i1 = np.maximum(i1, i0)
        seg_max, seg_min = hi[i0, i1], lo[i0, i1]
        partly_out = (lo_t < vs[0]) | (hi_t > vs[-1])
        up[k] = np.where(outside, 0.0, seg_max)
        low[k] = np.where(outside | partly_out, 0.0, seg_min)
    return up, low
