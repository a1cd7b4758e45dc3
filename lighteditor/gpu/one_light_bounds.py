"""Bounds of one light over fixed pieces for edit frames (gpu/relight.py): the culling bounds
of gpu/culling.py for one point, spot or light with a size, with what does not depend on the
light computed once per set of pieces, material and eye; and which pieces must draw it."""

from __future__ import annotations

import math

import numpy as np

from ..scene.lighting import cone_cosines, profiled, spot_ramp, unit
from ..scene.lights import Material
from .culling import Pieces, _area_up, _cone_of, _window, encode_output
from .packing import light_range
from .profile_bounds import profile_bounds

__all__ = ["OneLightBounds", "keep_one"]


class OneLightBounds:
    """Upper bounds of one point or spot light over fixed pieces, for edit frames: the same
    bounds as ``_bounds`` (distance, facing, the specular cone towards the eye, the spot
    cone), with everything that does not depend on the light computed once per set of
    pieces, material and eye, so an edit costs a few dozen array operations."""

    def __init__(self, pieces: Pieces, material: Material, eye, kd_hi=None, ks_hi=None) -> None:
        """``kd_hi``, ``ks_hi``: the largest kd and ks per channel where they vary (a model's
        own colours and specular)."""
        self.pieces = pieces
        self.lo, self.hi, self.n = pieces.lo, pieces.hi, pieces.normal
        self.flat = np.any(self.n != 0, axis=1)
        self.hi_dot = np.sum(np.where(self.n > 0, self.n * self.lo, self.n * self.hi), axis=1)
        self.c, self.r = pieces.centre, pieces.radius
        self.kd = np.asarray(material.diffuse if kd_hi is None else kd_hi, dtype=np.float64)
        self.ks = np.asarray(material.specular if ks_hi is None else ks_hi, dtype=np.float64)
        self.shininess = material.shininess
        self.eye = np.asarray(eye, dtype=np.float64)
        ev = self.eye[None, :] - self.c
        self.v_axis, self.v_half = _cone_of(ev, np.linalg.norm(ev, axis=1), self.r)

    def up(self, light, kind: str) -> np.ndarray:
        if kind == "area":
            return _area_up([light], self.pieces, self.shininess, self.flat, self.kd, self.ks, self.eye)[0]
        # the operations of _positional_bounds, _facing, _spec_bound and _bounds for one light,
        # with np.minimum/np.maximum for np.clip (a tenth of its call overhead at this size)
        mn, mx = np.minimum, np.maximum
        p = np.asarray(light.position, dtype=np.float64)
        gap_to_box = p - mn(mx(p, self.lo), self.hi)
        dmin = np.sqrt(np.einsum("ij,ij->i", gap_to_box, gap_to_box))
        h_max = self.n @ p - self.hi_dot
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.where(dmin > 1e-12, mn(mx(h_max / dmin, 0.0), 1.0), 1.0)
            f_up = np.where(self.flat, np.where(h_max <= 0, 0.0, f), 1.0)
            a = light.attenuation
            att = _window(dmin, light_range(light)) / (a.constant + a.linear * dmin + a.quadratic * dmin * dmin)
            # the specular peak: R within a cone around the mirrored axis to the light, V around the eye's
            lv = p[None, :] - self.c
            dist = np.sqrt(np.einsum("ij,ij->i", lv, lv))
            l_axis = lv / dist[:, None]
            l_axis = np.where(np.isfinite(l_axis), l_axis, 0.0)
            l_half = np.where(dist > self.r, np.arcsin(mn(self.r / dist, 1.0)), math.pi)
            r_axis = 2.0 * np.einsum("ij,ij->i", l_axis, self.n)[:, None] * self.n - l_axis
            cos_rv = mn(mx(np.einsum("ij,ij->i", r_axis, self.v_axis), -1.0), 1.0)
            gap = mx(np.arccos(cos_rv) - l_half - self.v_half, 0.0)
            peak = np.where(gap < math.pi / 2, np.power(np.cos(mn(gap, math.pi / 2)), self.shininess), 0.0)
        spec = np.where(self.flat & (f_up > 0), mn(peak * (1 + 1e-6) + 1e-9, 1.0), np.where(f_up > 0, 1.0, 0.0))
        rad = np.multiply(light.color, light.intensity)
        up = np.max((rad * self.kd)[None, :] * f_up[:, None] + (rad * self.ks)[None, :] * spec[:, None], axis=1)
        up = up * att
        if kind == "spot":
            up = up * self._spot_up(p, unit(light.direction), light)
            if profiled(light):
                up = up * profile_bounds([light], self.pieces)[0][0]
        return up

    def _spot_up(self, p, d, light) -> np.ndarray:
        ci, co, hard = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
        v = self.c - p[None, :]
        dist = np.linalg.norm(v, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            cos_c = (v @ d) / dist
            half = np.arcsin(np.clip(self.r / dist, 0.0, 1.0))
        theta = np.arccos(np.clip(np.nan_to_num(cos_c, nan=1.0), -1.0, 1.0))
        inside = dist <= self.r * (1 + 1e-9)
        cmax = np.cos(np.where(inside, 0.0, np.maximum(theta - half, 0.0)))
        if hard:
            return (cmax >= co - 1e-6).astype(float)
        return spot_ramp((cmax + 1e-6 - co) / (ci - co), light.cone_falloff == "smooth")


def keep_one(up: np.ndarray, kept_low: np.ndarray, encoding: str, budget: float,
             exposure: float = 1.0) -> np.ndarray:
    """Pieces where one light of upper bound ``up``, drawn on its own over lists that keep
    ``kept_low``, must be evaluated for its dropped bound to stay within ``budget`` steps:
    encode(kept_low + up) - encode(kept_low) > budget (never where ``up`` is 0), radiance
    times ``exposure`` before the encoding."""
    err = (encode_output(kept_low + up, encoding, exposure) - encode_output(kept_low, encoding, exposure)) * 255.0
    return (up > 0) & (err > budget)
