"""The app shell: one moderngl-window WindowConfig that forwards events to ImGui and the
editor, draws the viewport with the renderer, and renders only when something changed."""

from __future__ import annotations

import logging
import math
import os
import sys
import time
from collections import deque
from datetime import datetime
from pathlib import Path

import numpy as np

from .. import camera as cam
from ..resources import default_preset
from ..samples import MAX_SAMPLES
from .progressive import ProgressiveAA
from .recovery import Recovery
from .settings import Settings
from .state import EditorState

SHORTCUTS = [
    ("Ctrl+N", "new preset"), ("Ctrl+O", "open"), ("Ctrl+S", "save"), ("Ctrl+Shift+S", "save as"),
    ("Ctrl+Z", "undo"), ("Ctrl+Y / Ctrl+Shift+Z", "redo"), ("Ctrl+D", "duplicate the selected light"),
    ("Delete", "delete the selected light"), ("F", "frame the scene"), ("F12", "screenshot"),
    ("F1", "this help"), ("Ctrl+Q", "quit"),
    ("left drag", "orbit (on empty viewport) / move the selected light (on its gizmo)"),
    ("middle drag or Shift+left drag", "pan"), ("wheel", "zoom"), ("click a gizmo", "select its light"),
]


def has_display() -> bool:
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def run_editor(preset_path: str | None, window: str = "pyglet") -> int:
    """Open the editor (blocking). Returns the exit status."""
    if window != "headless" and not has_display():
        print("lighteditor: no display: use `lighteditor render`, or set DISPLAY", file=sys.stderr)
        return 1
    app = create_app(preset_path, window=window)
    if app.state.last_error and preset_path:
        print(f"lighteditor: {app.state.last_error}", file=sys.stderr)
    app.run()
    return 0


def create_app(preset_path: str | None = None, window: str = "pyglet", size=None):
    """Create the window and the editor (tests use window="headless")."""
    if window == "headless":
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import moderngl_window as mglw

    from ..renderer import GizmoDrawer, Renderer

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
            self.editor = Editor(self.wnd, self.ctx, settings, preset_path, Renderer, GizmoDrawer)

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


class Editor:
    """Everything between window events and the state, renderer and panel."""

    def __init__(self, wnd, ctx, settings: Settings, preset_path, renderer_cls, gizmo_cls):
        from imgui_bundle import imgui
        from imgui_bundle.python_backends.opengl_backend_programmable import ProgrammablePipelineRenderer

        from .files import Confirm, FileBrowser, NativeDialog, native_dialogs_available

        self.wnd, self.ctx = wnd, ctx
        self.imgui = imgui
        imgui.create_context()
        self.io = imgui.get_io()
        settings.imgui_ini.parent.mkdir(parents=True, exist_ok=True)
        self._ini = str(settings.imgui_ini)
        self.io.set_ini_filename(self._ini)
        self.io.config_flags |= imgui.ConfigFlags_.nav_enable_keyboard
        self.ui = ProgrammablePipelineRenderer()
        self.renderer = renderer_cls(ctx)
        self.gizmo_drawer = gizmo_cls(ctx)
        self.state = EditorState(preset=None, settings=settings,  # type: ignore[arg-type]
                                 check_scene=self.renderer.scene_parts)
        self.state.new()
        self.state.path = None
        path = preset_path or str(default_preset())
        if not self.state.open(path) and preset_path is None:
            self.state.new()
        self.recovery = Recovery.start(self.state)      # autosave; offers what a crash left
        self.browser = FileBrowser()
        self.native = NativeDialog() if native_dialogs_available() else None
        self.confirm = Confirm()
        self.show_help = False
        self.quit_requested = False
        self.frame_ms: deque[float] = deque(maxlen=120)
        self.scene_draws = 0
        self.frames = 0
        self._drawn = None
        self.aa = ProgressiveAA()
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
        self._pending_wheel = 0.0
        self._veto_close = False
        self._gizmo_key = None
        self._gizmo_lines = None
        self._keep_escape(wnd)
        self.menu_height = 20.0

    @staticmethod
    def _keep_escape(wnd) -> None:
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
                wnd.render(time.monotonic(), 1 / 60)
                wnd.swap_buffers()          # also dispatches events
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
        return (idle < 0.5 or waiting or self._drawn != self._view_key()
                or self.aa.pending(self.state.settings.samples)
                or self.aa.prime_due(self.state, self._view_key(), idle))

    def _view_key(self):
        return (self.state.version, self.gl_viewport())

    def shutdown(self) -> None:
        s = self.state.settings
        try:
            s.window_size = tuple(self.wnd.size)
            if hasattr(self.wnd, "position"):
                s.window_position = tuple(self.wnd.position)
        except Exception:  # noqa: BLE001
            pass
        s.screenshot_size = tuple(self.screenshot_size) if all(self.screenshot_size) else None
        self.imgui.save_ini_settings_to_disk(self._ini)
        s.save()
        self.recovery.close()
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
        io.display_size = imgui.ImVec2(*self.wnd.size)
        io.delta_time = 1 / 60
        W, H = self.wnd.buffer_size
        if W <= 0 or H <= 0:
            return
        vx, vy, w, h = self.gl_viewport()
        preset = self.state.render_preset()
        key = self._view_key()
        if self._drawn != key:
            t0 = time.perf_counter()
            self.renderer.budget = self.state.settings.budget
            self.renderer.heatmap = self.state.settings.heatmap
            self.renderer.shadows = self.state.settings.shadows
            self.renderer.mark_dirty()
            try:
                self.renderer.draw_edit(preset, (w, h), self.state.take_changed())   # relights what changed
                self.ctx.finish()
            except Exception as e:  # noqa: BLE001 - RenderError: too many lights
                self.state.last_error = str(e)
            self.frame_ms.append(1000 * (time.perf_counter() - t0))
            self.scene_draws += 1
            self._drawn = key
            self.aa.restart()
        elif self.aa.pending(self.state.settings.samples) and time.monotonic() - self._last_input > 0.15:
            self.aa.step(self.renderer, preset, (w, h), self.state.settings.samples)
        elif self.aa.prime_due(self.state, key, time.monotonic() - self._last_input):
            self.aa.prime(self.renderer, self.state, preset, key, (w, h))   # its first drag: a relight
        screen = self.wnd.fbo
        screen.use()
        screen.viewport = (0, 0, W, H)
        screen.clear(0.1, 0.1, 0.11, 1.0)
        if self.renderer.radiance_texture is not None:
            self.renderer.encode_to(screen, preset.encoding, (vx, vy, w, h))
        from .gizmos import build_lines

        view_proj = self.renderer.view_proj(self.state.preset, (w, h))
        # rebuilt only when the scene, the selection or the toggles change (100 lights: ~40 ms)
        gizmo_key = (self.state.version, self.state.selected, tuple(self.state.settings.gizmos.items()))
        if gizmo_key != self._gizmo_key:
            self._gizmo_key = gizmo_key
            self._gizmo_lines = build_lines(self.state.preset, self.state.selected, self.state.settings.gizmos)
        lines = self._gizmo_lines
        self.gizmo_drawer.draw(screen, lines, view_proj, (vx, vy, w, h))
        screen.viewport = (0, 0, W, H)
        imgui.new_frame()
        self._draw_ui()
        self._viewport_input()     # now ImGui and ImGuizmo know what the mouse is over
        imgui.render()
        screen.use()
        self.ui.render(imgui.get_draw_data())
        if self.state.title != self._last_title:
            self._last_title = self.state.title
            try:
                self.wnd.title = self._last_title
            except Exception:  # noqa: BLE001
                pass

    def _draw_ui(self) -> None:
        from .panel import draw_panel, draw_quality, draw_status

        self._menu()
        W, H = self.wnd.size
        def status():
            draw_status(self.state, np.array(self.frame_ms), self.ctx.info["GL_RENDERER"])
            draw_quality(self.state, self.renderer.lists)

        self.panel_width = draw_panel(self.state, self.menu_height, H, status)
        self._screenshot_window()
        self._translate_gizmo()
        if self.show_help:
            self._help()
        self.browser.draw()
        if self.native is not None:
            self.native.poll()
        self.confirm.draw(self.save)
        self.recovery.draw()

    # ---- menus and windows ---------------------------------------------------------
    def _menu(self) -> None:
        imgui = self.imgui
        from .files import preset_menu

        if not imgui.begin_main_menu_bar():
            return
        self.menu_height = imgui.get_window_size().y
        if imgui.begin_menu("File"):
            if imgui.menu_item_simple("New", "Ctrl+N"):
                self.new()
            if imgui.menu_item_simple("Open...", "Ctrl+O"):
                self.open_dialog()
            preset_menu(self.state.settings.user_presets, self.open_path)
            if imgui.begin_menu("Open recent", bool(self.state.settings.recent)):
                for r in self.state.settings.recent:
                    if imgui.menu_item_simple(r):
                        self.open_path(Path(r))
                imgui.end_menu()
            imgui.separator()
            if imgui.menu_item_simple("Save", "Ctrl+S"):
                self.save()
            if imgui.menu_item_simple("Save As...", "Ctrl+Shift+S"):
                self.save_as_dialog()
            imgui.separator()
            if imgui.menu_item_simple("Open Model..."):
                self.open_model_dialog()
            if imgui.menu_item_simple("Import glTF lights..."):
                self.import_gltf_dialog()
            if imgui.menu_item_simple("Export glTF lights..."):
                self.export_gltf_dialog()
            imgui.separator()
            if imgui.menu_item_simple("Screenshot", "F12"):
                self.screenshot()
            imgui.separator()
            if imgui.menu_item_simple("Quit", "Ctrl+Q"):
                self.request_quit()
            imgui.end_menu()
        if imgui.begin_menu("Edit"):
            h = self.state.history
            if imgui.menu_item_simple(f"Undo {h.undo_label}", "Ctrl+Z", False, h.can_undo()):
                self.state.undo()
            if imgui.menu_item_simple(f"Redo {h.redo_label}", "Ctrl+Y", False, h.can_redo()):
                self.state.redo()
            has = self.state.selected is not None
            if imgui.menu_item_simple("Duplicate light", "Ctrl+D", False, has):
                self.state.duplicate_light(self.state.selected)
            if imgui.menu_item_simple("Delete light", "Delete", False, has):
                self.state.remove_light(self.state.selected)
            imgui.end_menu()
        if imgui.begin_menu("View"):
            g = self.state.settings.gizmos
            for key, label in (("icons", "Light icons"), ("cones", "Spot cones"),
                               ("directions", "Directions"), ("ranges", "Point light reach (1 step of 8 bits)")):
                clicked, g[key] = imgui.menu_item(label, "", g.get(key, True))
            s = self.state.settings
            clicked, shadows = imgui.menu_item("Shadows", "", s.shadows)
            if clicked:
                s.shadows = shadows
                self.state.changed_view()
            if imgui.begin_menu("Anti-aliasing"):
                for n in (1, 2, 4, 8, 16):
                    if imgui.menu_item(f"{n} sample{'s' if n > 1 else ''}" + (" (off)" if n == 1 else ""),
                                       "", s.samples == n)[0]:
                        s.samples = n
                        self.state.changed_view()
                imgui.end_menu()
            clicked, heat = imgui.menu_item("Heat map of lights per piece", "", self.state.settings.heatmap)
            if clicked:
                self.state.settings.heatmap = heat
                self.state.changed_view()
            if imgui.menu_item_simple("Frame scene", "F"):
                self.frame_scene()
            imgui.end_menu()
        if imgui.begin_menu("Help"):
            if imgui.menu_item_simple("Shortcuts", "F1"):
                self.show_help = True
            imgui.end_menu()
        mark = " *" if self.state.dirty else ""
        imgui.text_disabled(f"   {self.state.path.name if self.state.path else 'untitled'}{mark}")
        imgui.end_main_menu_bar()

    def _help(self) -> None:
        imgui = self.imgui
        imgui.set_next_window_size(imgui.ImVec2(640, 0), imgui.Cond_.appearing)
        _, self.show_help = imgui.begin("Help", True)
        if imgui.begin_table("shortcuts", 2, imgui.TableFlags_.row_bg):
            for keys, what in SHORTCUTS:
                imgui.table_next_row()
                imgui.table_next_column()
                imgui.text(keys)
                imgui.table_next_column()
                imgui.text_disabled(what)
            imgui.end_table()
        imgui.end()

    def _screenshot_window(self) -> None:
        imgui = self.imgui
        s = self.state.settings
        W, _ = self.wnd.size
        imgui.set_next_window_pos(imgui.ImVec2(float(max(400, W - 360)), 30), imgui.Cond_.first_use_ever)
        imgui.set_next_window_size(imgui.ImVec2(350, 150), imgui.Cond_.first_use_ever)
        imgui.set_next_window_collapsed(True, imgui.Cond_.first_use_ever)
        if not imgui.begin("Screenshot")[0]:
            imgui.end()
            return
        _, s.screenshot_dir = imgui.input_text("folder", s.screenshot_dir or str(Path.cwd()))
        imgui.same_line()
        if imgui.small_button("..."):
            self.file_dialog("folder", lambda p: setattr(s, "screenshot_dir", str(p)),
                             Path(s.screenshot_dir or Path.cwd()))
        _, self.screenshot_size = imgui.input_int2("size (0 = viewport)", self.screenshot_size)
        changed, n = imgui.slider_int("anti-aliasing samples", int(s.screenshot_samples), 1, 16)
        if changed:
            s.screenshot_samples = max(1, min(MAX_SAMPLES, int(n)))
        if imgui.button("Save screenshot (F12)"):
            self.screenshot()
        if self.last_screenshot:
            imgui.text_wrapped(f"saved {self.last_screenshot}")
        imgui.end()

    def _translate_gizmo(self) -> None:
        """ImGuizmo translate handle on the selected point or spot light."""
        from imgui_bundle import imguizmo

        from ..lights import PointLight, SpotLight

        gz = imguizmo.im_guizmo
        gz.begin_frame()
        st = self.state
        self._gizmo_active = False
        if st.selected is None or st.selected >= len(st.preset.lights):
            return
        light = st.preset.lights[st.selected]
        if not isinstance(light, (PointLight, SpotLight)):
            return
        x, y, w, h = self.viewport()
        gz.set_drawlist(self.imgui.get_background_draw_list())
        gz.set_rect(x, y, w, h)
        view = gz.Matrix16(cam.view_relative(st.preset.camera).astype(np.float32).ravel().tolist())
        proj = gz.Matrix16(cam.projection(st.preset.camera, w / h).astype(np.float32).ravel().tolist())
        rel = np.asarray(light.position) - np.asarray(st.preset.camera.position)
        obj = gz.Matrix16([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(rel[0]), float(rel[1]), float(rel[2]), 1])
        key = f"light{st.selected}.position"
        if gz.manipulate(view, proj, gz.OPERATION.translate, gz.MODE.world, obj):
            t = np.asarray(obj.values[12:15], dtype=np.float64) + np.asarray(st.preset.camera.position)
            st.edit("move light", key).lights[st.selected].position = tuple(float(x) for x in t)
        if gz.is_using():
            st.history.hold(key)
            self._gizmo_active = True
        self._gizmo_active = self._gizmo_active or gz.is_over()

    # ---- actions ---------------------------------------------------------------------
    def guarded(self, label: str, action) -> None:
        if self.state.dirty:
            self.confirm.ask(label, action)
        else:
            action()

    def new(self) -> None:
        self.guarded("start a new preset", self.state.new)

    def open_path(self, path: Path) -> None:
        self.guarded(f"open {Path(path).name}", lambda: self.state.open(path))

    def open_dialog(self) -> None:
        folder = self.state.path.parent if self.state.path else Path.cwd()
        self.guarded("open another file",
                     lambda: self.file_dialog("open", self.state.open, folder))

    def save(self) -> bool:
        """Save in place; untitled documents and shipped presets go to Save As."""
        if self.state.path is None or self.state.is_shipped:
            self.save_as_dialog()
            return False
        return self.state.save()

    def save_as_dialog(self) -> None:
        st = self.state
        folder = st.path.parent if st.path and not st.is_shipped else st.settings.user_presets
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            folder = Path.cwd()
        name = self.state.path.name if self.state.path else "my_preset.json"
        self.file_dialog("save", self.state.save, folder, name)

    def file_dialog(self, mode: str, on_done, folder: Path, name: str = "",
                    suffixes: tuple[str, ...] = (".json",), title: str = "") -> None:
        """The native dialog where the system has one, else the ImGui browser."""
        if self.native is not None:
            self.native.start(mode, on_done, folder, name, suffixes, title)
        else:
            self.browser.start(mode, on_done, folder, name, suffixes, title)

    def _folder(self) -> Path:
        st = self.state
        return st.path.parent if st.path and not st.is_shipped else Path.cwd()

    def open_model_dialog(self) -> None:
        from ..models import MODEL_SUFFIXES

        self.file_dialog("open", self.open_model, self._folder(), suffixes=MODEL_SUFFIXES,
                         title="Open model")

    def open_model(self, path: Path) -> bool:
        """Light the user's model; a model that fails to load leaves the scene as it was."""
        st = self.state
        trial = st.preset.copy()
        trial.scene, trial.model = "model", str(Path(path).resolve())
        try:
            parts = self.renderer.scene_parts(trial)
        except Exception as e:  # noqa: BLE001 - RenderError with the file and the reason
            st.last_error = str(e)
            return False
        p = st.edit("open model")
        p.scene, p.model = "model", trial.model
        if st.path is not None:
            p.base_dir = st.path.resolve().parent
        self.frame_scene(parts, record=False)
        st.last_error = ""
        st.message = f"lighting {Path(path).name}"
        return True

    def import_gltf_dialog(self) -> None:
        self.file_dialog("open", self.import_gltf, self._folder(), suffixes=(".gltf", ".glb"),
                         title="Import glTF lights")

    def import_gltf(self, path: Path) -> bool:
        """Add the lights of a glTF file (one undo step); the messages say what was mapped."""
        from ..gltf_lights import GltfError, import_lights

        try:
            lights, messages = import_lights(path)
        except GltfError as e:
            self.state.last_error = str(e)
            return False
        if lights:
            self.state.edit(f"import {len(lights)} glTF lights").lights.extend(lights)
            self.state.selected = len(self.state.preset.lights) - 1
        self.state.message = "\n".join([f"imported {len(lights)} lights from {Path(path).name}"] + messages)
        return True

    def export_gltf_dialog(self) -> None:
        name = (self.state.path.stem if self.state.path else "lights") + ".gltf"
        self.file_dialog("save", self.export_gltf, self._folder(), name, suffixes=(".gltf", ".glb"),
                         title="Export glTF lights")

    def export_gltf(self, path: Path) -> bool:
        from ..gltf_lights import GltfError, export_lights

        try:
            export_lights(self.state.preset.lights, path)
        except GltfError as e:
            self.state.last_error = str(e)
            return False
        self.state.message = f"exported the lights to {path}"
        return True

    def request_quit(self) -> None:
        self.guarded("quit", self._quit)

    def _quit(self) -> None:
        self.quit_requested = True
        self.wnd.is_closing = True

    def on_window_close(self) -> None:
        """The window's close button: with unsaved changes, ask first."""
        if self.state.dirty and not self.quit_requested:
            self._veto_close = True
            self.confirm.ask("close the window", self._quit)
            self._last_input = time.monotonic()

    def _keep_open(self) -> None:
        """Undo the close that the window library already flagged (pyglet sets has_exit)."""
        if self._veto_close:
            self._veto_close = False
            inner = getattr(self.wnd, "_window", None)
            if inner is not None and hasattr(inner, "has_exit"):
                inner.has_exit = False
            self.wnd.is_closing = False

    def screenshot(self) -> Path | None:
        from ..images import save_png

        s = self.state.settings
        folder = Path(s.screenshot_dir or Path.cwd()).expanduser()
        size = tuple(self.screenshot_size) if all(v > 0 for v in self.screenshot_size) \
            else tuple(self.gl_viewport()[2:])
        name = datetime.now().strftime("lighteditor-%Y%m%d-%H%M%S")
        path = folder / f"{name}.png"
        n = 1
        while path.exists():
            path = folder / f"{name}-{n}.png"
            n += 1
        try:
            image = self.renderer.render_image(self.state.render_preset(), size,
                                               samples=max(1, int(s.screenshot_samples)))
            save_png(image, path)
        except Exception as e:  # noqa: BLE001 - shown in the panel, nothing lost
            self.state.last_error = f"screenshot failed: {e}"
            return None
        finally:
            self._drawn = None               # the radiance target was reused: redraw
        self.last_screenshot = path
        self.state.message = f"screenshot saved: {path}"
        return path

    def frame_scene(self, parts=None, record: bool = True) -> None:
        """Fit the geometry (and, for the built-in scenes, the positional lights) in view;
        ``record=False`` when it is part of an edit already recorded."""
        from ..lights import PointLight, SpotLight

        p = self.state.preset
        if parts is not None or p.scene == "model":
            try:
                parts = parts or self.renderer.scene_parts(p)
            except Exception as e:  # noqa: BLE001
                self.state.last_error = str(e)
                return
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
        camera = self.state.edit("frame scene").camera if record else self.state.preset.camera
        camera.target = tuple(float(x) for x in centre)
        camera.position = tuple(float(x) for x in centre - fwd * dist)
        camera.far = max(camera.far, 4 * dist)

    # ---- camera -------------------------------------------------------------------------
    def orbit(self, dx: float, dy: float) -> None:
        c = self.state.preset.camera
        off = np.asarray(c.position) - np.asarray(c.target)
        dist = np.linalg.norm(off)
        yaw = math.degrees(math.atan2(off[0], off[2])) - dx * 0.4
        pitch = math.degrees(math.asin(max(-1.0, min(1.0, off[1] / dist)))) + dy * 0.4
        pitch = max(-89.0, min(89.0, pitch))
        camera = self.state.edit("orbit camera", "camera").camera
        camera.position = tuple(float(x) for x in cam.orbit_position(c.target, yaw, pitch, dist))
        camera.up = (0.0, 1.0, 0.0)

    def pan(self, dx: float, dy: float) -> None:
        c = self.state.preset.camera
        r, u, _ = cam.basis(c)
        dist = np.linalg.norm(np.asarray(c.position) - np.asarray(c.target))
        h = self.viewport()[3]
        k = 2 * dist * math.tan(math.radians(c.fov_y_deg) / 2) / max(h, 1)
        move = (-dx * r + dy * u) * k
        camera = self.state.edit("pan camera", "camera").camera
        camera.position = tuple(float(x) for x in np.asarray(c.position) + move)
        camera.target = tuple(float(x) for x in np.asarray(c.target) + move)

    def zoom(self, steps: float) -> None:
        c = self.state.preset.camera
        t = np.asarray(c.target)
        off = np.asarray(c.position) - t
        f = 0.88 ** steps
        new = off * f
        if np.linalg.norm(new) < 1e-3 or np.linalg.norm(new) > 0.9 * c.far:
            return
        self.state.edit("zoom camera", "camera").camera.position = tuple(float(x) for x in t + new)

    # ---- input -------------------------------------------------------------------------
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
            if st.selected is not None:
                actions[k.DELETE] = lambda: st.remove_light(st.selected)
        fn = actions.get(key)
        if fn is None:
            return False
        fn()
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
            if self._drag_mode is not None:
                self.state.history.close()
            self._drag_mode = None
            self._pending_press = None
            return
        # decided in the next frame, once ImGui has seen the mouse at (x, y)
        self._pending_press = (x, y, b, bool(self.wnd.modifiers.shift))

    def _viewport_input(self) -> None:
        press, self._pending_press = self._pending_press, None
        wheel, self._pending_wheel = self._pending_wheel, 0.0
        if self.io.want_capture_mouse or self._gizmo_active:
            return
        if wheel:
            self.zoom(wheel)
        if press is not None:
            self._press(*press)

    def _press(self, x, y, b, shift) -> None:
        vx, vy, w, h = self.viewport()
        if not (vx <= x < vx + w and vy <= y < vy + h):
            return
        if b == 0 and not shift:
            vp = self.renderer.view_proj(self.state.preset, (w, h))
            from .gizmos import pick

            hit = pick(self.state.preset, vp, (w, h), x - vx, y - vy)
            if hit is not None:
                self.state.selected = hit
                self.state.changed_view()
                self._drag_mode = None
                return
            self._drag_mode = "orbit"
        elif b == 2 or (b == 0 and shift):
            self._drag_mode = "pan"

    def on_mouse_drag(self, x, y, dx, dy) -> None:
        self._touch()
        self.io.add_mouse_pos_event(float(x), float(y))
        if self._drag_mode == "orbit":
            self.orbit(dx, dy)
        elif self._drag_mode == "pan":
            self.pan(dx, dy)

    def on_scroll(self, dx, dy) -> None:
        self._touch()
        self.io.add_mouse_wheel_event(float(dx), float(dy))
        self._pending_wheel += dy
