"""The placement tools: one light moved or aimed from picked points, in float64.

- **target**: a spot, rect, disk or directional light aims at the point (a spot, rect or
  disk from where it is; a directional light from its gizmo's anchor, so the gizmo points at
  the click);
- **specular**: the light goes where its Phong highlight, seen from the camera, peaks at the
  point: onto the view ray mirrored about the normal, at its current distance from the point
  (a spot, rect or disk also aims at it: a rect's highlight is then centred there); a
  directional light takes the mirrored direction;
- **diffuse**: onto the surface normal at its current distance (a spot aims back at the
  point; a directional light shines along -N);
- **shadow**: onto the line from the shadow point through the occluder point, past the
  occluder at its current distance from it (a spot aims along it; directional: along it).

Each returns the new (position, direction) of the light; ``place`` applies one to a preset
copy. Errors are ValueError saying which light, which mode and why."""

from __future__ import annotations

import numbers

import numpy as np

from ..scene import camera as cam
from ..scene.area_lights import DiskLight, RectLight, SphereLight, TubeLight
from ..scene.lighting import profiled, unit
from ..scene.lights import AmbientLight, DirectionalLight, PointLight, Preset, SpotLight
from .picking import Hit, pick

__all__ = ["MODES", "apply", "check", "directional_anchor", "light_origin", "place_from_hits", "place_light"]

MODES = ("target", "specular", "diffuse", "shadow")
_PLACED = (PointLight, SpotLight, DirectionalLight, RectLight, DiskLight, SphereLight, TubeLight)
_FITS = {"target": (SpotLight, DirectionalLight, RectLight, DiskLight), "specular": _PLACED, "diffuse": _PLACED,
         "shadow": _PLACED}
_POSITIONED = (PointLight, SpotLight, RectLight, DiskLight, SphereLight, TubeLight)


def _aims(light) -> bool:
    """Whether placing the light turns it too: a spot, a rect or disk light (its face turned to
    the point), or a point light shaped by an IES profile (its vertical angle 0 is aimed at the
    point, as a spot's axis)."""
    return isinstance(light, (SpotLight, RectLight, DiskLight)) or profiled(light)


def _tuple(v) -> tuple[float, float, float]:
    return tuple(float(x) for x in v)


def _distance(light, point: np.ndarray, fallback: float) -> float:
    if isinstance(light, _POSITIONED):
        d = float(np.linalg.norm(np.asarray(light.position, dtype=np.float64) - point))
        return d if d > 1e-9 else fallback
    return fallback


def directional_anchor(light: DirectionalLight, preset: Preset) -> np.ndarray:
    """Where a directional light is drawn (its gizmo) and aimed from: up its direction from
    the camera's target, 0.3 of the camera's distance to it."""
    eye = cam.eye(preset.camera)
    target = np.asarray(preset.camera.target, dtype=np.float64)
    return target - unit(light.direction) * 0.3 * np.linalg.norm(target - eye)


def light_origin(light, preset: Preset) -> np.ndarray | None:
    """The world point a light is drawn at and aimed from: a positioned light's position (a
    light with a size: its centre), a directional light's anchor; None for an ambient light."""
    if isinstance(light, _POSITIONED):
        return np.asarray(light.position, dtype=np.float64)
    if isinstance(light, DirectionalLight):
        return directional_anchor(light, preset)
    return None


def check(preset: Preset, index: int, mode: str):
    """The light to place; ValueError if there is none, it is ambient, or the mode does not fit."""
    if mode not in MODES:
        raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    if not 0 <= index < len(preset.lights):
        raise ValueError(f"no light {index} (the preset has {len(preset.lights)})")
    light = preset.lights[index]
    if isinstance(light, AmbientLight):
        raise ValueError(f"light {index} is ambient: it has no position or direction to place")
    if not isinstance(light, _FITS[mode]) and not (mode == "target" and profiled(light)):
        raise ValueError(f"{mode} aims a spot, directional, rect or disk light; light {index} is a {light.type} light")
    return light


def apply(preset: Preset, light, mode: str, hit: Hit, shadow_at: Hit | None = None):
    """(position or None, direction or None) that ``mode`` gives ``light`` for the picked
    point ``hit`` (for "shadow": the occluder point, and ``shadow_at`` the shadow's)."""
    P = hit.point
    scale = float(np.linalg.norm(cam.eye(preset.camera) - P))
    if mode == "target":
        return None, unit(P - light_origin(light, preset))
    if mode == "specular":
        V = unit(cam.eye(preset.camera) - P)
        N = hit.normal
        R = 2.0 * float(np.dot(N, V)) * N - V          # the view direction mirrored about N
        if isinstance(light, DirectionalLight):
            return None, -R
        pos = P + R * _distance(light, P, scale)
        return pos, (-R if _aims(light) else None)
    if mode == "diffuse":
        N = hit.normal
        if isinstance(light, DirectionalLight):
            return None, -N
        pos = P + N * _distance(light, P, scale)
        return pos, (-N if _aims(light) else None)
    # shadow: light, occluder point and shadow point on one line, the light past the occluder
    O, S = P, shadow_at.point
    axis = unit(O - S)
    if isinstance(light, DirectionalLight):
        return None, -axis
    pos = O + axis * _distance(light, O, scale)
    return pos, (-axis if _aims(light) else None)


def place_from_hits(preset: Preset, index: int, mode: str, hit: Hit, shadow_at: Hit | None = None) -> Preset:
    """A copy of ``preset`` with light ``index`` placed from picked points."""
    light = check(preset, index, mode)
    if mode == "shadow" and shadow_at is None:
        raise ValueError("shadow needs the occluder point and the shadow point")
    pos, direction = apply(preset, light, mode, hit, shadow_at)
    out = preset.copy()
    placed = out.lights[index]
    if pos is not None:
        placed.position = _tuple(pos)
    if direction is not None:
        placed.direction = _tuple(direction)
    return out


def place_light(preset: Preset, index: int, mode: str, at, size: tuple[int, int]) -> Preset:
    """A new preset with light ``index`` placed by its effect. ``mode``: "target" (a spot or
    directional light aims at the point), "specular" (its highlight peaks there, seen from
    the camera), "diffuse" (it shines along the surface normal there) or "shadow" (the
    occluder's shadow falls on the second point). ``at``: a pixel (x, y) of an image of
    ``size`` (width, height) from the preset's camera (x right, y down, continuous: the
    top-left pixel's centre is (0.5, 0.5)); for "shadow", ((x_occluder, y_occluder),
    (x_shadow, y_shadow)). Point lights keep their distance to the point (the occluder, for
    "shadow"). A pixel that hits nothing, an ambient light or a mode that does not fit the
    light raises ValueError saying which."""
    check(preset, index, mode)
    if not (len(size) == 2 and all(isinstance(v, numbers.Integral) and not isinstance(v, bool) and v > 0 for v in size)):
        raise ValueError(f"size must be (width, height) in whole pixels > 0, got {size!r}")
    pixels = list(at) if mode == "shadow" else [at]
    if mode == "shadow" and (len(pixels) != 2 or any(not hasattr(q, "__len__") or len(q) != 2 for q in pixels)):
        raise ValueError("shadow: at must be ((x_occluder, y_occluder), (x_shadow, y_shadow))")
    hits = []
    for q in pixels:
        x, y = (float(v) for v in q)
        hit = pick(preset, x, y, size)
        if hit is None:
            raise ValueError(f"pixel ({x:g}, {y:g}) of {size[0]}x{size[1]} hits nothing")
        hits.append(hit)
    return place_from_hits(preset, index, mode, hits[0], hits[1] if mode == "shadow" else None)
