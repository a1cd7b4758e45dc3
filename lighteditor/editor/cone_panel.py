"""A spot's cone in the panel: the inner and outer cone sliders (full opening angles, kept in
order), the edge between them (the seed's linear ramp or Blender's smooth blend, Cycles'
smoothstep: scene/lighting.py) and, for a smooth edge, Blender's blend as a slider of its own:
a Blender user's size and blend, a seed user's inner and outer, the same light. Each gesture is
one undo step."""

from __future__ import annotations

from imgui_bundle import imgui

from ..scene.lighting import CONE_FALLOFFS, blend_of_cone, inner_of_blend
from .state import order_cones

__all__ = ["EDGE_LABELS", "cone_section"]

EDGE_LABELS = ("linear (seed)", "smooth (Blender)")      # one per CONE_FALLOFFS


def cone_section(state, i: int, light, k: str, track) -> None:
    """The cone's widgets for spot light ``i`` (``track``: the panel's gesture tracker)."""
    changed, inner = imgui.slider_float("inner cone", light.inner_cone_deg, 0.0, 180.0, "%.2f deg")
    track(state, f"{k}.inner")
    if changed:
        lt = state.edit("spot cone", f"{k}.inner").lights[i]
        lt.inner_cone_deg, lt.outer_cone_deg = order_cones(inner, lt.outer_cone_deg, "inner")
    changed, outer = imgui.slider_float("outer cone", light.outer_cone_deg, 0.01, 180.0, "%.2f deg")
    track(state, f"{k}.outer")
    if changed:
        lt = state.edit("spot cone", f"{k}.outer").lights[i]
        lt.inner_cone_deg, lt.outer_cone_deg = order_cones(lt.inner_cone_deg, outer, "outer")
    now = pick = CONE_FALLOFFS.index(light.cone_falloff)
    if imgui.begin_combo("cone edge", EDGE_LABELS[now]):
        for j, item in enumerate(EDGE_LABELS):
            clicked, _ = imgui.selectable(item, j == now)
            track(state, f"{k}.cone_falloff.item{j}")          # (its rectangle: tests click it)
            if clicked:
                pick = j
        imgui.end_combo()
    track(state, f"{k}.cone_falloff")
    if imgui.is_item_hovered():
        imgui.set_tooltip("between the cones: linear in cos (the seed), or Blender's and Cycles'\n"
                          "smoothstep (its spot blend); full inside the inner cone either way")
    if pick != now:
        state.edit(f"spot edge {CONE_FALLOFFS[pick]}", f"{k}.cone_falloff").lights[i].cone_falloff = CONE_FALLOFFS[pick]
        state.history.close()
    if light.cone_falloff == "smooth":
        blend = blend_of_cone(light.inner_cone_deg, light.outer_cone_deg)
        changed, b = imgui.slider_float("blend", blend, 0.0, 1.0, "%.3f", imgui.SliderFlags_.always_clamp)
        track(state, f"{k}.blend")
        if imgui.is_item_hovered():
            imgui.set_tooltip("Blender's spot blend: where the smooth edge reaches full, as a share of\n"
                              "(1 - cos(outer/2)); it moves the inner cone")
        if changed:
            lt = state.edit("spot blend", f"{k}.blend").lights[i]
            lt.inner_cone_deg = inner_of_blend(lt.outer_cone_deg, b)
        imgui.text_disabled(f"Blender: spot size {light.outer_cone_deg:.2f} deg, blend {blend:.3f}")
    else:
        imgui.text_disabled("full opening angles; inner <= outer")
