"""Screenshots: the viewport's scene (or a chosen size) rendered offscreen without UI or
gizmos, anti-aliased, into a timestamped PNG; and the Screenshot window's settings."""

from __future__ import annotations

from datetime import datetime
from pathlib import Path

from ..io.images import save_png
from ..scene.samples import MAX_SAMPLES

__all__ = ["screenshot_path", "screenshot_window", "take_screenshot"]


def screenshot_path(folder: Path) -> Path:
    """``lighteditor-YYYYmmdd-HHMMSS.png`` in ``folder``, with -1, -2... if taken."""
    name = datetime.now().strftime("lighteditor-%Y%m%d-%H%M%S")
    path = folder / f"{name}.png"
    n = 1
    while path.exists():
        path = folder / f"{name}-{n}.png"
        n += 1
    return path


def take_screenshot(editor) -> Path | None:
    """Render and save a screenshot; errors go to the Status section, nothing is lost."""
    s = editor.state.settings
    folder = Path(s.screenshot_dir or Path.cwd()).expanduser()
    size = tuple(editor.screenshot_size) if all(v > 0 for v in editor.screenshot_size) \
        else tuple(editor.gl_viewport()[2:])
    path = screenshot_path(folder)
    try:
        image = editor.renderer.render_image(editor.view_preset(), size,
                                             samples=max(1, int(s.screenshot_samples)))
        save_png(image, path)
    except Exception as e:  # noqa: BLE001 - shown in the panel, nothing lost
        editor.state.last_error = f"screenshot failed: {e}"
        return None
    finally:
        editor._drawn = None               # the radiance target was reused: redraw
    editor.last_screenshot = path
    editor.state.message = f"screenshot saved: {path}"
    return path


def screenshot_window(editor) -> None:
    """The Screenshot window: folder, size, samples and the Save button."""
    imgui = editor.imgui
    s = editor.state.settings
    W, _ = editor.wnd.size
    imgui.set_next_window_pos(imgui.ImVec2(float(max(400, W - 360)), 30), imgui.Cond_.first_use_ever)
    imgui.set_next_window_size(imgui.ImVec2(350, 150), imgui.Cond_.first_use_ever)
    imgui.set_next_window_collapsed(True, imgui.Cond_.first_use_ever)
    if not imgui.begin("Screenshot")[0]:
        imgui.end()
        return
    _, s.screenshot_dir = imgui.input_text("folder", s.screenshot_dir or str(Path.cwd()))
    imgui.same_line()
    if imgui.small_button("..."):
        editor.file_dialog("folder", lambda p: setattr(s, "screenshot_dir", str(p)),
                           Path(s.screenshot_dir or Path.cwd()))
    _, editor.screenshot_size = imgui.input_int2("size (0 = viewport)", editor.screenshot_size)
    changed, n = imgui.slider_int("anti-aliasing samples", int(s.screenshot_samples), 1, 16)
    if changed:
        s.screenshot_samples = max(1, min(MAX_SAMPLES, int(n)))
    if imgui.button("Save screenshot (F12)"):
        editor.screenshot()
    if editor.last_screenshot:
        imgui.text_wrapped(f"saved {editor.last_screenshot}")
    imgui.end()
