"""Camera navigation on the editor state: orbit, pan and zoom (each merges into the
history's open "camera" step), and framing the scene."""

from __future__ import annotations

import math

import numpy as np

from ..scene import camera as cam
from ..scene.lights import PointLight, SpotLight
from .state import EditorState

__all__ = ["frame_scene", "orbit", "pan", "zoom"]


def orbit(state: EditorState, dx: float, dy: float) -> None:
    """Turn the camera about its target: 0.4 degrees per pixel, pitch within +-89 degrees."""
    c = state.preset.camera
    off = np.asarray(c.position) - np.asarray(c.target)
    dist = np.linalg.norm(off)
    yaw = math.degrees(math.atan2(off[0], off[2])) - dx * 0.4
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, off[1] / dist)))) + dy * 0.4
    pitch = max(-89.0, min(89.0, pitch))
    camera = state.edit("orbit camera", "camera").camera
    camera.position = tuple(float(x) for x in cam.orbit_position(c.target, yaw, pitch, dist))
    camera.up = (0.0, 1.0, 0.0)


def pan(state: EditorState, dx: float, dy: float, height: int) -> None:
    """Move camera and target across the view so the target's plane follows the mouse
    (``height``: the viewport's height in pixels)."""
    c = state.preset.camera
    r, u, _ = cam.basis(c)
    dist = np.linalg.norm(np.asarray(c.position) - np.asarray(c.target))
    k = 2 * dist * math.tan(math.radians(c.fov_y_deg) / 2) / max(height, 1)
    move = (-dx * r + dy * u) * k
    camera = state.edit("pan camera", "camera").camera
    camera.position = tuple(float(x) for x in np.asarray(c.position) + move)
    camera.target = tuple(float(x) for x in np.asarray(c.target) + move)


def zoom(state: EditorState, steps: float) -> None:
    """Move the camera towards its target, 0.88 of the distance per wheel step."""
    c = state.preset.camera
    t = np.asarray(c.target)
    off = np.asarray(c.position) - t
    f = 0.88 ** steps
    new = off * f
    if np.linalg.norm(new) < 1e-3 or np.linalg.norm(new) > 0.9 * c.far:
        return
    state.edit("zoom camera", "camera").camera.position = tuple(float(x) for x in t + new)


def frame_scene(state: EditorState, parts=None, record: bool = True) -> None:
    """Fit the geometry (``parts``: a model's render.geometry.SceneParts; for the built-in
    scenes, the positional lights and the floor's middle) in view; ``record=False`` when it
    is part of an edit already recorded."""
    p = state.preset
    if parts is not None:
        pts = np.concatenate([parts.pieces.lo, parts.pieces.hi])
    else:
        pts = [np.asarray(x.position) for x in p.lights if isinstance(x, (PointLight, SpotLight))]
        extent = 6.0 if p.scene == "showcase" else 20.0
        pts = np.array(pts + [np.array([-extent, 0, -extent]), np.array([extent, 2, extent])])
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    radius = 0.5 * np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))
    c = p.camera
    fwd = np.asarray(c.target) - np.asarray(c.position)
    fwd /= np.linalg.norm(fwd)
    dist = radius / math.sin(math.radians(c.fov_y_deg) / 2)
    camera = state.edit("frame scene").camera if record else state.preset.camera
    camera.target = tuple(float(x) for x in centre)
    camera.position = tuple(float(x) for x in centre - fwd * dist)
    camera.far = max(camera.far, 4 * dist)
