"""The ImGui panel: functions that take the editor state and change it through edits.

Every widget that edits the preset calls ``state.edit(label, key)`` before writing,
so undo and the unsaved marker follow; ``key`` merges a drag into one undo step.
Each light's widgets live under their own ImGui ID (``push_id``).
``RECTS`` records where the main widgets were drawn this frame (tests click them).
"""

from __future__ import annotations

import math

import numpy as np
from imgui_bundle import imgui

from ..scene.area_lights import AREA_TYPES, drawn_with_size, is_area
from ..scene.attenuation import OGRE_TABLE, match_row
from ..scene.colour import KELVIN_MAX, KELVIN_MIN, kelvin_to_linear_srgb, to_linear3, to_srgb3
from ..scene.groups import group_problem
from ..scene.lights import (
    LIGHT_TYPES,
    SCENES,
    AmbientLight,
    DirectionalLight,
    PointLight,
    SpotLight,
)
from . import footprint_view
from .area_panel import add_row, area_section, same_line_or_wrap, spot_radius
from .cone_panel import cone_section
from .ies_panel import profile_plot, profile_section
from .state import EditorState, from_yaw_pitch, light_label, yaw_pitch
from .ui_scale import px
from .view_panel import output_section
from .widgets import RECTS
from .widgets import checkbox as _checkbox
from .widgets import item_rect as _rect

ATT_ITEMS = ["custom"] + [f"Ogre {r.distance}  ({r.constant:g}, {r.linear:g}, {r.quadratic:g})"
                          for r in OGRE_TABLE]


def _track(state: EditorState, key: str) -> None:
    """Merge a held widget's edits into one step; remember its rectangle."""
    if imgui.is_item_activated():
        state.history.close()
    if imgui.is_item_active():
        state.history.hold(key)
    if imgui.is_item_deactivated():
        state.history.close()
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    RECTS[key] = (a.x, a.y, b.x, b.y)


def keep_unchanged(old, new) -> tuple[float, ...]:
    """ImGui edits float32: keep each component the widget did not change exactly as it
    was (float64), so editing one field never rounds the others."""
    return tuple(float(o) if np.float32(n) == np.float32(o) else float(n) for o, n in zip(old, new))


def _vec3_widget(state, label, value, key, speed=0.05, lo=0.0, hi=0.0, fmt="%.3f"):
    changed, v = imgui.drag_float3(label, list(value), speed, lo, hi, fmt)
    _track(state, key)
    return changed, keep_unchanged(value, v)


def _colour_widget(state, label, rgb, key):
    """Shows sRGB (perceptual), stores linear."""
    shown = to_srgb3(rgb)
    changed, v = imgui.color_edit3(label, shown, imgui.ColorEditFlags_.float)
    _track(state, key)
    new = to_linear3(v)
    return changed, tuple(o if np.float32(a) == np.float32(b) else n
                          for o, n, a, b in zip(rgb, new, shown, v))


def draw_panel(state: EditorState, top: float, height: float, status, layout) -> float:
    """The side panel, docked left under the menu bar (its size: editor/layout.py); returns
    its width (resizable)."""
    imgui.set_next_window_pos(imgui.ImVec2(0, top), imgui.Cond_.always)
    layout.panel_size(imgui, top, height)
    imgui.begin("Lights", None, imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_collapse
                | imgui.WindowFlags_.no_title_bar)
    width = imgui.get_window_width()
    layout.panel_drawn(imgui)
    _light_list(state)
    imgui.separator()
    if state.selected is not None and state.selected < len(state.preset.lights):
        _light_properties(state, state.selected)
    if imgui.collapsing_header("Material, output and scene", imgui.TreeNodeFlags_.default_open):
        _material(state)
    if imgui.collapsing_header("Status", imgui.TreeNodeFlags_.default_open):
        status()
    layout.panel_scroll = imgui.get_scroll_max_y()      # > 0: too short for its controls, it scrolls
    imgui.end()
    return width


def _light_list(state: EditorState) -> None:
    right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x     # the row's right edge
    imgui.text("add:")
    for kind in LIGHT_TYPES:
        if kind in AREA_TYPES:
            continue
        same_line_or_wrap(kind, right)                # (editor/area_panel.py)
        if imgui.small_button(kind):
            state.add_light(kind)
        a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        RECTS[f"add.{kind}"] = (a.x, a.y, b.x, b.y)
    add_row(state, RECTS, _rect, right)               # "sized": the lights with a size (editor/area_panel.py)
    lights = state.preset.lights
    imgui.begin_child("light list", imgui.ImVec2(0, min(px(220), imgui.get_frame_height_with_spacing() * len(lights)
                                        + 2 * imgui.get_style().window_padding.y)),
                      imgui.ChildFlags_.borders)
    state.hovered_row = None
    # a light selected elsewhere (its gizmo, an undo) is scrolled into view, once
    follow = state.selected if state.selected != state.listed and (state.selected or 0) < len(lights) else None
    state.listed = state.selected
    clipper = imgui.ListClipper()          # only the rows in view are built (100 lights: a tenth of them)
    clipper.begin(len(lights))
    if follow is not None:
        clipper.include_item_by_index(follow)
    while clipper.step():
        for i in range(clipper.display_start, clipper.display_end):
            _light_row(state, i, lights[i])
            if i == follow and not imgui.is_item_visible():
                imgui.set_scroll_here_y(0.5)
    clipper.end()
    imgui.end_child()
    sel = state.selected
    has = sel is not None and sel < len(lights)
    imgui.begin_disabled(not has)
    if imgui.button("Duplicate") and has:
        state.duplicate_light(sel)
    RECTS["duplicate"] = _rect()
    imgui.same_line()
    if imgui.button(f"Delete {len(state.marked)}" if state.marked else "Delete") and has:
        state.delete_selection()
    RECTS["delete"] = _rect()
    imgui.same_line()
    if imgui.arrow_button("up", imgui.Dir.up) and has:
        state.move_light(sel, -1)
    imgui.same_line()
    if imgui.arrow_button("down", imgui.Dir.down) and has:
        state.move_light(sel, +1)
    imgui.end_disabled()


def _light_row(state: EditorState, i: int, light) -> None:
    """One row of the light list: on, solo, its label (selects it), its footprint figure."""
    imgui.push_id(f"row{i}")
    changed, enabled = _checkbox("##on", light.enabled, f"row{i}.enabled")
    if changed:
        state.edit("enable light" if enabled else "disable light").lights[i].enabled = enabled
    imgui.same_line()
    solo = state.solo == i
    if imgui.small_button("S" if not solo else "S*"):
        state.toggle_solo(i)
    if imgui.is_item_hovered():
        imgui.set_tooltip("solo: show only this light")
    imgui.same_line()
    label = f"{light_label(light, i)}  [{light.type}]"
    quiet = footprint_view.row_begin(state, i)     # greyed: no visible effect (editor/footprint_view.py)
    clicked, _ = imgui.selectable(label, state.selected == i or i in state.marked, 0,
                                  imgui.ImVec2(footprint_view.row_width(), 0))
    RECTS[f"row{i}"] = _rect()
    if imgui.is_item_hovered():
        state.hovered_row = i                      # its gizmo drawn whole (editor/gizmos.py)
    footprint_view.row_end(state, i, quiet)        # its footprint figure; why it has none
    if clicked:
        state.selected, state.marked = i, set()
    imgui.pop_id()


def _group(state: EditorState, i: int, light, k: str) -> None:
    """The light's group (render passes): typed, or one of the groups already named."""
    changed, text = imgui.input_text("group", light.group)
    _track(state, f"{k}.group")
    if imgui.is_item_hovered():
        imgui.set_tooltip("its light group in EXR passes (format v3);\nempty: a group of its own, named after it")
    if changed:
        _set_group(state, i, k, text)
    names = sorted({x.group for x in state.preset.lights if x.group} - {light.group})
    if names:
        imgui.same_line()
        if imgui.begin_combo("##groups", "", imgui.ComboFlags_.no_preview):
            for n in names:
                if imgui.selectable(n, False)[0]:
                    _set_group(state, i, k, n)
            imgui.end_combo()


def _set_group(state: EditorState, i: int, k: str, text: str) -> None:
    name = text.strip()
    problem = group_problem(name) if name else None
    if problem:
        state.last_error = f"lights[{i}].group: {problem}"
        return
    if name != state.preset.lights[i].group:
        state.edit("light group", f"{k}.group").lights[i].group = name


def _light_properties(state: EditorState, i: int) -> None:
    light = state.preset.lights[i]
    imgui.push_id(f"light{i}")
    k = f"light{i}"
    imgui.text(f"{light.type.capitalize()} light")
    changed, name = imgui.input_text("name", light.name)
    _track(state, f"{k}.name")
    if changed:
        state.edit("rename light", f"{k}.name").lights[i].name = name
    _group(state, i, light, k)
    changed, c = _colour_widget(state, "colour", light.color, f"{k}.color")
    if changed:
        lt = state.edit("light colour", f"{k}.color").lights[i]
        lt.color, lt.temperature_k = c, None        # picked by hand: no longer a temperature
    _temperature(state, i, light, k)
    changed, v = imgui.drag_float("intensity", light.intensity, 0.01, 0.0, 1e4, "%.3f",
                                  imgui.SliderFlags_.always_clamp)
    _track(state, f"{k}.intensity")
    if changed:
        state.edit("light intensity", f"{k}.intensity").lights[i].intensity = max(0.0, v)
    if isinstance(light, (PointLight, SpotLight)) or is_area(light):
        changed, p = _vec3_widget(state, "position", light.position, f"{k}.position")
        if changed:
            state.edit("move light", f"{k}.position").lights[i].position = p
    if isinstance(light, (DirectionalLight, SpotLight)) or getattr(light, "ies", None) or (
            is_area(light) and light.type != "sphere"):   # (a profiled point light too)
        _direction(state, i, light, k)
    if is_area(light):
        area_section(state, i, light, k, _track)               # editor/area_panel.py
    point_like = isinstance(light, (PointLight, SpotLight)) and not drawn_with_size(light)   # (not a sized spot)
    if point_like:
        _attenuation(state, i, light, k)
    if isinstance(light, SpotLight):
        cone_section(state, i, light, k, _track)                # editor/cone_panel.py
        if not getattr(light, "ies", None):
            spot_radius(state, i, light, k, _track)             # editor/area_panel.py
    if not drawn_with_size(light):
        profile_section(state, i, light, k, _track)             # editor/ies_panel.py
    if point_like:
        _falloff_plots(state, light)
        profile_plot(light)
    if not isinstance(light, AmbientLight) and not drawn_with_size(light):
        changed, cast = _checkbox("cast shadows", light.cast_shadows, "cast_shadows",
                                  "hard shadows: scene geometry blocks this light\n"
                                  "(View > Shadows turns all shadows off)")
        if changed:
            state.edit("cast shadows" if cast else "no shadows", f"{k}.cast_shadows").lights[i].cast_shadows = cast
    if isinstance(light, AmbientLight):
        imgui.text_disabled("adds intensity * colour * diffuse everywhere")
    imgui.pop_id()


def _temperature(state, i, light, k):
    """Pick the colour by black-body temperature (the file keeps both)."""
    t = light.temperature_k or 6500.0
    shown = "%.0f K" if light.temperature_k is not None else "pick by %.0f K"    # (unset: the colour is by hand)
    # a drag field like the colour's and the intensity's (a slider's grab over the text read as an edit cursor)
    changed, t = imgui.drag_float("temperature", t, 10.0, KELVIN_MIN, KELVIN_MAX, shown,
                                  imgui.SliderFlags_.always_clamp)
    _track(state, f"{k}.temperature")
    if changed:
        t = min(max(float(t), KELVIN_MIN), KELVIN_MAX)
        lt = state.edit("light temperature", f"{k}.temperature").lights[i]
        lt.temperature_k, lt.color = t, kelvin_to_linear_srgb(t)


def _direction(state, i, light, k):
    changed, d = _vec3_widget(state, "direction", light.direction, f"{k}.direction", 0.01)
    if changed and math.sqrt(sum(x * x for x in d)) > 1e-9:
        state.edit("light direction", f"{k}.direction").lights[i].direction = d
    yaw, pitch = yaw_pitch(light.direction)
    changed, (yaw, pitch) = _yaw_pitch_widget(state, yaw, pitch, f"{k}.yawpitch")
    if changed:
        state.edit("light direction", f"{k}.direction").lights[i].direction = from_yaw_pitch(yaw, pitch)


def _yaw_pitch_widget(state, yaw, pitch, key):
    changed, v = imgui.drag_float2("yaw / pitch", [yaw, pitch], 0.5, -360.0, 360.0, "%.1f deg")
    _track(state, key)
    v = keep_unchanged((yaw, pitch), v)
    return changed, (v[0], max(-90.0, min(90.0, v[1])))


def _attenuation(state, i, light, k):
    a = light.attenuation
    row = match_row(a.constant, a.linear, a.quadratic)
    current = 0 if row is None else OGRE_TABLE.index(row) + 1
    changed, idx = False, current
    if imgui.begin_combo("attenuation", ATT_ITEMS[current]):
        for j, item in enumerate(ATT_ITEMS):
            clicked, _ = imgui.selectable(item, j == current)
            RECTS[f"{k}.attenuation.item{j}"] = _rect()
            if clicked and j != current:
                changed, idx = True, j
        imgui.end_combo()
    RECTS[f"{k}.attenuation"] = _rect()
    if changed and idx > 0:
        r = OGRE_TABLE[idx - 1]
        att = state.edit(f"attenuation Ogre {r.distance}").lights[i].attenuation
        att.constant, att.linear, att.quadratic = r.constant, r.linear, r.quadratic
    old = (a.constant, a.linear, a.quadratic)
    changed, v = imgui.drag_float3("Kc Kl Kq", list(old), 0.001, 0.0, 100.0, "%.5g")
    _track(state, f"{k}.coefficients")
    if changed:
        v = keep_unchanged(old, v)
        att = state.edit("attenuation coefficients", f"{k}.coefficients").lights[i].attenuation
        att.constant = max(1e-4, float(v[0]))
        att.linear = max(0.0, float(v[1]))
        att.quadratic = max(0.0, float(v[2]))
    _range(state, i, light, k)


def _range(state, i, light, k):
    """The light's optional range: glTF's window clamp(1 - (d/range)^4, 0, 1)^2 (format v2)."""
    changed, on = _checkbox("range", light.range is not None, f"{k}.range_on",
                            "fades the light to exactly 0 at this distance:\n"
                            "attenuation * clamp(1 - (d/range)^4, 0, 1)^2 (glTF's range)")
    if changed:
        from ..io.photometry import light_reach

        a = light.attenuation
        r = light_reach(a.constant, a.linear, a.quadratic, light.intensity * max(light.color))
        state.edit("light range" if on else "no range", f"{k}.range_on").lights[i].range = (
            (round(r, 3) if math.isfinite(r) and r > 0 else 10.0) if on else None)
    if light.range is not None:
        imgui.same_line()
        imgui.set_next_item_width(imgui.calc_item_width() * 0.6)
        changed, v = imgui.drag_float("##range", float(light.range), 0.05, 1e-3, 1e6, "%.3f",
                                      imgui.SliderFlags_.always_clamp | imgui.SliderFlags_.logarithmic)
        _track(state, f"{k}.range")
        if changed and v > 0:
            state.edit("light range", f"{k}.range").lights[i].range = float(max(v, 1e-3))


_CURVES: dict[tuple, object] = {}
OPEN_PLOTS = [False]  # True: hold the plots' header open (closed at first; tests and screenshots open it)


def _curves(light, encoding: str):
    """interop.falloff_curves of the light, kept while the light is unchanged (the export fit
    costs tens of milliseconds)."""
    from ..io.photometry import falloff_curves

    a = light.attenuation
    key = (a.constant, a.linear, a.quadratic, light.intensity, tuple(light.color), light.range, encoding)
    if key not in _CURVES:
        if len(_CURVES) > 64:
            _CURVES.clear()
        _CURVES[key] = falloff_curves(light, encoding)
    return _CURVES[key]


def _falloff_plots(state: EditorState, light) -> None:
    """ImPlot: the selected light's falloff against distance (ours, the Ogre rows around it,
    one 8-bit step, what a glTF viewer shows after export) and a spot's angular profile.
    The plots read the state; they never edit it."""
    from imgui_bundle import implot

    if implot.get_current_context() is None:
        implot.create_context()
    if OPEN_PLOTS[0]:
        imgui.set_next_item_open(True, imgui.Cond_.always)
    opened = imgui.collapsing_header("Falloff plots")
    RECTS["falloff_header"] = _rect()
    if not opened:
        return
    c = _curves(light, state.preset.encoding)
    floor = c.step * 0.05
    clip = lambda y: np.maximum(np.asarray(y, dtype=np.float64), floor)   # noqa: E731 (log axis)
    width = imgui.get_content_region_avail().x
    if implot.begin_plot("falloff##plot", imgui.ImVec2(width, px(250))):
        RECTS["falloff_plot"] = _rect()
        implot.setup_axes("distance (world units)", "radiance, kd = 1")
        implot.setup_axis_scale(implot.ImAxis_.x1, implot.Scale_.log10)
        implot.setup_axis_scale(implot.ImAxis_.y1, implot.Scale_.log10)
        implot.setup_legend(implot.Location_.south, implot.LegendFlags_.outside | implot.LegendFlags_.horizontal)
        implot.setup_axes_limits(float(c.d[0]), float(c.d[-1]), floor, max(2.0, float(c.ours.max()) * 1.5),
                                 imgui.Cond_.always)
        for label, ys in c.rows:
            implot.plot_line(label, c.d, clip(ys), implot.Spec(line_weight=1.0))
        implot.plot_line("glTF viewer after export", c.d, clip(c.gltf), implot.Spec(line_weight=2.0))
        implot.plot_line("this light", c.d, clip(c.ours), implot.Spec(line_weight=3.0))
        implot.plot_inf_lines("one 8-bit step", np.array([c.step]), implot.Spec(flags=implot.InfLinesFlags_.horizontal))
        if np.isfinite(c.below_step) and c.below_step > 0:
            implot.plot_inf_lines(f"below one step at {c.below_step:.3g}", np.array([c.below_step]))
        implot.end_plot()
    imgui.text_disabled(f"export: {c.fit.describe()}")
    if isinstance(light, SpotLight):
        from ..io.photometry import spot_profile

        ang, ours, theirs = spot_profile(light)
        if implot.begin_plot("cone##plot", imgui.ImVec2(width, px(150))):
            RECTS["cone_plot"] = _rect()
            implot.setup_axes("angle from the axis (deg)", "spot factor")
            implot.setup_legend(implot.Location_.south_west)
            implot.setup_axes_limits(0.0, float(ang[-1]), 0.0, 1.05, imgui.Cond_.always)
            implot.plot_line("ours (linear)", ang, ours, implot.Spec(line_weight=3.0))
            implot.plot_line("glTF (squared)", ang, theirs, implot.Spec(line_weight=2.0))
            implot.plot_inf_lines("inner, outer", np.array([light.inner_cone_deg / 2, light.outer_cone_deg / 2]))
            implot.end_plot()


def _material(state: EditorState) -> None:
    p = state.preset
    m = p.material
    changed, c = _colour_widget(state, "diffuse", m.diffuse, "material.diffuse")
    if changed:
        state.edit("material diffuse", "material.diffuse").material.diffuse = c
    changed, c = _colour_widget(state, "specular", m.specular, "material.specular")
    if changed:
        state.edit("material specular", "material.specular").material.specular = c
    changed, s = imgui.drag_float("shininess", m.shininess, 0.5, 0.01, 4096.0, "%.2f",
                                  imgui.SliderFlags_.always_clamp | imgui.SliderFlags_.logarithmic)
    _track(state, "material.shininess")
    if changed:
        state.edit("shininess", "material.shininess").material.shininess = max(0.01, s)
    changed, own = _checkbox("model's own colours", m.model_colors, "model_colors",
                             "a model's meshes take their own material (format v2):\n"
                             "OBJ Kd/map_Kd, Ks, Ns; glTF base colour and metallic-roughness\n"
                             "mapped to Phong; what a mesh lacks comes from the values above")
    if changed:
        state.edit("model's own colours" if own else "preset diffuse").material.model_colors = own
    if p.scene == "model":
        imgui.same_line()
        changed, ground = _checkbox("ground", p.ground, "ground",
                                    "a square under the model, at its lowest point, that catches its\n"
                                    "shadows (format v3; the preset's material)")
        if changed:
            state.edit("ground" if ground else "no ground").ground = ground
    output_section(state, _track)                     # encoding, exposure, the view (editor/view_panel.py)
    changed, c = _colour_widget(state, "background", p.background, "background")
    if changed:
        state.edit("background", "background").background = c
    names = list(SCENES) + (["model"] if p.model else [])
    changed, idx = imgui.combo("scene", names.index(p.scene), names)
    RECTS["scene"] = _rect()
    if changed:
        state.edit("scene").scene = names[idx]
    if p.model:
        imgui.text_disabled(f"model: {p.model}")


def draw_quality(state: EditorState, lists) -> None:
    """The culling budget (steps of 8 bits) and the light complexity view's switch."""
    s = state.settings
    changed, b = imgui.drag_float("error budget", s.budget, 0.01, 0.1, 16.0, "%.2f steps",
                                  imgui.SliderFlags_.always_clamp)
    RECTS["budget"] = _rect()
    if imgui.is_item_hovered():
        imgui.set_tooltip("largest error culling may add, in steps of 8 bits;\n"
                          "below 1 keeps every pixel within 1 step of the exact model")
    if changed:
        s.budget = max(0.1, float(b))
        state.changed_view()
    changed, on = _checkbox("light complexity: lights shaded per pixel", s.complexity == "shaded", "complexity",
                            "View > Light complexity: how many lights each pixel evaluates after culling")
    if changed:
        s.complexity = "shaded" if on else "off"
        state.changed_view()
    if lists is not None:
        c = lists.counts()
        c = c[c > 0] if (c > 0).any() else c
        imgui.text_disabled(f"lights per piece: mean {c.mean():.1f}, max {c.max()} of {lists.total}")
    elif state.preset.view != "standard":
        imgui.text_disabled("under a view transform culling is off: every light is evaluated\n"
                            "everywhere (its error bound is sRGB's; docs/view-transforms.md)")
    else:
        imgui.text_disabled("few lights: every light is evaluated everywhere")


def draw_status(state: EditorState, whole_ms: np.ndarray, renderer_name: str) -> None:
    counts = {t: 0 for t in LIGHT_TYPES}
    for light in state.preset.lights:
        counts[light.type] += 1
    # the four first always, the lights with a size where the scene has them; wrapped, never cut
    imgui.text_wrapped("  ".join(f"{t}: {n}" for t, n in counts.items() if n or t not in AREA_TYPES))
    if len(whole_ms):          # the whole frame (editor/frame_clock.py), the last second's
        # (a child window: a draw list of its own, so its refresh redraws only it: editor/ui_layer.py)
        # (the panel's item width, as the plot had before it was a child: inside, the child's own)
        size = imgui.ImVec2(imgui.calc_item_width(), px(40))
        imgui.begin_child("frame plot", size, 0, imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_scroll_with_mouse)
        imgui.plot_lines("##frames", whole_ms.astype(np.float32), 0,
                         f"frame {np.median(whole_ms):.1f} ms (median, last second)",
                         0.0, float(max(whole_ms.max(), 1.0)), size)
        if imgui.is_item_hovered():
            imgui.set_tooltip("the whole frame: scene, gizmos, interface and swap, as you wait for it")
        imgui.end_child()
    imgui.text_disabled(renderer_name)
    if state.last_error:
        imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(1.0, 0.4, 0.35, 1.0))
        imgui.text_wrapped(state.last_error)
        imgui.pop_style_color()
        if imgui.small_button("dismiss"):
            state.last_error = ""
    elif state.message:
        imgui.text_wrapped(state.message)
