"""Lights with a size in glTF (docs/interop.md): KHR_lights_punctual has none, so each is
exported as the nearest punctual light, our light whole in its ``extras`` (read back exactly by
our importer while the glTF fields still say what we wrote), and the report says so:

- a sphere or a tube: a point light of its peak intensity (inverse square: a sphere's far field
  exactly; a tube's only across its axis, it is dark along it);
- a rect or a disk: a spot of its peak intensity along its normal, outer cone 180 degrees
  (a half angle of 90), inner 0: where a viewer ramps linearly in the cosine, as KHR's sample
  renderer does, that is the cosine a Lambertian emitter falls with; viewers that square the
  ramp show the square of the cosine.

The peak intensity is the radiance times the largest projected area (``intensity`` itself with
``normalize``), converted as every light's (cd = ours x pi, io/photometry.py)."""

from __future__ import annotations

import math

import numpy as np

from ...scene.area_lights import is_area, projected_area, radiance
from ..photometry import to_gltf_intensity

__all__ = ["area_agrees", "area_gltf", "area_report"]


def _peak(light) -> float:
    """The peak intensity (ours): the largest component's radiance times A, over the colour."""
    c = max(light.color)
    return float(max(radiance(light)) * projected_area(light) / c) if c > 0 else 0.0


def area_gltf(light) -> tuple[dict, bool]:
    """(the glTF light's fields but its extras, whether its node turns: -Z along the direction)."""
    faced = light.type in ("rect", "disk")
    d = {"type": "spot" if faced else "point", "color": [float(c) for c in light.color],
         "intensity": float(to_gltf_intensity(_peak(light)))}
    if faced:
        d["spot"] = {"innerConeAngle": 0.0, "outerConeAngle": math.pi / 2}
    return d, faced


def area_report(light, label: str) -> str:
    kind = "a spot (outer cone 180 degrees: its cosine)" if light.type in ("rect", "disk") else "a point light"
    return (f"{label}: a {light.type} light: glTF has no lights with a size: written as {kind} of its peak "
            f"intensity, {to_gltf_intensity(_peak(light)):.6g} cd; the shape is in extras")


def area_agrees(ours, d: dict, world: np.ndarray) -> str | None:
    """None when the glTF fields are what :func:`area_gltf` writes for ``ours``, else which differs."""
    if not is_area(ours):
        return "type"
    want, faced = area_gltf(ours)
    if d.get("type") != want["type"]:
        return "type"
    if not np.allclose(d.get("color", [1, 1, 1]), want["color"], rtol=1e-6, atol=1e-9):
        return "color"
    if not math.isclose(float(d.get("intensity", 1.0)), want["intensity"], rel_tol=1e-6, abs_tol=1e-12):
        return "intensity"
    scale = 1.0 + float(np.abs(ours.position).max())
    if not np.allclose(world[:3, 3], ours.position, rtol=0, atol=1e-9 * scale):
        return "position"
    if faced:
        f = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
        n = np.linalg.norm(f)
        if n < 1e-12 or np.dot(f / n, np.asarray(ours.direction) / np.linalg.norm(ours.direction)) < 1 - 1e-9:
            return "direction"
    return None
