"""Light gizmos as line lists (numpy only), and picking lights on screen.

Lines are camera-relative world positions (x, y, z) with an RGBA colour per vertex,
drawn by :class:`lighteditor.editor.viewport.GizmoDrawer` after the encode pass, so they
never reach an exported screenshot.
"""

from __future__ import annotations

import math

import numpy as np

from ..gpu.area_bounds import reach as area_reach
from ..placement.tools import light_origin as anchor  # the world point a light is drawn at
from ..scene.area_lights import drawn_with_size, is_area
from ..scene.attenuation import one_step_linear, reach
from ..scene.lighting import profiled, unit
from ..scene.lights import DirectionalLight, PointLight, Preset, SpotLight
from .area_gizmo import shape_lines
from .ies_gizmo import profile_lines

SELECTED = (1.0, 0.85, 0.1, 1.0)


def _cross(a, b) -> np.ndarray:
    """a x b of two 3-vectors (np.cross costs 20 times this for one pair)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _perp(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = (1.0, 0.0, 0.0) if abs(d[0]) < 0.9 else (0.0, 1.0, 0.0)
    u = _cross(d, a)
    u /= math.sqrt(float(u @ u))
    return u, _cross(d, u)


def _circle(centre, u, v, r, n=48):
    t = np.linspace(0, 2 * math.pi, n + 1)
    pts = centre + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
    return np.repeat(pts, 2, axis=0)[1:-1]


def light_range(light, preset: Preset) -> float:
    """Distance where the light's largest contribution falls below one 8-bit step (a light with
    a size: its culling bound's, gpu/area_bounds.py; under a view, the view's step)."""
    m = preset.material
    step = _one_step(preset)
    if drawn_with_size(light):
        return area_reach(light, max(m.diffuse) + max(m.specular), step)
    peak = light.intensity * max(light.color) * (max(m.diffuse) + max(m.specular))
    a = light.attenuation
    return reach(a.constant, a.linear, a.quadratic, peak, step)


def _one_step(preset: Preset) -> float:
    """One 8-bit step above black in linear radiance: the encoding's, or under a view
    transform the view's (color/view.py), both before the exposure as the reach has been."""
    if preset.view != "standard":
        from ..color.view import resolved, spec_of

        view = resolved(spec_of(preset))
        if view is not None:
            return view.black_step()
    return one_step_linear(preset.encoding)


def _reach_circles(p, r: float, colour, add) -> None:
    """Three great circles of radius ``r`` about ``p`` (a light's reach), fainter than the light."""
    if math.isfinite(r) and r > 0:
        for u, v in ((np.eye(3)[0], np.eye(3)[1]), (np.eye(3)[0], np.eye(3)[2]), (np.eye(3)[1], np.eye(3)[2])):
            add(_circle(p, u, v, r), colour[:3] + (0.6,))


FEW = 12      # up to this many lights, every light's gizmo is drawn whole


def build_lines(preset: Preset, selected: int | None, show: dict[str, bool],
                hovered: int | None = None) -> np.ndarray:
    """(N, 7) float32 vertices, pairs of line end points, camera-relative. With more than
    ``FEW`` lights (and View > Gizmos for every light off), only the selected and the hovered
    light draw their cone, reach and direction; the rest their icon (a thicket of a hundred
    cones hides the scene)."""
    icons: list = []                   # every light's icon, drawn in one batch
    rows = [light_lines(preset, i, selected, show, hovered, icons) for i in range(len(preset.lights))]
    rows = [r for r in rows + [_icon_rows(icons, np.asarray(preset.camera.position, dtype=np.float64))] if len(r)]
    return np.concatenate(rows).astype(np.float32) if rows else np.zeros((0, 7), dtype=np.float32)


def light_lines(preset: Preset, i: int, selected: int | None, show: dict[str, bool],
                hovered: int | None = None, icons: list | None = None) -> np.ndarray:
    """Light ``i``'s part of :func:`build_lines` (float64 rows; its icon appended to ``icons``
    instead, where given): it depends on the light, on whether it is selected or hovered, the
    toggles, the camera, the material, the encoding and view (its reach) and the number of
    lights (editor/viewport.GizmoLines keeps each light's)."""
    light = preset.lights[i]
    whole = show.get("all", False) or len(preset.lights) <= FEW
    eye = np.asarray(preset.camera.position, dtype=np.float64)
    target = np.asarray(preset.camera.target, dtype=np.float64)
    segs: list[tuple[np.ndarray, tuple]] = []
    mine = icons is None
    icons = [] if icons is None else icons     # (position, size, colour)

    def add(points, colour):
        segs.append((np.asarray(points, dtype=np.float64).reshape(-1, 3), colour))

    base = tuple(min(1.0, 0.35 + 0.65 * c) for c in light.color) + (1.0,)
    if not light.enabled:
        base = (0.4, 0.4, 0.4, 1.0)
    colour = SELECTED if i == selected else base
    small = not (whole or i == selected or i == hovered)
    if small:
        show_i = {"icons": show.get("icons", True), "cones": False, "ranges": False,   # its icon only
                  "directions": isinstance(light, DirectionalLight) and show.get("directions", True)}
    else:
        show_i = show
    if is_area(light):                      # its shape (editor/area_gizmo.py)
        if show_i.get("icons", True):
            shape_lines(light, colour, add, _circle)
        if show_i.get("ranges", False):
            _reach_circles(np.asarray(light.position, dtype=np.float64), light_range(light, preset),
                           colour, add)
        return _rows(segs, icons if mine else [], eye)
    if isinstance(light, (PointLight, SpotLight)):
        p = np.asarray(light.position, dtype=np.float64)
        size = (0.02 if small else 0.04) * np.linalg.norm(p - eye)     # among many: a small icon
        if show_i.get("icons", True):
            icons.append((p, size, colour))
        if show_i.get("ranges", False):
            _reach_circles(p, light_range(light, preset), colour, add)
    if isinstance(light, SpotLight) and light.radius > 0 and show_i.get("icons", True):   # its sphere
        for u, v in ((np.eye(3)[0], np.eye(3)[1]), (np.eye(3)[0], np.eye(3)[2]), (np.eye(3)[1], np.eye(3)[2])):
            add(_circle(p, u, v, light.radius), colour)
    if isinstance(light, SpotLight) or profiled(light):
        d = unit(light.direction)
        u, v = _perp(d)
        r = light_range(light, preset)
        length = min(r if math.isfinite(r) else 10.0, 0.25 * np.linalg.norm(p - eye) + 2.0)
        if show_i.get("cones", True) and profiled(light):          # the profile's shape (editor/ies_gizmo.py)
            profile_lines(light, p, 0.6 * length, colour, add)
        elif show_i.get("cones", True):
            for angle, alpha in ((light.inner_cone_deg, 1.0), (light.outer_cone_deg, 0.55)):
                half = math.radians(min(angle, 179.0)) / 2.0
                c = p + d * length * math.cos(half)
                rad = length * math.sin(half)
                col = colour[:3] + (alpha,)
                add(_circle(c, u, v, rad), col)
                for k in range(4):
                    t = k * math.pi / 2
                    add([p, c + rad * (math.cos(t) * u + math.sin(t) * v)], col)
        if show_i.get("directions", True):
            add([p, p + d * length * 0.5], colour)
    if isinstance(light, DirectionalLight) and show_i.get("directions", True):
        d = unit(light.direction)
        scale = 0.15 * np.linalg.norm(target - eye)
        start = target - d * scale * 2.0
        add([start, start + d * scale], colour)
        u, v = _perp(d)
        tip = start + d * scale
        for w in (u, -u, v, -v):
            add([tip, tip - d * scale * 0.25 + w * scale * 0.1], colour)
    return _rows(segs, icons if mine else [], eye)


def _rows(segs, icons, eye: np.ndarray) -> np.ndarray:
    out = [_icon_rows(icons, eye)] if icons else []
    for pts, colour in segs:
        rows = np.empty((len(pts), 7))
        rows[:, :3] = pts - eye
        rows[:, 3:] = colour
        out.append(rows)
    return np.concatenate(out) if out else np.zeros((0, 7))


# a point light's icon: three axes and four diagonals (0.6 of its size) through it, (14, 3)
_ICON = np.array([pt for seg in [(-a, a) for a in np.eye(3)]
                  + [(-0.6 * unit(np.array(d, dtype=np.float64)), 0.6 * unit(np.array(d, dtype=np.float64)))
                     for d in ([1, 1, 1], [1, -1, 1], [-1, 1, 1], [-1, -1, 1])] for pt in seg])


def _icon_rows(icons, eye: np.ndarray) -> np.ndarray:
    """Every icon's line vertices at once, (14 n, 7), camera-relative."""
    if not icons:
        return np.zeros((0, 7))
    template = _ICON
    pos = np.array([i[0] for i in icons], dtype=np.float64) - eye
    size = np.array([i[1] for i in icons], dtype=np.float64)
    pts = pos[:, None, :] + size[:, None, None] * template[None]
    rows = np.empty((len(icons), len(template), 7))
    rows[..., :3] = pts
    rows[..., 3:] = np.array([i[2] for i in icons], dtype=np.float64)[:, None, :]
    return rows.reshape(-1, 7)


def project(point: np.ndarray, preset: Preset, view_proj: np.ndarray,
            size: tuple[int, int]) -> tuple[float, float] | None:
    """Window pixel (x right, y down) of a world point, or None behind the camera."""
    rel = np.append(point - np.asarray(preset.camera.position, dtype=np.float64), 1.0)
    clip = rel @ view_proj
    if clip[3] <= 1e-9:
        return None
    ndc = clip[:3] / clip[3]
    return ((ndc[0] + 1) * 0.5 * size[0], (1 - ndc[1]) * 0.5 * size[1])


def pick(preset: Preset, view_proj: np.ndarray, size: tuple[int, int], x: float, y: float,
         radius: float = 14.0) -> int | None:
    """Index of the light whose gizmo is nearest to window pixel (x, y), within radius (of
    lights as near, the last); every light projected at once (it runs every frame a hundred
    lights are hovered over)."""
    index, points = [], []
    for i, light in enumerate(preset.lights):
        a = anchor(light, preset)
        if a is not None:
            index.append(i)
            points.append(a)
    if not points:
        return None
    rel = np.asarray(points, dtype=np.float64) - np.asarray(preset.camera.position, dtype=np.float64)
    clip = np.concatenate([rel, np.ones((len(rel), 1))], axis=1) @ view_proj
    ahead = clip[:, 3] > 1e-9
    w = np.where(ahead, clip[:, 3], 1.0)
    sx = (clip[:, 0] / w + 1) * 0.5 * size[0]
    sy = (1 - clip[:, 1] / w) * 0.5 * size[1]
    d = np.where(ahead, np.hypot(sx - x, sy - y), np.inf)
    k = len(d) - 1 - int(np.argmin(d[::-1]))
    return index[k] if d[k] <= radius else None
