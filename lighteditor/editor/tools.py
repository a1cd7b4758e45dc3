"""The viewport's placement tools and aim handle (lighteditor/placement/ does the maths).

A small tool bar at the viewport's top-left corner picks the tool, as do the shortcuts
(F1 lists them): **Select** (Esc; click a gizmo, drag its handles), **Target** (T),
**Specular** (H, the highlight), **Diffuse** (N, along the normal), **Shadow** (B). A
press in the viewport with a tool acts on the selected light; Target, Specular and Diffuse
follow the mouse while it is held (the highlight slides over the surface); Shadow takes the
occluder at the press and the shadow's place at the release. Each gesture, press to
release, is one undo step. A selected spot or directional light shows an aim handle where
its axis meets the scene; dragging it re-aims the light, the handle sliding over what is
under the cursor. A click on nothing, or with no light that the tool can place, says so in
the status line and changes nothing."""

from __future__ import annotations

import numpy as np

from ..placement.picking import Hit, pick, pixel_ray
from ..placement.tools import apply, check, light_origin
from ..scene.lighting import unit
from .gizmos import project
from .look_through import aim_point, can_look_through
from .ui_scale import px

__all__ = ["TOOL_KEYS", "TOOLS", "Tools"]

TOOLS = ("select", "target", "specular", "diffuse", "shadow")
LABELS = {"select": "Select", "target": "Target", "specular": "Specular", "diffuse": "Diffuse",
          "shadow": "Shadow"}
TOOL_KEYS = {"ESCAPE": "select", "T": "target", "H": "specular", "N": "diffuse", "B": "shadow"}
HINTS = {"select": "click a light's gizmo; drag its handles",
         "target": "click a point: the spot or directional light aims at it",
         "specular": "click a point: the highlight peaks there (hold and move to slide it)",
         "diffuse": "click a point: the light shines straight down its normal",
         "shadow": "press on an object, release where its shadow should fall"}
HANDLE_PX = 10.0          # how near the aim handle a press must be (at 100 %)


class Tools:
    """The active tool and the gesture in progress (press to release)."""

    def __init__(self) -> None:
        self.tool = "select"
        self.gesture: dict | None = None
        self._aim_key = None
        self._aim_value = None

    # ---- drawing ------------------------------------------------------------------
    def toolbar(self, editor) -> None:
        """The tool bar at the viewport's top left (editor/layout.py), its buttons wrapping
        onto more rows where the viewport is narrower than one row."""
        imgui = editor.imgui
        room = editor.layout.toolbar_pos(imgui, editor.viewport())
        flags = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.always_auto_resize
                 | imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_focus_on_appearing
                 | imgui.WindowFlags_.no_nav)
        imgui.set_next_window_bg_alpha(0.6)
        if imgui.begin("tools", None, flags):
            # the radio circles lighter than ImGui's frame colour, which vanished over a dark scene
            imgui.push_style_color(imgui.Col_.frame_bg, imgui.ImVec4(0.32, 0.33, 0.36, 1.0))
            keys = {v: k for k, v in TOOL_KEYS.items()}
            style = imgui.get_style()
            row = 0.0
            for tool in TOOLS:
                label = f"{LABELS[tool]} ({keys[tool].title()})"
                # a radio button: its circle (a frame's height), the spacing, the label
                wide = imgui.get_frame_height() + style.item_inner_spacing.x + imgui.calc_text_size(label).x
                if row > 0.0 and row + style.item_spacing.x + wide <= room:
                    imgui.same_line()
                    row += style.item_spacing.x + wide
                else:
                    row = wide
                if imgui.radio_button(label, self.tool == tool):
                    self.set_tool(editor, tool)
                if imgui.is_item_hovered():
                    imgui.set_tooltip(HINTS[tool])
            imgui.pop_style_color()
            editor.layout.record(imgui, "tools")
        imgui.end()
        self._overlay(editor)

    def set_tool(self, editor, tool: str) -> None:
        self.tool, self.gesture = tool, None
        editor.state.message = f"{LABELS[tool]}: {HINTS[tool]}"

    def _overlay(self, editor) -> None:
        """The aim handle of the selected spot or directional light, and the shadow tool's line."""
        imgui = editor.imgui
        draw = imgui.get_foreground_draw_list()
        handle = self.handle(editor)
        if handle is not None:
            (hx, hy), (ax, ay) = handle
            colour = imgui.get_color_u32(imgui.ImVec4(1.0, 0.85, 0.1, 1.0))
            draw.add_line(imgui.ImVec2(ax, ay), imgui.ImVec2(hx, hy), colour, px(1.0))
            draw.add_circle(imgui.ImVec2(hx, hy), px(7.0), colour, 20, px(2.0))
        g = self.gesture
        if g is not None and g["kind"] == "shadow":
            m = imgui.get_mouse_pos()
            colour = imgui.get_color_u32(imgui.ImVec4(0.3, 0.8, 1.0, 1.0))
            draw.add_line(imgui.ImVec2(*g["press"]), m, colour, px(2.0))
            draw.add_circle_filled(imgui.ImVec2(*g["press"]), px(4.0), colour)

    def handle(self, editor):
        """((x, y) of the aim handle, (x, y) of the light), window pixels, or None."""
        aim = self._aim(editor)
        return None if aim is None else aim[0]

    def _aim(self, editor):
        """(the handle's and the light's window pixels, the light's origin, its aim point) of
        the selected spot or directional light, or None; computed again only when the scene,
        the selection or the view changed (on a model the aim point is a ray through its BVH)."""
        st = editor.state
        if self.tool != "select" or st.selected is None or st.selected >= len(st.preset.lights):
            return None
        light = st.preset.lights[st.selected]
        if not can_look_through(light) or st.look_through == st.selected:
            return None
        view = editor.view_preset()
        rect = editor.viewport()
        key = (st.version, st.selected, view.camera, rect)
        if key != self._aim_key:
            vx, vy, w, h = rect
            vp = editor.renderer.view_proj(view, (w, h))
            origin, pivot = light_origin(light, st.preset), aim_point(light, st.preset)
            a, b = project(pivot, view, vp, (w, h)), project(origin, view, vp, (w, h))
            screen = None if a is None or b is None else ((vx + a[0], vy + a[1]), (vx + b[0], vy + b[1]))
            self._aim_key, self._aim_value = key, (None if screen is None else (screen, origin, pivot))
        return self._aim_value

    # ---- gestures -----------------------------------------------------------------
    def _pick(self, editor, x, y) -> Hit | None:
        vx, vy, w, h = editor.viewport()
        return pick(editor.view_preset(), x - vx, y - vy, (w, h))

    def press(self, editor, x, y) -> bool:
        """A left press in the viewport; True when a tool or the aim handle took it."""
        st = editor.state
        if self.tool == "select":
            aim = self._aim(editor)
            if aim is None or np.hypot(aim[0][0][0] - x, aim[0][0][1] - y) > px(HANDLE_PX):
                return False
            _, origin, pivot = aim
            eye = np.asarray(editor.view_preset().camera.position, dtype=np.float64)
            self.gesture = {"kind": "aim", "index": st.selected, "origin": origin,
                            "depth": float(np.linalg.norm(pivot - eye)), "key": f"light{st.selected}.aim"}
            return True
        mode = self.tool
        try:
            light = check(st.preset, st.selected if st.selected is not None else -1, mode)
        except ValueError as e:
            st.message = f"{LABELS[mode]}: {e}" if st.selected is not None else \
                f"{LABELS[mode]}: select a light first"
            return True
        hit = self._pick(editor, x, y)
        if hit is None:
            st.message = f"{LABELS[mode]}: nothing under the cursor; nothing changed"
            return True
        i = st.selected
        self.gesture = {"kind": mode, "index": i, "press": (x, y), "hit": hit, "key": f"light{i}.{mode}"}
        if mode != "shadow":
            self._apply(editor, self.gesture, light, hit)
        return True

    def drag(self, editor, x, y) -> bool:
        g = self.gesture
        if g is None:
            return False
        st = editor.state
        if g["kind"] == "aim":
            vx, vy, w, h = editor.viewport()
            hit = self._pick(editor, x, y)
            if hit is not None:
                point = hit.point
            else:                                          # nothing there: at the handle's depth
                origin, d = pixel_ray(editor.view_preset(), x - vx, y - vy, (w, h))
                point = origin + d * g["depth"]
            i = g["index"]
            st.history.hold(g["key"])
            st.edit("aim light", g["key"]).lights[i].direction = tuple(float(v) for v in unit(point - g["origin"]))
            return True
        if g["kind"] in ("target", "specular", "diffuse"):
            hit = self._pick(editor, x, y)
            if hit is not None:
                self._apply(editor, g, st.preset.lights[g["index"]], hit)
        return True

    def release(self, editor, x, y) -> bool:
        g, self.gesture = self.gesture, None
        if g is None:
            return False
        st = editor.state
        if g["kind"] == "shadow":
            at = self._pick(editor, x, y)
            if at is None:
                st.message = "Shadow: nothing under the release point; nothing changed"
            else:
                self._apply(editor, g, st.preset.lights[g["index"]], g["hit"], at)
        st.history.close()
        return True

    def _apply(self, editor, gesture: dict, light, hit: Hit, shadow_at: Hit | None = None) -> None:
        st = editor.state
        mode, i, key = gesture["kind"], gesture["index"], gesture["key"]
        pos, direction = apply(editor.view_preset(), light, mode, hit, shadow_at)
        st.history.hold(key)
        placed = st.edit(f"{mode} placement", key).lights[i]
        if pos is not None:
            placed.position = tuple(float(v) for v in pos)
        if direction is not None:
            placed.direction = tuple(float(v) for v in direction)
        st.message = f"{LABELS[mode]}: light {i + 1} placed"
