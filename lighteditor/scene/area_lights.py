"""Lights with a size (issue 41): rect, disk, sphere and tube lights, as plain data, and the
definitions the renderer, the reference and the formats share (docs/lighting-model.md,
"Area lights").

Each emits a uniform radiance Le from its surface: a rect or disk from its side facing
``direction`` (USD's local -Z), a sphere and a tube (USD's CylinderLight: its side, not its
ends) outward. With ``normalize`` (the default) ``intensity`` is the light's intensity at
its peak, ``Le = intensity * color / A``, A its largest projected area (w h for a rect,
pi r^2 for a disk and a sphere, 2 r l for a tube seen side-on), so that a sphere shrunk to
nothing is a point light of the same intensity with inverse-square falloff, and a rect or
disk a point light of that intensity along its normal falling with the cosine away from it.
Without, ``intensity * color`` is Le itself (USD's unnormalized reading: bigger is brighter).
Area lights have no attenuation, range or profile: they fall off as the solid angle does.
They cast no shadows yet (the soft-shadows issue).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Union

import numpy as np

Vec3 = tuple[float, float, float]
AREA_TYPES = ("rect", "disk", "sphere", "tube")
SIZE_FIELDS = {"rect": ("width", "height"), "disk": ("radius",), "sphere": ("radius",),
               "tube": ("length", "radius")}


@dataclass
class RectLight:
    """A one-sided rectangle centred at ``position``, emitting along ``direction``; its
    ``width`` lies along ``tangent`` (made perpendicular to ``direction``), its ``height``
    along direction x tangent (:func:`frame`)."""

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: Vec3 = (0.0, 3.0, 0.0)
    direction: Vec3 = (0.0, -1.0, 0.0)
    tangent: Vec3 = (1.0, 0.0, 0.0)
    width: float = 1.0
    height: float = 1.0
    normalize: bool = True
    name: str = ""
    enabled: bool = True
    temperature_k: float | None = None
    group: str = ""
    type: Literal["rect"] = field(default="rect", init=False, repr=False)


@dataclass
class DiskLight:
    """A one-sided disk of ``radius`` centred at ``position``, emitting along ``direction``."""

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: Vec3 = (0.0, 3.0, 0.0)
    direction: Vec3 = (0.0, -1.0, 0.0)
    radius: float = 0.5
    normalize: bool = True
    name: str = ""
    enabled: bool = True
    temperature_k: float | None = None
    group: str = ""
    type: Literal["disk"] = field(default="disk", init=False, repr=False)


@dataclass
class SphereLight:
    """A sphere of ``radius`` centred at ``position``: a point light with a size."""

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: Vec3 = (0.0, 2.0, 0.0)
    radius: float = 0.1
    normalize: bool = True
    name: str = ""
    enabled: bool = True
    temperature_k: float | None = None
    group: str = ""
    type: Literal["sphere"] = field(default="sphere", init=False, repr=False)


@dataclass
class TubeLight:
    """The side of a cylinder of ``length`` and ``radius`` centred at ``position``, its axis
    along ``direction`` (USD's CylinderLight, local X); its ends do not emit."""

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: Vec3 = (0.0, 2.0, 0.0)
    direction: Vec3 = (1.0, 0.0, 0.0)
    length: float = 1.0
    radius: float = 0.05
    normalize: bool = True
    name: str = ""
    enabled: bool = True
    temperature_k: float | None = None
    group: str = ""
    type: Literal["tube"] = field(default="tube", init=False, repr=False)


AreaLight = Union[RectLight, DiskLight, SphereLight, TubeLight]
AREA_CLASSES: dict[str, type] = {"rect": RectLight, "disk": DiskLight, "sphere": SphereLight, "tube": TubeLight}


def is_area(light) -> bool:
    return getattr(light, "type", None) in AREA_CLASSES


def sized_spot(light) -> bool:
    """A spot light with a radius: a sphere light shaped by its cone."""
    return getattr(light, "type", None) == "spot" and getattr(light, "radius", 0.0) > 0.0


def drawn_with_size(light) -> bool:
    """Drawn by the lights-with-a-size path (shaders/include/area.glsl, reference/area_lights.py):
    a rect, disk, sphere or tube light, or a spot with a radius."""
    return is_area(light) or sized_spot(light)


def projected_area(light: AreaLight) -> float:
    """A: the light's largest projected area (what ``normalize`` divides by; a spot with a
    radius: its sphere's)."""
    if light.type == "rect":
        return light.width * light.height
    if light.type in ("disk", "sphere", "spot"):
        return math.pi * light.radius * light.radius
    return 2.0 * light.radius * light.length


def surface_area(light: AreaLight) -> float:
    """The emitting surface's area (what USD's ``normalize`` divides by): w h, pi r^2,
    4 pi r^2, 2 pi r l (a tube's side)."""
    if light.type == "sphere":
        return 4.0 * math.pi * light.radius * light.radius
    if light.type == "tube":
        return 2.0 * math.pi * light.radius * light.length
    return projected_area(light)


def radiance(light: AreaLight) -> np.ndarray:
    """Le (linear rgb): intensity * color, divided by :func:`projected_area` with ``normalize``."""
    c = light.intensity * np.asarray(light.color, dtype=np.float64)
    return c / projected_area(light) if getattr(light, "normalize", True) else c


def _unit(v) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)


def perpendicular(n: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to unit ``n`` (world x made perpendicular, or z)."""
    t = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    t = t - n * float(t @ n)
    return t / np.linalg.norm(t)


def frame(light: AreaLight) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(T, B, D): unit vectors, D the light's direction (a rect's or disk's normal, a tube's
    axis), T a rect's width axis (its ``tangent`` made perpendicular to D; for the others any
    perpendicular), B = D x T (a rect's height axis): T x B = D, so T then B turn counter-clockwise seen
    from where the light shines."""
    d = _unit(getattr(light, "direction", (0.0, -1.0, 0.0)))
    t = None
    if light.type == "rect":
        t = np.asarray(light.tangent, dtype=np.float64)
        t = t - d * float(t @ d)
        n = float(np.linalg.norm(t))
        t = t / n if n > 1e-12 else None
    if t is None:
        t = perpendicular(d)
    return t, np.cross(d, t), d


def tangent_problem(direction, tangent) -> str:
    """Why a rect's tangent cannot give its width axis ("" if it can): parallel to its direction."""
    d = _unit(direction)
    t = np.asarray(tangent, dtype=np.float64)
    n = float(np.linalg.norm(t))
    if n == 0 or float(np.linalg.norm(t - d * float(t @ d))) < 1e-9 * n:
        return "must not be parallel to direction"
    return ""


def parse_area(v: dict, path: str, kind: str, version: int, keys: set):
    """A rect, disk, sphere or tube light of a preset (format v5: scene/presets.py), ``keys``
    the fields it may have; _Invalid naming the first bad one."""
    from .preset_fields import _bool, _Invalid, _join, _number, _object, _vec3, light_common

    if version < 5:
        raise _Invalid(_join(path, "type"), f'{kind!r} lights need "version": 5 (this file says {version})')
    if "cast_shadows" in v:
        raise _Invalid(_join(path, "cast_shadows"), f"{kind} lights cast no shadows yet (their soft shadows are to come)")
    _object(v, path, keys)
    out = light_common(v, path)
    out.update(position=_vec3(v, "position", path), normalize=_bool(v, "normalize", path, True))
    if kind != "sphere":
        out["direction"] = _vec3(v, "direction", path, non_zero=True)
    for key in SIZE_FIELDS[kind]:
        out[key] = _number(v, key, path, minimum=0.0, exclusive_min=True)
    if kind == "rect":
        out["tangent"] = _vec3(v, "tangent", path, default=(1.0, 0.0, 0.0), non_zero=True)
        problem = tangent_problem(out["direction"], out["tangent"])
        if problem:
            raise _Invalid(_join(path, "tangent"), problem)
    return AREA_CLASSES[kind](**out)
