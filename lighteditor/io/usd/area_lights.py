"""UsdLux's lights with a size both ways (docs/interop.md, "USD"): RectLight, DiskLight, a
SphereLight with a radius and CylinderLight as our rect, disk, sphere and tube lights
(scene/area_lights.py), and back.

Units, as io/usd/lights.py reads every light (Blender's radiometric reading, 683 lm/W, our
intensity = candela / pi): UsdLux's radiance is ``L = intensity * 2^exposure`` (times the
colour); with ``normalize`` divided by the light's world-space surface area S (w h, pi r^2,
4 pi r^2, 2 pi r l: a cylinder's side, its ends do not emit). Ours is ``Le = intensity / A``
(A the largest projected area: w h, pi r^2, pi r^2, 2 r l) with our ``normalize``, else
``Le = intensity``. So, with k = 683 / pi:

    normalized:    ours = k L A / S,  normalize on  (rect, disk: k L; sphere: k L / 4; tube: k L / pi)
    unnormalized:  ours = k L,        normalize off

Blender writes an area light of P watts as ``P / pi`` with ``normalize`` on, so a Blender
area light is ours of 683 P / pi^2, and Blender reads ours back as the power it wrote. Sizes are
world sizes: the light's transform scales them (a rect's width along its local X, height along
Y, emitting along -Z; a disk's radius the mean of X and Y's scale: an ellipse, as Blender's
ELLIPSE becomes a disk of its mean radius, is drawn as that disk, with a note; a cylinder's
length along X, its radius the mean of Y and Z's). ``treatAsPoint`` makes a sphere a point
light (io/usd/lights.py); ``treatAsLine`` is a hint we note and draw with the radius given;
a RectLight's ``texture:file`` is noted, not drawn."""

from __future__ import annotations

import math

import numpy as np

from ...scene.area_lights import (
    DiskLight,
    RectLight,
    SphereLight,
    TubeLight,
    frame,
    projected_area,
    surface_area,
)

__all__ = ["AREA_KINDS", "K", "area_frame", "area_from_usd", "area_usd_kind", "area_usd_values", "author_area"]

K = 683.0 / math.pi                    # our intensity per UsdLux radiance (W / m^2 / sr) unit
AREA_KINDS = ("RectLight", "DiskLight", "CylinderLight")
_KIND = {"rect": "RectLight", "disk": "DiskLight", "sphere": "SphereLight", "tube": "CylinderLight"}


def _input(prim, name: str, default):
    a = prim.GetAttribute(f"inputs:{name}")
    v = a.Get() if a else None
    return default if v is None else v


def _axis(world: np.ndarray, i: int) -> tuple[np.ndarray, float]:
    v = world[:3, :3] @ np.eye(3)[i]
    n = float(np.linalg.norm(v))
    return v / n, n


def area_from_usd(prim, kind: str, world: np.ndarray, L: float, colour, normalize: bool):
    """A RectLight, DiskLight, CylinderLight or a SphereLight with a radius (``kind``) as our
    light (``world``: its transform in our space, ``L``: intensity x 2^exposure), and the notes."""
    pos = tuple(float(v) for v in world[:3, 3])
    x, sx = _axis(world, 0)
    y, sy = _axis(world, 1)
    z, sz = _axis(world, 2)
    said = []
    common = dict(color=tuple(max(float(c), 0.0) for c in colour), position=pos, normalize=normalize)
    if kind == "RectLight":
        w, h = float(_input(prim, "width", 1.0)) * sx, float(_input(prim, "height", 1.0)) * sy
        light = RectLight(direction=tuple(float(v) + 0.0 for v in -z), tangent=tuple(float(v) + 0.0 for v in x),
                          width=w, height=h, **common)
        said.append(f"rect {w:g} x {h:g}")
        tex = _input(prim, "texture:file", None)
        if tex is not None and getattr(tex, "path", ""):
            said.append(f"its texture {tex.path} not drawn (a uniform radiance)")
    elif kind == "DiskLight":
        r = float(_input(prim, "radius", 0.5))
        if abs(sx - sy) > 1e-6 * max(sx, sy):
            said.append(f"an ellipse (scale {sx:g} x {sy:g}) drawn as the disk of its mean radius")
        light = DiskLight(direction=tuple(float(v) + 0.0 for v in -z), radius=r * 0.5 * (sx + sy), **common)
        said.append(f"disk of radius {light.radius:g}")
    elif kind == "SphereLight":
        r = float(_input(prim, "radius", 0.5)) * (sx + sy + sz) / 3.0
        light = SphereLight(radius=r, **common)
        said.append(f"sphere of radius {r:g}")
    else:
        length = float(_input(prim, "length", 1.0)) * sx
        r = float(_input(prim, "radius", 0.5)) * 0.5 * (sy + sz)
        light = TubeLight(direction=tuple(float(v) + 0.0 for v in x), length=length, radius=r, **common)
        said.append(f"tube {length:g} long, radius {r:g}")
        as_line = prim.GetAttribute("treatAsLine")
        if as_line and as_line.Get():
            said.append("treatAsLine: drawn with its radius")
    said.append("no shadow yet (lights with a size cast none until their soft shadows)")
    if normalize:
        light.intensity = K * L * projected_area(light) / surface_area(light)
        said.append(f"normalized {L:g} -> intensity {light.intensity:.6g} (683 L / pi x A / S)")
    else:
        light.intensity = K * L
        said.append(f"radiance {L:g} -> intensity {light.intensity:.6g} (683 L / pi, not normalized)")
    return light, ", ".join(said)


def area_usd_kind(light) -> str:
    return _KIND[light.type]


def area_usd_values(light) -> dict:
    """The UsdLux values of our light with a size: radiance, normalize, the shape's sizes."""
    L = light.intensity / K
    if light.normalize:
        L *= surface_area(light) / projected_area(light)
    out = {"intensity": L, "normalize": float(light.normalize), "position": tuple(float(v) for v in light.position)}
    if light.type != "sphere":
        out["direction"] = tuple(float(v) for v in np.asarray(light.direction) / np.linalg.norm(light.direction))
    if light.type == "rect":
        out["size"] = (light.width, light.height)
        out["tangent"] = tuple(float(v) for v in frame(light)[0])     # the width's axis, as the stage holds it
    elif light.type == "tube":
        out["size"] = (light.length, light.radius)
    else:
        out["size"] = (light.radius,)
    return out


def area_frame(light) -> np.ndarray:
    """Our world transform of a light with a size: a rect's or disk's -Z along its direction
    and X along its width; a tube's X along its axis."""
    m = np.eye(4)
    m[:3, 3] = light.position
    t, b, d = frame(light)
    if light.type == "tube":
        m[:3, 0], m[:3, 1], m[:3, 2] = d, t, np.cross(d, t)
    elif light.type in ("rect", "disk"):
        m[:3, 0], m[:3, 1], m[:3, 2] = t, -b, -d
    return m


def author_area(prim, light, UsdLux) -> None:
    """The shape's attributes of our light on its prim (defined with area_usd_kind's type)."""
    if light.type == "rect":
        rect = UsdLux.RectLight(prim)
        rect.CreateWidthAttr().Set(float(light.width))
        rect.CreateHeightAttr().Set(float(light.height))
    elif light.type == "disk":
        UsdLux.DiskLight(prim).CreateRadiusAttr().Set(float(light.radius))
    elif light.type == "sphere":
        sphere = UsdLux.SphereLight(prim)
        sphere.CreateRadiusAttr().Set(float(light.radius))
        sphere.CreateTreatAsPointAttr().Set(False)
    else:
        tube = UsdLux.CylinderLight(prim)
        tube.CreateLengthAttr().Set(float(light.length))
        tube.CreateRadiusAttr().Set(float(light.radius))
        tube.CreateTreatAsLineAttr().Set(False)
