"""Window input for the editor: keys and characters forwarded to ImGui, the global
shortcuts, and mouse presses, drags and the wheel in the viewport (select, orbit, pan,
zoom). A mixin of :class:`lighteditor.editor.app.Editor`."""

from __future__ import annotations

import time

from .tools import TOOL_KEYS
from .viewport import click

__all__ = ["WHEEL_PAUSE", "Input", "window_keys"]

WHEEL_PAUSE = 0.5      # seconds of wall time between wheel events that end a zoom gesture


class Input:
    """Event handlers; a viewport press is decided in the next frame, once ImGui has seen
    where the mouse is (so a click on a window over the viewport never orbits)."""

    def _touch(self) -> None:
        self._last_input = time.monotonic()

    def _build_key_map(self) -> dict:
        imgui, k = self.imgui, self.keys
        m = {k.TAB: imgui.Key.tab, k.LEFT: imgui.Key.left_arrow, k.RIGHT: imgui.Key.right_arrow,
             k.UP: imgui.Key.up_arrow, k.DOWN: imgui.Key.down_arrow, k.PAGE_UP: imgui.Key.page_up,
             k.PAGE_DOWN: imgui.Key.page_down, k.HOME: imgui.Key.home, k.END: imgui.Key.end,
             k.DELETE: imgui.Key.delete, k.SPACE: imgui.Key.space, k.BACKSPACE: imgui.Key.backspace,
             k.ENTER: imgui.Key.enter, k.ESCAPE: imgui.Key.escape}
        for ch in "ACDFNOQSVXYZ":
            m[getattr(k, ch)] = getattr(imgui.Key, ch.lower())
        return m

    def on_resize(self, w, h) -> None:
        self._touch()

    def on_key(self, key, action, modifiers) -> None:
        self._touch()
        k = self.keys
        down = action == k.ACTION_PRESS
        if action not in (k.ACTION_PRESS, k.ACTION_RELEASE):
            return
        io = self.io
        io.add_key_event(self.imgui.Key.mod_ctrl, bool(modifiers.ctrl))
        io.add_key_event(self.imgui.Key.mod_shift, bool(modifiers.shift))
        io.add_key_event(self.imgui.Key.mod_alt, bool(modifiers.alt))
        if key in self._key_map:
            io.add_key_event(self._key_map[key], down)
        if down:
            self.shortcut(key, bool(modifiers.ctrl), bool(modifiers.shift))

    def shortcut(self, key, ctrl: bool, shift: bool) -> bool:
        """Global shortcuts; returns True when one ran."""
        k, st = self.keys, self.state
        if self.browser.mode or self.confirm.open or self.recovery.asking or \
                (self.native is not None and self.native.open):
            return False
        typing = self.io.want_text_input
        actions = {}
        if ctrl:
            actions = {k.S: (self.save_as_dialog if shift else self.save), k.O: self.open_dialog,
                       k.N: self.new, k.Q: self.request_quit,
                       k.Z: (st.redo if shift else st.undo), k.Y: st.redo}
            if st.selected is not None:
                actions[k.D] = lambda: st.duplicate_light(st.selected)
        elif key == k.F12:
            actions = {k.F12: self.screenshot}
        elif key == k.F1:
            actions = {k.F1: lambda: setattr(self, "show_help", not self.show_help)}
        elif not typing:
            actions = {k.F: self.frame_scene}
            for name, tool in TOOL_KEYS.items():
                actions[getattr(k, name)] = (lambda t=tool: self.tools.set_tool(self, t))
            actions[k.L] = self.toggle_look_through
            if st.selected is not None:
                actions[k.DELETE] = st.delete_selection
        fn = actions.get(key)
        if fn is None:
            return False
        self.guard.call("shortcut", fn)
        return True

    def on_char(self, char) -> None:
        self._touch()
        self.io.add_input_character(ord(char))

    def on_mouse_move(self, x, y, dx, dy) -> None:
        self._touch()
        self.io.add_mouse_pos_event(float(x), float(y))

    def on_mouse_button(self, x, y, button, down: bool) -> None:
        self._touch()
        io = self.io
        io.add_mouse_pos_event(float(x), float(y))
        b = {1: 0, 2: 1, 3: 2}.get(button, 0)
        io.add_mouse_button_event(b, down)
        if not down:
            if self._pending_press is not None:    # a click within one frame: the press goes first
                self._pending_release = (x, y)
                return
            self.guard.call("release", self._release, x, y)
            return
        # decided in the next frame, once ImGui has seen the mouse at (x, y)
        self._pending_press = (x, y, b, bool(self.wnd.modifiers.shift))

    def _release(self, x, y) -> None:
        if self._drag_mode == "tool":
            self.tools.release(self, x, y)
        elif self._drag_mode is not None:
            self.state.history.close()
        self._drag_mode = None
        self._pending_press = None

    def _viewport_input(self) -> None:
        press, self._pending_press = self._pending_press, None
        release, self._pending_release = self._pending_release, None
        wheel, self._pending_wheel = self._pending_wheel, 0.0
        if not (self.io.want_capture_mouse or self._gizmo_active):
            if wheel:
                # one wheel gesture (events without a pause of WHEEL_PAUSE s of wall time between
                # them, however slow the frames): one undo step
                key = f"camera.zoom{self._wheel_gesture}"
                self.state.history.hold(key)
                self.zoom(wheel, key)
            if press is not None:
                self._press(*press)
        if release is not None:
            self._release(*release)

    def _press(self, x, y, b, shift) -> None:
        vx, vy, w, h = self.viewport()
        if not (vx <= x < vx + w and vy <= y < vy + h):
            return
        if b == 0 and not shift:
            if self.tools.press(self, x, y):         # a placement tool, or the aim handle
                self._drag_mode = "tool"
                return
            view = self.view_preset()
            vp = self.renderer.view_proj(view, (w, h))
            self._drag_mode = None if click(self.state, vp, (vx, vy, w, h), x, y, view) else "orbit"
        elif b == 2 or (b == 0 and shift):
            self._drag_mode = "pan"
        if self._drag_mode in ("orbit", "pan"):      # the whole drag, press to release: one step
            self.state.history.close()
            self.state.history.hold("camera" if self.state.look_through is None
                                    else f"light{self.state.look_through}.look")

    def on_mouse_drag(self, x, y, dx, dy) -> None:
        self._touch()
        self.io.add_mouse_pos_event(float(x), float(y))
        if self._drag_mode == "tool":
            self.guard.call("tool", self.tools.drag, self, x, y)
        elif self._drag_mode == "orbit":
            self.guard.call("navigation", self.orbit, dx, dy)
        elif self._drag_mode == "pan":
            self.guard.call("navigation", self.pan, dx, dy)

    def on_scroll(self, dx, dy) -> None:
        now = time.monotonic()
        if now - self._last_wheel > WHEEL_PAUSE:
            self._wheel_gesture += 1
        self._last_wheel = now
        self._touch()
        self.io.add_mouse_wheel_event(float(dx), float(dy))
        self._pending_wheel += dy


def keep_escape(wnd) -> None:
    """moderngl-window and pyglet both close the window on Escape; here Escape only
    reaches the editor (to cancel a dialog), through moderngl-window's handler."""
    wnd.exit_key = None
    inner = getattr(wnd, "_window", None)
    if inner is None or not hasattr(inner, "push_handlers"):
        return
    from pyglet.window import key as pyglet_key

    def on_key_press(symbol, modifiers):
        if symbol == pyglet_key.ESCAPE:
            wnd.on_key_press(symbol, modifiers)
            return True
        return None

    inner.push_handlers(on_key_press=on_key_press)


_KEY_NAMES = ([chr(c) for c in range(ord("A"), ord("Z") + 1)] + [f"F{i}" for i in range(1, 13)]
              + ["TAB", "LEFT", "RIGHT", "UP", "DOWN", "PAGE_UP", "PAGE_DOWN", "HOME", "END",
                 "DELETE", "SPACE", "BACKSPACE", "ENTER", "ESCAPE"])


def window_keys(wnd):
    """The window's key constants; the headless window leaves them all "undefined", so
    there (and only there) each key is named by itself, for injected events in tests."""
    keys = wnd.keys
    values = [getattr(keys, n, None) for n in _KEY_NAMES]
    if len(set(values)) == len(values):
        return keys
    from types import SimpleNamespace

    return SimpleNamespace(ACTION_PRESS=keys.ACTION_PRESS, ACTION_RELEASE=keys.ACTION_RELEASE,
                           **{n: n for n in _KEY_NAMES})
