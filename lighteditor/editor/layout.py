"""Where the interface's windows go, placed every frame from the window's size and the
interface scale so that none covers another, from 800x600 at 100 % to 3840x2160 at 200 %:

- the menu bar along the top; the panel docked left under it (resizable; as wide as it was
  set at the scale in use, at most 60 % of the window, scrolling where it is too short);
- the tool bar along the viewport's top-left, its buttons wrapping onto more rows where the
  viewport is narrower than one row;
- the Screenshot window under the tool bar at the viewport's right edge, no wider than the
  viewport; the Timings window (View > Timings) at the viewport's bottom right, no taller
  than what the two above leave.

Dialogs (Help, the file browser, questions) float over the rest, as dialogs do.
``Layout.rects`` keeps where each window was drawn this frame (tests read them)."""

from __future__ import annotations

import numpy as np

from .ui_scale import px

__all__ = ["GAP", "Layout", "draw_ui"]

GAP = 8.0              # between the viewport's edge and the windows over it, at 100 %
PANEL_WIDTH = 380.0    # the panel's first width, its least and its most, at 100 %
PANEL_MIN, PANEL_MAX = 330.0, 900.0      # (330: its widest row, the add buttons)
TIMINGS_LEAST = 90.0   # the Timings window's height the Screenshot window leaves it, at 100 %


class Layout:
    def __init__(self, panel_base: float | None = None) -> None:
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        # the panel's width at 100 % (the user's; kept in settings.json, not as imgui.ini's pixels)
        self.panel_base: float | None = None
        if isinstance(panel_base, (int, float)) and 0 < panel_base < 10 * PANEL_MAX:
            self.panel_base = float(panel_base)
        self._want: float | None = None            # the width last asked of it
        self._panel_now: float | None = None       # its width last frame
        self.panel_scroll = 0.0                    # how far the panel scrolls (0: all of it shows)
        self.line_height = 0.0                     # a line of text this frame, pixels

    def record(self, imgui, name: str) -> None:
        """The current window's rectangle (x0, y0, x1, y1), window coordinates."""
        p, s = imgui.get_window_pos(), imgui.get_window_size()
        self.rects[name] = (p.x, p.y, p.x + s.x, p.y + s.y)

    def bottom(self, name: str, default: float) -> float:
        r = self.rects.get(name)
        return default if r is None else r[3]

    def panel_size(self, imgui, top: float, height: float) -> None:
        """The panel's next size and limits: the width the user gave it (kept at 100 %, so a
        new scale or a window too narrow for it for a while never loses it) times the scale,
        within its limits."""
        W = imgui.get_io().display_size.x
        most = max(px(120.0), 0.6 * W)
        least = min(px(PANEL_MIN), most)
        now = self._panel_now
        if now is not None and self._want is not None and abs(now - self._want) > 0.5:
            self.panel_base = now / px(1.0)                    # the user dragged its edge
        imgui.set_next_window_size_constraints(imgui.ImVec2(least, height - top),
                                               imgui.ImVec2(max(least, min(px(PANEL_MAX), most)), height - top))
        if self.panel_base is None:                            # its first frame: the saved layout's width
            imgui.set_next_window_size(imgui.ImVec2(px(PANEL_WIDTH), height - top), imgui.Cond_.first_use_ever)
            self._want = None
            return
        want = float(np.clip(self.panel_base * px(1.0), least, most))
        if now is None or abs(now - want) > 0.5:
            imgui.set_next_window_size(imgui.ImVec2(want, height - top), imgui.Cond_.always)
        self._want = want

    def panel_drawn(self, imgui) -> None:
        """After the panel's begin: where it is (and, its first frame, the width to keep)."""
        self.record(imgui, "panel")
        self._panel_now = imgui.get_window_width()
        if self.panel_base is None:
            self.panel_base = imgui.get_window_width() / px(1.0)
            self._want = imgui.get_window_width()

    def toolbar_pos(self, imgui, viewport) -> float:
        """Place the tool bar; returns the width its rows may take."""
        x, y, w, _ = viewport
        g = px(GAP)
        imgui.set_next_window_pos(imgui.ImVec2(x + g, y + g), imgui.Cond_.always)
        return max(1.0, w - 2 * g - 2 * imgui.get_style().window_padding.x)

    def screenshot_pos(self, imgui, viewport, height: float, timings: bool) -> None:
        """Under the tool bar, at the viewport's right edge, no wider than the viewport; no
        taller than leaves the Timings window (when shown) a few lines."""
        x, y, w, _ = viewport
        g = px(GAP)
        top = self.bottom("tools", y) + g
        imgui.set_next_window_pos(imgui.ImVec2(x + w - g, top), imgui.Cond_.always, imgui.ImVec2(1.0, 0.0))
        wide = max(1.0, w - 2 * g)
        imgui.set_next_window_size(imgui.ImVec2(min(px(350.0), wide), 0.0), imgui.Cond_.always)
        reserve = px(TIMINGS_LEAST) + g if timings else 0.0
        imgui.set_next_window_size_constraints(imgui.ImVec2(0.0, 0.0),
                                               imgui.ImVec2(wide, max(1.0, height - top - g - reserve)))

    def timings_pos(self, imgui, viewport, height: float) -> None:
        """At the viewport's bottom right, under the Screenshot window."""
        x, y, w, _ = viewport
        g = px(GAP)
        top = self.bottom("Screenshot", self.bottom("tools", y)) + g
        room = max(1.0, height - top - g)
        wide = max(1.0, w - 2 * g)
        imgui.set_next_window_pos(imgui.ImVec2(x + w - g, height - g), imgui.Cond_.always, imgui.ImVec2(1.0, 1.0))
        imgui.set_next_window_size(imgui.ImVec2(min(px(520.0), wide), min(px(330.0), room)), imgui.Cond_.always)


def quality_note(editor) -> str:
    """What the image shown drops to hold the frame budget, or how far the exact one is."""
    done, what = editor.rest.progress, editor.rest.what
    if done is not None:
        part = "the exact frame" if what == "exact" else f"sample {what + 1} of {editor.state.settings.samples}"
        return f"refining in bands: {done:.0%} of {part}"
    if editor.scale < 1.0:
        drop = f"{editor.dropped} off, " if editor.dropped else ""
        return f"moving: {drop}{editor.scale:.0%} resolution, exact at rest (View > Navigation)"
    return ""


def draw_ui(editor) -> None:
    """The frame's interface: menu bar, panel, Screenshot and tool bar windows, the
    selected light's handles, the Help and Timings windows, dialogs."""
    from .complexity_view import draw_legend
    from .ies_panel import serve_pick
    from .menus import draw_help, draw_menu
    from .panel import draw_panel, draw_quality, draw_status
    from .screenshots import screenshot_window
    from .timings import draw_timings
    from .viewport import translate_gizmo

    imgui = editor.imgui
    run = editor.guard.run                  # each window drawn through it: its bug is a message (editor/guard.py)
    editor.layout.rects.clear()
    editor.layout.line_height = imgui.get_text_line_height()
    run("menu bar", draw_menu, editor)
    W, H = editor.wnd.size
    editor.layout.rects["menu"] = (0.0, 0.0, float(W), float(editor.menu_height))

    def status():
        draw_status(editor.state, editor.frame_clock.shown(1.0), editor.ctx.info["GL_RENDERER"])
        note = quality_note(editor)
        if note:
            imgui.text_disabled(note)
        draw_quality(editor.state, editor.renderer.lists)

    width = run("panel", draw_panel, editor.state, editor.menu_height, H, status, editor.layout)
    if width is not None:
        editor.panel_width = width
    run("IES profile picker", serve_pick, editor)       # a light's IES "Choose..." (editor/ies_panel.py)
    run("tool bar", editor.tools.toolbar, editor)
    run("Screenshot window", screenshot_window, editor)
    state = editor.state
    looking = state.look_through is not None and state.look_through == state.selected
    editor._gizmo_active = not looking and bool(run("gizmo", translate_gizmo, state, imgui, editor.viewport(),
                                                    editor.view_preset().camera))
    if editor.show_help:
        run("Help window", draw_help, editor)
    if editor.show_timings:
        run("Timings window", draw_timings, editor)
    run("complexity legend", draw_legend, editor)   # View > Light complexity (editor/complexity_view.py)
    run("file browser", editor.browser.draw)
    if editor.native is not None:
        run("file dialog", editor.native.poll)
    run("unsaved-changes question", editor.confirm.draw, editor.save)
    run("recovery question", editor.recovery.draw)
    editor.guard.draw_notice(min(px(520.0), 0.8 * W))
