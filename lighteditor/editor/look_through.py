"""Looking through a light (View > Look through selected light): the viewport's camera is
the selected spot, rect, disk or directional light (a spot at its position with its outer
cone as the field of view; a rect or disk from its centre along its face, 90 degrees; a
directional light from its gizmo's anchor), and orbit, pan and zoom move
and aim the light instead of the camera, each drag one undo step. The preset's camera is
never touched, so leaving the mode gives it back as it was."""

from __future__ import annotations

import copy

import numpy as np

from ..placement.picking import cast
from ..placement.tools import light_origin
from ..scene.area_lights import DiskLight, RectLight
from ..scene.lighting import unit
from ..scene.lights import Camera, DirectionalLight, Preset, SpotLight
from . import navigation

__all__ = ["aim_point", "can_look_through", "light_camera", "steer", "toggle", "view_preset"]


FACE_FOV = 90.0       # looking through a rect or disk light: the view its face has at the centre


def can_look_through(light) -> bool:
    return isinstance(light, (SpotLight, DirectionalLight, RectLight, DiskLight))


def aim_point(light, preset: Preset) -> np.ndarray:
    """Where the light's axis meets the scene, or a fixed distance along it (the camera's
    distance to its target) where it meets nothing: the aim handle and the steering pivot."""
    o, d = light_origin(light, preset), unit(light.direction)
    hit = cast(preset, o, d, t_min=1e-9)
    if hit is not None:
        return hit.point
    c = preset.camera
    return o + d * max(float(np.linalg.norm(np.asarray(c.target) - np.asarray(c.position))), 1e-3)


def light_camera(light, preset: Preset) -> Camera:
    """The camera that looks through ``light``."""
    o, d = light_origin(light, preset), unit(light.direction)
    up = (0.0, 1.0, 0.0) if abs(d[1]) < 0.999 else (0.0, 0.0, -1.0)
    c = preset.camera
    fov = (min(max(light.outer_cone_deg, 1.0), 170.0) if isinstance(light, SpotLight)
           else FACE_FOV if isinstance(light, (RectLight, DiskLight)) else c.fov_y_deg)
    target = aim_point(light, preset)
    return Camera(position=tuple(float(x) for x in o), target=tuple(float(x) for x in target), up=up,
                  fov_y_deg=fov, near=c.near, far=c.far)


def view_preset(state) -> Preset:
    """What the viewport shows: the state's render preset, seen through the light it looks
    through, if any (the preset's own camera is never changed)."""
    p = state.render_preset()
    i = state.look_through
    if i is None:
        return p
    lights = state.preset.lights
    if not (0 <= i < len(lights)) or not can_look_through(lights[i]):
        state.look_through = None
        return p
    view = copy.copy(p)
    view.camera = light_camera(lights[i], state.preset)
    return view


def toggle(state) -> None:
    """Look through the selected spot, rect, disk or directional light, or give the camera back."""
    if state.look_through is not None:
        state.look_through = None
        state.message = "the viewport's camera is back"
    elif state.selected is not None and can_look_through(state.preset.lights[state.selected]):
        state.look_through = state.selected
        state.message = "looking through the light: orbit, pan and zoom steer it (L to leave)"
    else:
        state.message = "Look through: select a spot, rect, disk or directional light first"
    state.changed_view()


def steer(state, index: int, kind: str, *args, key: str | None = None) -> None:
    """Orbit, pan or zoom (``kind``) the light ``index`` as a camera (the same motions as the
    camera's, editor/navigation.py): a spot moves and keeps aiming at its pivot; a
    directional light turns (pan and zoom do not move it). ``key``: the gesture's history
    key (default one per light: a drag holds it from press to release)."""
    preset = state.preset
    light = preset.lights[index]
    c = light_camera(light, preset)
    if kind == "orbit":
        new = navigation.orbited(c, *args)
    elif kind == "pan":
        new = navigation.panned(c, *args)
    else:
        new = navigation.zoomed(c, *args)
    if new is None or (isinstance(light, DirectionalLight) and kind != "orbit"):
        return
    key = f"light{index}.look" if key is None or key == "camera" else f"light{index}.look.{key}"
    state.history.hold(key)
    placed = state.edit(f"{kind} light", key).lights[index]
    d = np.asarray(new.target, dtype=np.float64) - np.asarray(new.position, dtype=np.float64)
    placed.direction = tuple(float(x) for x in unit(d))
    if isinstance(placed, (SpotLight, RectLight, DiskLight)):
        placed.position = new.position
