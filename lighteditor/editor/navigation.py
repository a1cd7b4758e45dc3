"""Camera navigation: orbit, pan and zoom as functions of a camera (``orbited``,
``panned``, ``zoomed``: the new position, target and up), applied to the editor's camera
(``orbit``, ``pan``, ``zoom``: each merges into the history's open "camera" step) or, when
looking through a light, to the light (editor/look_through.py); and framing the scene."""

from __future__ import annotations

import math

import numpy as np

from ..scene import camera as cam
from ..scene.lights import Camera, PointLight, SpotLight
from .state import EditorState

__all__ = ["frame_scene", "orbit", "orbited", "pan", "panned", "zoom", "zoomed"]


def _t(v) -> tuple[float, float, float]:
    return tuple(float(x) for x in v)


def orbited(c: Camera, dx: float, dy: float) -> Camera:
    """The camera turned about its target: 0.4 degrees per pixel, pitch within +-89 degrees."""
    off = np.asarray(c.position) - np.asarray(c.target)
    dist = np.linalg.norm(off)
    yaw = math.degrees(math.atan2(off[0], off[2])) - dx * 0.4
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, off[1] / dist)))) + dy * 0.4
    pitch = max(-89.0, min(89.0, pitch))
    return Camera(position=_t(cam.orbit_position(c.target, yaw, pitch, dist)), target=c.target,
                  up=(0.0, 1.0, 0.0), fov_y_deg=c.fov_y_deg, near=c.near, far=c.far)


def panned(c: Camera, dx: float, dy: float, height: int) -> Camera:
    """Camera and target moved across the view so the target's plane follows the mouse
    (``height``: the viewport's height in pixels)."""
    r, u, _ = cam.basis(c)
    dist = np.linalg.norm(np.asarray(c.position) - np.asarray(c.target))
    k = 2 * dist * math.tan(math.radians(c.fov_y_deg) / 2) / max(height, 1)
    move = (-dx * r + dy * u) * k
    return Camera(position=_t(np.asarray(c.position) + move), target=_t(np.asarray(c.target) + move),
                  up=c.up, fov_y_deg=c.fov_y_deg, near=c.near, far=c.far)


def zoomed(c: Camera, steps: float) -> Camera | None:
    """The camera moved towards its target, 0.88 of the distance per wheel step (None: too
    near the target or beyond 0.9 of the far plane)."""
    t = np.asarray(c.target)
    new = (np.asarray(c.position) - t) * 0.88 ** steps
    if np.linalg.norm(new) < 1e-3 or np.linalg.norm(new) > 0.9 * c.far:
        return None
    return Camera(position=_t(t + new), target=c.target, up=c.up, fov_y_deg=c.fov_y_deg, near=c.near, far=c.far)


def orbit(state: EditorState, dx: float, dy: float) -> None:
    c = orbited(state.preset.camera, dx, dy)
    camera = state.edit("orbit camera", "camera").camera
    camera.position, camera.up = c.position, c.up


def pan(state: EditorState, dx: float, dy: float, height: int) -> None:
    c = panned(state.preset.camera, dx, dy, height)
    camera = state.edit("pan camera", "camera").camera
    camera.position, camera.target = c.position, c.target


def zoom(state: EditorState, steps: float, key: str = "camera") -> None:
    """``key``: the history key of the wheel gesture (editor/input.py), one undo step."""
    c = zoomed(state.preset.camera, steps)
    if c is not None:
        state.edit("zoom camera", key).camera.position = c.position


def frame_scene(state: EditorState, parts=None, record: bool = True) -> None:
    """Fit the geometry (``parts``: a model's gpu.geometry.SceneParts; for the built-in
    scenes, the positional lights and the floor's middle) in view; ``record=False`` when it
    is part of an edit already recorded."""
    p = state.preset
    if parts is not None and parts.mesh is not None:
        pts = np.array(parts.mesh.bounds)          # the model itself, not the ground around it
    elif parts is not None:
        pts = np.concatenate([parts.pieces.lo, parts.pieces.hi])
    else:
        pts = [np.asarray(x.position) for x in p.lights if isinstance(x, (PointLight, SpotLight))]
        extent = 6.0 if p.scene == "showcase" else 20.0
        pts = np.array(pts + [np.array([-extent, 0, -extent]), np.array([extent, 2, extent])])
    position, target, far = cam.frame_box(p.camera, pts.min(axis=0), pts.max(axis=0))
    camera = state.edit("frame scene").camera if record else state.preset.camera
    camera.target, camera.position, camera.far = target, position, far
    ground = getattr(parts, "ground", None)
    if ground is not None:                          # its far corners stay in view
        dist = float(np.linalg.norm(np.subtract(position, target)))
        camera.far = max(camera.far, dist + 3.0 * ground.half)
