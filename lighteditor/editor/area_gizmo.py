"""The gizmo of a light with a size (scene/area_lights.py), as line segments for
editor/gizmos.py: a rect's outline and a disk's rim with an arrow along the way they shine, a
sphere's three great circles, a tube's end circles and four lines along its side; and the
frame the viewport's handle moves, turns and resizes it by (editor/viewport.py)."""

from __future__ import annotations

import numpy as np

from ..scene.area_lights import frame

__all__ = ["handle_frame", "shape_lines", "sizes_of_frame", "turn_of_frame"]


def shape_lines(light, colour, add, circle) -> None:
    """Add the light's shape through ``add(points, colour)`` (pairs of end points);
    ``circle(centre, u, v, r)``: a circle's segments."""
    c = np.asarray(light.position, dtype=np.float64)
    t, b, d = frame(light)
    dim = tuple(colour[:3]) + (0.55,)
    if light.type == "rect":
        ex, ey = 0.5 * light.width * t, 0.5 * light.height * b
        corners = [c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey]
        for j in range(4):
            add([corners[j], corners[(j + 1) % 4]], colour)
        add([corners[0], corners[2]], dim)
        add([corners[1], corners[3]], dim)
        arrow = 0.5 * max(light.width, light.height)
    elif light.type == "disk":
        add(circle(c, t, b, light.radius), colour)
        add([c - light.radius * t, c + light.radius * t], dim)
        add([c - light.radius * b, c + light.radius * b], dim)
        arrow = light.radius
    elif light.type == "sphere":
        for u, v in ((t, b), (t, d), (b, d)):
            add(circle(c, u, v, light.radius), colour)
        return
    else:
        h = 0.5 * light.length * d
        for end in (c - h, c + h):
            add(circle(end, t, b, light.radius), colour)
        for w in (t, b, -t, -b):
            add([c - h + light.radius * w, c + h + light.radius * w], colour)
        return
    tip = c + d * arrow
    add([c, tip], colour)
    for w in (t, -t, b, -b):
        add([tip, tip - d * 0.2 * arrow + w * 0.08 * arrow], colour)


def handle_frame(light) -> np.ndarray:
    """The 3x3 axes of the light's handle (columns): its sizes along its own axes (a rect's
    width, height and normal; a disk's radius twice; a sphere's radius thrice; a tube's length
    and radius twice), so that a scale drag of an axis is a resize."""
    t, b, d = frame(light)
    if light.type == "rect":
        cols = (t * light.width, b * light.height, d)
    elif light.type == "disk":
        cols = (t * light.radius, b * light.radius, d)
    elif light.type == "sphere":
        cols = tuple(np.eye(3)[j] * light.radius for j in range(3))
    else:
        cols = (d * light.length, t * light.radius, b * light.radius)
    return np.stack(cols, axis=1)


def sizes_of_frame(light, axes: np.ndarray) -> dict[str, float]:
    """The sizes a resized handle frame (3x3, columns) gives the light."""
    n = np.linalg.norm(axes, axis=0)
    if light.type == "rect":
        return {"width": float(n[0]), "height": float(n[1])}
    if light.type == "disk":
        return {"radius": float(0.5 * (n[0] + n[1]))}
    if light.type == "sphere":
        return {"radius": float(n.mean())}
    return {"length": float(n[0]), "radius": float(0.5 * (n[1] + n[2]))}


def turn_of_frame(light, axes: np.ndarray):
    """(direction, tangent) a turned handle frame (3x3, columns) gives a rect, disk or tube
    light, where it turned; None for a sphere or where it did not."""
    if light.type == "sphere":
        return None
    n = axes / np.linalg.norm(axes, axis=0)
    t, b, d = frame(light)
    if light.type == "tube":
        new_d, new_t = n[:, 0], n[:, 1]
    else:
        new_d, new_t = n[:, 2], n[:, 0]
    if np.allclose(new_d, d, atol=1e-7) and (light.type != "rect" or np.allclose(new_t, t, atol=1e-7)):
        return None
    tangent = tuple(float(v) for v in new_t) if light.type == "rect" else getattr(light, "tangent", None)
    return tuple(float(v) for v in new_d), tangent
