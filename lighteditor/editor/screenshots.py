"""Screenshots: the viewport's scene (or a chosen size) rendered offscreen without UI or
gizmos, anti-aliased, into a timestamped PNG (8-bit, as shown) or OpenEXR (linear
radiance, with passes a layer per light group: gpu/light_groups.py); and the Screenshot
window's settings."""

from __future__ import annotations

from datetime import datetime
from pathlib import Path

from ..io.images import save_png
from ..scene.samples import MAX_SAMPLES

__all__ = ["screenshot_path", "screenshot_window", "take_screenshot"]


FORMATS = ("png", "exr")


def screenshot_path(folder: Path, ext: str = "png") -> Path:
    """``lighteditor-YYYYmmdd-HHMMSS.<ext>`` in ``folder``, with -1, -2... if taken."""
    name = datetime.now().strftime("lighteditor-%Y%m%d-%H%M%S")
    path = folder / f"{name}.{ext}"
    n = 1
    while path.exists():
        path = folder / f"{name}-{n}.{ext}"
        n += 1
    return path


def take_screenshot(editor) -> Path | None:
    """Render and save a screenshot; errors go to the Status section, nothing is lost."""
    s = editor.state.settings
    folder = Path(s.screenshot_dir or Path.cwd()).expanduser()
    size = tuple(editor.screenshot_size) if all(v > 0 for v in editor.screenshot_size) \
        else tuple(editor.gl_viewport()[2:])
    fmt = s.screenshot_format if s.screenshot_format in FORMATS else "png"
    path = screenshot_path(folder, fmt)
    samples = max(1, int(s.screenshot_samples))
    preset = editor.view_preset()
    try:
        if fmt == "exr":
            _save_exr(editor.renderer, preset, size, samples, s.screenshot_passes, path)
        else:
            save_png(editor.renderer.render_image(preset, size, samples=samples), path)
    except Exception as e:  # noqa: BLE001 - shown in the panel, nothing lost
        editor.state.last_error = f"screenshot failed: {e}"
        return None
    finally:
        editor._drawn = None               # the radiance target was reused: redraw
    editor.last_screenshot = path
    editor.state.message = f"screenshot saved: {path}"
    return path


def _save_exr(renderer, preset, size, samples: int, passes: bool, path: Path) -> None:
    from ..gpu.light_groups import render_passes
    from ..io.exr import exr_attributes, save_exr

    if passes:
        layers = render_passes(renderer, preset, size, samples)
    else:
        renderer.mark_dirty()
        layers = {"beauty": renderer.render_float(preset, size, samples, clamp=False)}
    names = [k for k in layers if k != "beauty"] if passes else None
    save_exr(path, layers, attributes=exr_attributes(preset, samples, names))


def screenshot_window(editor) -> None:
    """The Screenshot window: folder, size, samples and the Save button."""
    imgui = editor.imgui
    s = editor.state.settings
    _, H = editor.wnd.size
    editor.layout.screenshot_pos(imgui, editor.viewport(), H, editor.show_timings)    # under the tool bar (editor/layout.py)
    imgui.set_next_window_collapsed(True, imgui.Cond_.first_use_ever)
    opened = imgui.begin("Screenshot", None, imgui.WindowFlags_.no_move)[0]
    editor.layout.record(imgui, "Screenshot")
    if not opened:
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
    fmt = s.screenshot_format if s.screenshot_format in FORMATS else "png"
    changed, k = imgui.combo("format", FORMATS.index(fmt), ["PNG (8-bit, as shown)", "EXR (linear radiance)"])
    if changed:
        s.screenshot_format = FORMATS[k]
    if s.screenshot_format == "exr":
        _, s.screenshot_passes = imgui.checkbox("passes: a layer per light group", s.screenshot_passes)
        if imgui.is_item_hovered():
            imgui.set_tooltip("<group>.R, .G, .B per light group and the background beside the\n"
                              "beauty (R, G, B); the layers add up to the beauty")
    if imgui.button("Save screenshot (F12)"):
        editor.screenshot()
    if editor.last_screenshot:
        imgui.text_wrapped(f"saved {editor.last_screenshot}")
    imgui.end()
