"""The app shell: one moderngl-window WindowConfig that forwards events to ImGui and the
editor, draws the viewport with the renderer, and renders only when something changed."""

from __future__ import annotations

import logging
import os
import sys
import time
from pathlib import Path

from ..gpu.resolution import ResolutionScaler
from ..io.resources import default_preset
from . import look_through, navigation
from .actions import FileActions
from .complexity_view import ComplexityView
from .footprint_view import FootprintMonitor
from .frame_clock import FrameClock
from .guard import PanelGuard
from .input import Input, keep_escape, window_keys
from .layout import Layout, draw_ui
from .menus import SHORTCUTS
from .progressive import ProgressiveAA
from .recovery import Recovery
from .rest_bands import RestBands
from .scene_step import RelitCost, scene_step
from .screenshots import take_screenshot
from .settings import Settings
from .state import EditorState
from .still_frame import StillFrame
from .tools import Tools
from .ui_layer import UiLayer
from .ui_scale import UiScale, fit_window, has_display
from .viewport import GizmoDrawer, GizmoLines, hovered_light

__all__ = ["SHORTCUTS", "Editor", "create_app", "run_editor"]



def run_editor(preset_path: str | None, window: str = "pyglet", camera: str | None = None,
               ui_scale: str | None = None, frame_log: str | None = None) -> int:
    """Open the editor (blocking) on a preset or a glTF scene (``camera``: the file's
    camera of that name; ``ui_scale``: this run's interface scale, editor/ui_scale.py;
    ``frame_log``: a file that gets a line a frame, editor/frame_clock.py).
    Returns the exit status."""
    if window != "headless" and not has_display():
        print("lighteditor: no display: use `lighteditor render`, or set DISPLAY", file=sys.stderr)
        return 1
    app = create_app(preset_path, window=window, camera=camera, ui_scale=ui_scale)
    if frame_log:
        app.frame_clock = FrameClock(frame_log)
    if app.state.last_error and preset_path:
        print(f"lighteditor: {app.state.last_error}", file=sys.stderr)
    if app.ui_scale.error:
        print(f"lighteditor: {app.ui_scale.error}", file=sys.stderr)
    app.run()
    return 0


def create_app(preset_path: str | None = None, window: str = "pyglet", size=None, camera: str | None = None,
               ui_scale: str | None = None):
    """Create the window and the editor (tests use window="headless")."""
    if window == "headless":
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import moderngl_window as mglw

    from ..gpu.renderer import Renderer

    settings = Settings.load()

    class EditorWindow(mglw.WindowConfig):
        log_level = logging.WARNING
        gl_version = (3, 3)
        title = "lighteditor"
        window_size = tuple(size or settings.window_size)
        resizable = True
        vsync = True
        aspect_ratio = None

        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            self.editor = Editor(self.wnd, self.ctx, settings, preset_path, Renderer, GizmoDrawer, camera,
                                 ui_scale)

        def on_render(self, t, dt):
            self.editor.frame()

        def on_resize(self, w, h):
            self.editor.on_resize(w, h)

        def on_key_event(self, key, action, modifiers):
            self.editor.on_key(key, action, modifiers)

        def on_mouse_position_event(self, x, y, dx, dy):
            self.editor.on_mouse_move(x, y, dx, dy)

        def on_mouse_drag_event(self, x, y, dx, dy):
            self.editor.on_mouse_drag(x, y, dx, dy)

        def on_mouse_press_event(self, x, y, button):
            self.editor.on_mouse_button(x, y, button, True)

        def on_mouse_release_event(self, x, y, button):
            self.editor.on_mouse_button(x, y, button, False)

        def on_mouse_scroll_event(self, dx, dy):
            self.editor.on_scroll(dx, dy)

        def on_unicode_char_entered(self, char):
            self.editor.on_char(char)

        def on_close(self):
            self.editor.on_window_close()

    args = ["--window", window]
    if window == "headless":
        args += ["--backend", "egl"]
    config = mglw.create_window_config_instance(EditorWindow, args=args)
    return config.editor


class Editor(FileActions, Input):
    """Everything between window events and the state, renderer and panel: the main loop
    and one frame here; file actions (actions.py), input (input.py), the viewport's gizmos
    (viewport.py), navigation, menus and screenshots in modules of their own."""

    def __init__(self, wnd, ctx, settings: Settings, preset_path, renderer_cls, gizmo_cls, camera=None,
                 ui_scale=None):
        from imgui_bundle import imgui

        from .files import Confirm, FileBrowser, NativeDialog, native_dialogs_available

        self.wnd, self.ctx = wnd, ctx
        self.imgui = imgui
        imgui.create_context()
        self.io = imgui.get_io()
        settings.imgui_ini.parent.mkdir(parents=True, exist_ok=True)
        self._ini = str(settings.imgui_ini)
        self.io.set_ini_filename(self._ini)
        self.io.config_flags |= imgui.ConfigFlags_.nav_enable_keyboard
        self.ui_scale = UiScale(settings, ui_scale)
        UiScale.add_fonts(imgui)
        self.ui_scale.update(wnd)
        fit_window(wnd, settings, self.ui_scale.scale)
        self.ui = UiLayer(ctx)          # ImGui's drawing, beside the viewport kept (editor/ui_layer.py)
        self.still = StillFrame()       # a frame that would draw what is on the screen draws nothing
        self.presented = True           # the last frame drew something (else no swap)
        self.renderer = renderer_cls(ctx)
        self.gizmo_drawer = gizmo_cls(ctx)
        self.state = EditorState(preset=None, settings=settings,  # type: ignore[arg-type]
                                 check_scene=self.renderer.scene_parts)
        self.state.new()
        self.state.path = None
        path = preset_path or str(default_preset())
        if not self.state.open(path, camera) and preset_path is None:
            self.state.new()
        self.recovery = Recovery.start(self.state)      # autosave; offers what a crash left
        self.guard = PanelGuard(imgui, self.state)     # a panel's bug: a message (editor/guard.py)
        self.browser = FileBrowser()
        self.native = NativeDialog() if native_dialogs_available() else None
        self.confirm = Confirm()
        self.show_help = False
        self.show_timings = False      # View > Timings (editor/timings.py): the renderer's pass clock on
        self.quit_requested = False
        self.frame_clock = FrameClock()    # the whole frame: the Status, --frame-log (editor/frame_clock.py)
        self.scene_draws = 0
        self.frames = 0
        self._drawn = None
        self.aa = ProgressiveAA()
        self.footprints = self.state.footprints = FootprintMonitor()
        self.complexity = ComplexityView()
        self._last_input = time.monotonic()
        self.keys = window_keys(wnd)
        self._drag_mode: str | None = None
        self._gizmo_active = False
        self.last_screenshot: Path | None = None
        self.screenshot_size = list(settings.screenshot_size or (0, 0))
        self._key_map = self._build_key_map()
        if settings.window_position and hasattr(wnd, "position"):
            try:
                wnd.position = tuple(settings.window_position)
            except Exception:  # noqa: BLE001 - some backends cannot move windows
                pass
        self._last_title = ""
        self.panel_width = 380.0
        self._pending_press = None
        self._pending_release = None
        self._pending_wheel = 0.0
        self._wheel_gesture = 0
        self._last_wheel = -1e9
        self._veto_close = False
        self._gizmo_lines = GizmoLines()
        self.tools = Tools()
        self.layout = Layout(settings.panel_width)
        self.scaler = ResolutionScaler(settings.frame_budget_ms)
        self.scale = 1.0                  # the resolution scale of the image shown (1: full, exact)
        self.rest = RestBands()           # the exact frame and samples at rest, in bands (editor/rest_bands.py)
        self.relit = RelitCost()
        self.scaler_bare = ResolutionScaler(settings.frame_budget_ms)   # moving frames without shadows
        self.dropped = ""                 # what the image shown drops besides resolution ("shadows")
        keep_escape(wnd)
        self.menu_height = 20.0

    # ---- main loop ------------------------------------------------------------------
    def run(self) -> None:
        """Render on demand: frames only after input or a change; sleep otherwise."""
        wnd = self.wnd
        while not self.quit_requested:
            self._keep_open()
            self.recovery.tick()            # debounced: writes a few seconds after the last edit
            if wnd.is_closing:
                break
            if self.needs_frame():
                t0 = time.monotonic()
                wnd.render(t0, 1 / 60)
                if self.presented:
                    wnd.swap_buffers()      # also dispatches events
                else:
                    self.poll_events()      # (a still frame: the screen shows it already)
                self.frame_clock.end(self.presented)   # the whole frame, its swap included
                if not self.presented:      # no swap to wait for: the next frame at the display's pace
                    time.sleep(max(0.0, 1 / 60 - (time.monotonic() - t0)))
            else:
                self.poll_events()
                time.sleep(1 / 60)
        self.shutdown()

    def poll_events(self) -> None:
        inner = getattr(self.wnd, "_window", None)
        if inner is not None and hasattr(inner, "dispatch_events"):
            inner.dispatch_events()

    def needs_frame(self) -> bool:
        """True after input (for a short while, so ImGui can settle) or when the view is stale."""
        idle = time.monotonic() - self._last_input
        waiting = self.native is not None and self.native.open
        return (idle < 0.5 or waiting or self._drawn != self._view_key() or self.scale < 1.0 or self.rest.job is not None
                or self.aa.pending(self.state.settings.samples) or self.footprints.due(self, idle)
                or self.aa.prime_due(self.state, self._view_key(), idle))

    def _view_key(self):
        return (self.state.version, self.gl_viewport())

    def shutdown(self) -> None:
        self.state.settings.keep_window(self.wnd, self.screenshot_size)
        self.state.settings.panel_width = self.layout.panel_base
        self.imgui.save_ini_settings_to_disk(self._ini)
        self.state.settings.save()
        self.recovery.close()
        self.frame_clock.close()
        if not self.wnd.is_closing:
            self.wnd.close()

    # ---- one frame ------------------------------------------------------------------
    def viewport(self) -> tuple[int, int, int, int]:
        """The 3D viewport in window coordinates (x, y from the top, width, height):
        the window right of the panel and below the menu bar."""
        W, H = self.wnd.size
        x = min(int(self.panel_width), W - 1)
        y = min(int(self.menu_height), H - 1)
        return x, y, max(1, W - x), max(1, H - y)

    def gl_viewport(self) -> tuple[int, int, int, int]:
        """The viewport in framebuffer pixels, GL convention (origin bottom-left)."""
        x, y, w, h = self.viewport()
        W, H = self.wnd.size
        bw, bh = self.wnd.buffer_size
        sx, sy = bw / max(W, 1), bh / max(H, 1)
        return int(x * sx), 0, max(1, int(w * sx)), max(1, int(h * sy))

    def frame(self) -> None:
        imgui, io = self.imgui, self.io
        self.frames += 1
        clock = self.frame_clock
        clock.begin()
        io.display_size = imgui.ImVec2(*self.wnd.size)
        io.delta_time = 1 / 60
        W, H = self.wnd.buffer_size
        if W <= 0 or H <= 0:
            return
        # framebuffer pixels per window unit (2 on a Retina screen): ImGui draws and rasterises its fonts at it
        io.display_framebuffer_scale = imgui.ImVec2(W / max(1, self.wnd.size[0]), H / max(1, self.wnd.size[1]))
        vx, vy, w, h = self.gl_viewport()
        self.renderer.clock.begin()              # (nothing unless View > Timings is open)
        preset = self.view_preset()
        key = self._view_key()
        clock.kind = scene_step(self, preset, key, (w, h))      # the scene's work this frame (editor/scene_step.py)
        clock.mark("refine" if clock.kind in ("refine", "prime", "footprints") else "scene")
        screen, rect = self.wnd.fbo, (vx, vy, w, h)
        view_proj = self.renderer.view_proj(preset, (w, h))
        self.state.hovered = hovered_light(self)      # drawn whole among many (editor/viewport.py)
        # the clear, the viewport and the gizmos; not yet where the frame may be the last one again
        self.still.begin(self, preset, screen, rect, self._gizmo_lines.get(self.state, preset), view_proj, (W, H))
        self.ui_scale.update(self.wnd)          # the interface scale chosen now (editor/ui_scale.py)
        imgui.new_frame()
        draw_ui(self)
        self.guard.run("viewport tools", self._viewport_input)   # now ImGui and ImGuizmo know what the mouse is over
        imgui.render()
        self.presented = self.still.end(self, imgui.get_draw_data(), io.display_framebuffer_scale)   # False: still
        self.renderer.clock.mark("ui")
        clock.mark("ui")
        self.renderer.clock.end()
        if self.state.title != self._last_title:
            self._last_title = self.state.title
            try:
                self.wnd.title = self._last_title
            except Exception:  # noqa: BLE001
                pass

    # ---- delegates: screenshots, navigation, looking through a light ------------------
    def screenshot(self) -> Path | None:
        return take_screenshot(self)

    def view_preset(self):
        """What the viewport shows (editor/look_through.py: through a light, if it looks through one)."""
        return look_through.view_preset(self.state)

    def toggle_look_through(self) -> None:
        look_through.toggle(self.state)

    def frame_scene(self, parts=None, record: bool = True) -> None:
        """Fit the scene in view (navigation.frame_scene); a model's bounds come from the
        renderer. ``record=False`` when it is part of an edit already recorded."""
        if parts is None and self.state.preset.scene == "model":
            try:
                parts = self.renderer.scene_parts(self.state.preset)
            except Exception as e:  # noqa: BLE001
                self.state.last_error = str(e)
                return
        navigation.frame_scene(self.state, parts, record)

    def orbit(self, dx: float, dy: float) -> None:
        if self.state.look_through is not None:
            look_through.steer(self.state, self.state.look_through, "orbit", dx, dy)
        else:
            navigation.orbit(self.state, dx, dy)

    def pan(self, dx: float, dy: float) -> None:
        if self.state.look_through is not None:
            look_through.steer(self.state, self.state.look_through, "pan", dx, dy, self.viewport()[3])
        else:
            navigation.pan(self.state, dx, dy, self.viewport()[3])

    def zoom(self, steps: float, key: str = "camera") -> None:
        if self.state.look_through is not None:
            look_through.steer(self.state, self.state.look_through, "zoom", steps, key=key)
        else:
            navigation.zoom(self.state, steps, key)
