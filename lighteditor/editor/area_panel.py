"""A light with a size in the panel (scene/area_lights.py): the add menu for the rect,
disk, sphere and tube lights, and the selected one's shape: its sizes (each drag one undo step),
a rect's turn about its direction (where its width lies), ``normalize`` (toggling it rescales
the intensity, so the light looks the same) and what it emits (its radiance). They cast no
shadows yet, and the panel says so."""

from __future__ import annotations

import math

import numpy as np
from imgui_bundle import imgui

from ..scene.area_lights import AREA_TYPES, SIZE_FIELDS, perpendicular, projected_area, radiance

__all__ = ["add_row", "area_section", "same_line_or_wrap", "spot_radius", "tangent_of_turn", "turn_of"]

SIZE_MIN, SIZE_MAX = 1e-4, 1e4
_TIPS = {"width": "along the rect's turn (its local X)", "height": "across it (its local Y)",
         "radius": "world units", "length": "along the tube's axis (its direction)"}


def add_row(state, rects: dict, rect_of, right: float) -> None:
    """The add row's last button, "sized": a menu of the lights with a size (rect, disk,
    sphere, tube), so the row stays one line (``right``: the row's right edge)."""
    same_line_or_wrap("sized", right)
    if imgui.small_button("sized"):
        imgui.open_popup("add a light with a size")
    rects["add.sized"] = rect_of()
    if imgui.is_item_hovered():
        imgui.set_tooltip("add a light with a size: rect, disk, sphere or tube")
    if imgui.begin_popup("add a light with a size"):
        for kind in AREA_TYPES:
            if imgui.selectable(kind, False)[0]:
                state.add_light(kind)
            rects[f"add.{kind}"] = rect_of()
        imgui.end_popup()


def same_line_or_wrap(label: str, right: float) -> None:
    """imgui.same_line unless a small button of ``label`` would pass ``right`` (the row's right
    edge; then it starts the next row): no add button is ever cut off by the panel's edge."""
    style = imgui.get_style()
    need = imgui.calc_text_size(label).x + 2 * style.frame_padding.x + style.item_spacing.x
    if imgui.get_item_rect_max().x + need <= right:
        imgui.same_line()


def turn_of(direction, tangent) -> float:
    """Degrees the width axis is turned about ``direction`` from its reference (world x made
    perpendicular, scene/area_lights.perpendicular), counter-clockwise seen from where it shines."""
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    t0 = perpendicular(d)
    b0 = np.cross(d, t0)
    t = np.asarray(tangent, dtype=np.float64)
    return math.degrees(math.atan2(float(t @ b0), float(t @ t0)))


def tangent_of_turn(direction, degrees: float) -> tuple[float, float, float]:
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    t0 = perpendicular(d)
    b0 = np.cross(d, t0)
    a = math.radians(degrees)
    return tuple(float(v) for v in math.cos(a) * t0 + math.sin(a) * b0)


def spot_radius(state, i: int, light, k: str, track) -> None:
    """A spot's radius (Blender's, USD's ShapingAPI sphere): 0 a point; > 0 a sphere shaped by
    the cone, its attenuation the sphere's and no shadows yet (turning them off, said)."""
    v = float(light.radius)
    changed, new = imgui.drag_float("radius", v, max(v, 0.01) * 0.005, 0.0, SIZE_MAX, "%.4g",
                                    imgui.SliderFlags_.always_clamp)
    track(state, f"{k}.radius")
    if imgui.is_item_hovered():
        imgui.set_tooltip("0: a point; > 0: a sphere light of this radius shaped by the cone\n"
                          "(Blender's spot radius; its falloff is then the sphere's, and it casts no shadows yet)")
    if changed and np.float32(new) != np.float32(v):
        lt = state.edit("spot radius", f"{k}.radius").lights[i]
        lt.radius = float(min(max(new, 0.0), SIZE_MAX))
        if lt.radius > 0 and lt.cast_shadows:
            lt.cast_shadows = False
            state.message = "a spot with a radius casts no shadows yet: its shadows are off"
    if light.radius > 0:
        imgui.text_disabled("a sphere shaped by the cone: attenuation unused, no shadows yet")


def area_section(state, i: int, light, k: str, track) -> None:
    """The shape's widgets for light ``i`` (``track``: the panel's gesture tracker)."""
    for field in SIZE_FIELDS[light.type]:
        v = float(getattr(light, field))
        changed, new = imgui.drag_float(field, v, max(v, 0.01) * 0.005, SIZE_MIN, SIZE_MAX, "%.4g",
                                        imgui.SliderFlags_.always_clamp)
        track(state, f"{k}.{field}")
        if imgui.is_item_hovered():
            imgui.set_tooltip(_TIPS[field])
        if changed and np.float32(new) != np.float32(v):
            setattr(state.edit(f"light {field}", f"{k}.{field}").lights[i], field,
                    float(min(max(new, SIZE_MIN), SIZE_MAX)))
    if light.type == "rect":
        turn = turn_of(light.direction, light.tangent)
        changed, new = imgui.slider_float("turn", turn, -180.0, 180.0, "%.1f deg")
        track(state, f"{k}.turn")
        if imgui.is_item_hovered():
            imgui.set_tooltip("where the width lies: turned about the direction")
        if changed:
            lt = state.edit("turn light", f"{k}.turn").lights[i]
            lt.tangent = tangent_of_turn(lt.direction, new)
    changed, on = imgui.checkbox("normalize", light.normalize)
    track(state, f"{k}.normalize")
    if imgui.is_item_hovered():
        imgui.set_tooltip("on: the intensity is the light's peak, whatever its size (a point light's, shrunk)\n"
                          "off: the intensity is its radiance (USD unnormalized: bigger is brighter)\n"
                          "(toggling rescales the intensity: the light looks the same)")
    if changed:
        lt = state.edit("normalize" if on else "do not normalize", f"{k}.normalize").lights[i]
        area = projected_area(lt)
        lt.intensity = lt.intensity * area if on else lt.intensity / area
        lt.normalize = on
        state.history.close()
    le = radiance(light)
    imgui.text_disabled(f"radiance {max(le):.4g} (x colour), projected area {projected_area(light):.4g}")
    imgui.text_disabled("casts no shadows yet (soft shadows: a later issue)")
