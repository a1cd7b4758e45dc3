"""Definitions of the lighting model that the renderer, the float64 reference and the
editor share (docs/lighting-model.md): whether a light contributes, a spot's cone as
cosines (and when its edge is hard), the near-light rule's distance, unit vectors."""

from __future__ import annotations

import math

import numpy as np

from .lights import Light

__all__ = ["HARD_EDGE_EPS", "NEAR_LIGHT_EPS", "cone_cosines", "contributes", "unit"]

HARD_EDGE_EPS = 1e-6   # ci - co below this: a hard spot edge (model definition)
NEAR_LIGHT_EPS = 1e-5  # a light this close to the surface uses L = N, att = 1/Kc


def contributes(light: Light) -> bool:
    return light.enabled and light.intensity > 0 and max(light.color) > 0


def cone_cosines(inner_deg: float, outer_deg: float) -> tuple[float, float, bool]:
    """(cos_inner, cos_outer, hard) for full opening angles in degrees."""
    ci = math.cos(math.radians(inner_deg) / 2.0)
    co = math.cos(math.radians(outer_deg) / 2.0)
    return ci, co, (ci - co) < HARD_EDGE_EPS


def unit(v) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)
