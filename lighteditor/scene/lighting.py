"""Definitions of the lighting model that the renderer, the float64 reference and the
editor share (docs/lighting-model.md): whether a light contributes, a spot's cone as
cosines (and when its edge is hard), the near-light rule's distance, unit vectors, and an
IES profile's frame (where its vertical and horizontal angles lie in the world)."""

from __future__ import annotations

import math

import numpy as np

from .lights import Light

__all__ = ["CONE_FALLOFFS", "HARD_EDGE_EPS", "NEAR_LIGHT_EPS", "blend_of_cone", "cone_cosines", "contributes",
           "inner_of_blend", "profile_frame", "profiled", "spot_ramp", "unit"]

HARD_EDGE_EPS = 1e-6   # ci - co below this: a hard spot edge (model definition)
NEAR_LIGHT_EPS = 1e-5  # a light this close to the surface uses L = N, att = 1/Kc


def contributes(light: Light) -> bool:
    return light.enabled and light.intensity > 0 and max(light.color) > 0


def cone_cosines(inner_deg: float, outer_deg: float) -> tuple[float, float, bool]:
    """(cos_inner, cos_outer, hard) for full opening angles in degrees."""
    ci = math.cos(math.radians(inner_deg) / 2.0)
    co = math.cos(math.radians(outer_deg) / 2.0)
    return ci, co, (ci - co) < HARD_EDGE_EPS


CONE_FALLOFFS = ("linear", "smooth")   # a spot's edge: the seed's ramp, Blender's smoothstep


def spot_ramp(t, smooth: bool):
    """A spot's factor from its linear ramp ``t`` (clamped to [0, 1] here): t itself, or
    Blender's smoothstep t^2 (3 - 2t) (Cycles ``spot_light_attenuation``). Numbers or arrays."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t) if smooth else t


def blend_of_cone(inner_deg: float, outer_deg: float) -> float:
    """Blender's spot blend for a smooth cone: (cos(inner/2) - cos(outer/2)) / (1 - cos(outer/2)),
    in [0, 1] (0 for a cone of 0 degrees)."""
    ci, co, _ = cone_cosines(inner_deg, outer_deg)
    return 0.0 if co >= 1.0 else min(max((ci - co) / (1.0 - co), 0.0), 1.0)


def inner_of_blend(outer_deg: float, blend: float) -> float:
    """The inner cone (full angle, degrees) where Blender's smoothstep reaches 1: cos(inner/2) =
    cos(outer/2) + (1 - cos(outer/2)) blend (Cycles: t = (cos - cos(size/2)) / ((1 - cos(size/2)) blend))."""
    co = math.cos(math.radians(outer_deg) / 2.0)
    ci = min(co + (1.0 - co) * min(max(float(blend), 0.0), 1.0), 1.0)
    return min(2.0 * math.degrees(math.atan2(math.sqrt(max(1.0 - ci * ci, 0.0)), ci)), float(outer_deg))


def unit(v) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)


def profiled(light) -> bool:
    """Whether a point or spot light is shaped by an IES profile (one has been read for it)."""
    return getattr(light, "profile", None) is not None


DOWN = np.array([0.0, -1.0, 0.0])


def profile_frame(direction, rotation_deg: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(X, Z, D): unit world vectors of a profile's horizontal angles 0 and 90 and of its
    vertical angle 0 (the light's direction D). For a light pointing straight down, angle 0
    lies along +x and 90 along -z (counter-clockwise seen from above); ``rotation_deg`` turns
    angle 0 toward where 90 was, first; then the frame turns with the light by the shortest
    rotation from (0, -1, 0) to D (for D straight up: half a turn about world x). Z = X x D."""
    r = math.radians(rotation_deg)
    x0 = np.array([math.cos(r), 0.0, -math.sin(r)])
    d = unit(direction)
    c = float(np.dot(DOWN, d))
    if c <= -1.0 + 1e-12:                         # straight up: half a turn about x
        x = x0 * np.array([1.0, -1.0, -1.0])
    else:                                         # Rodrigues, axis DOWN x d
        w = np.cross(DOWN, d)
        x = x0 + np.cross(w, x0) + np.cross(w, np.cross(w, x0)) / (1.0 + c)
    x = x - d * float(np.dot(x, d))
    x = x / np.linalg.norm(x)
    return x, np.cross(x, d), d
