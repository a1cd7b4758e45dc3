"""The interface scale: how large text, padding, handles and hit areas are drawn (1: ImGui's
13 px font at 96 dpi). The 3D viewport always renders at the framebuffer's own resolution;
only the interface around it scales.

Chosen, first match wins:
1. ``lighteditor --ui-scale 1.5`` (this run only), else ``$LIGHTEDITOR_UI_SCALE``;
2. View > Interface size (persisted in the settings as ``ui_scale``), unless it is Auto;
3. Auto: what the platform says. Where the window's coordinates are already scaled (a
   framebuffer larger than the window: macOS Retina, Wayland) the interface is drawn at 1
   and ImGui rasterises its fonts at the framebuffer's density; elsewhere the display's dpi
   / 96, which pyglet reads from the window's screen (on X11 the ``Xft.dpi`` resource, the
   value desktops set for a 4K laptop screen: 192 gives 2).

The fonts are vector fonts rasterised at 13 px x the scale (ImGui >= 1.92 bakes glyphs at the
size drawn: sharp at any scale, not a stretched bitmap); ImGui's style sizes, ImPlot's and
ImGuizmo's are the defaults times the scale. Auto is looked at again every frame (cheap), so
a window moved to a screen of another dpi re-scales where the platform reports it.
"""

from __future__ import annotations

import math
import os
import sys

__all__ = ["ENV", "MAX_SCALE", "MIN_SCALE", "SIZES", "UiScale", "fit_window", "has_display", "parse_scale", "platform_scale", "px"]

ENV = "LIGHTEDITOR_UI_SCALE"
SIZES = (1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0)   # View > Interface size, besides Auto
MIN_SCALE, MAX_SCALE = 0.5, 4.0

# ImPlot's style sizes (it has no ScaleAllSizes of its own)
_PLOT_SIZES = ("plot_padding", "label_padding", "legend_padding", "legend_inner_padding", "legend_spacing",
               "mouse_pos_padding", "annotation_padding", "plot_default_size", "plot_min_size",
               "major_tick_len", "minor_tick_len", "major_tick_size", "minor_tick_size", "major_grid_size",
               "minor_grid_size", "plot_border_size", "digital_padding", "digital_spacing")
_GIZMO_SIZES = ("center_circle_size", "hatched_axis_line_thickness", "rotation_line_thickness",
                "rotation_outer_line_thickness", "scale_line_circle_size", "scale_line_thickness",
                "translation_line_arrow_size", "translation_line_thickness")


def parse_scale(text, where: str) -> float:
    """``text`` as an interface scale ("1.5", "150%"); ValueError naming ``where`` otherwise."""
    s = str(text).strip()
    try:
        v = float(s[:-1]) / 100.0 if s.endswith("%") else float(s)
    except ValueError:
        raise ValueError(f"{where}: {text!r} is not a scale (a number such as 1.5, or 150%)") from None
    if not (math.isfinite(v) and MIN_SCALE <= v <= MAX_SCALE):
        raise ValueError(f"{where}: {text!r} is outside {MIN_SCALE:g} to {MAX_SCALE:g}")
    return v


def platform_scale(wnd) -> tuple[float, str]:
    """(scale, where it came from) as the window's platform reports it (1 without one)."""
    inner = getattr(wnd, "_window", None)          # moderngl-window's pyglet window
    if inner is None:
        return 1.0, "no display scale (headless)"
    try:
        # framebuffer pixels per window unit (pyglet's get_pixel_ratio() is the dpi's scale on X11)
        ratio = float(wnd.buffer_size[0]) / max(1.0, float(wnd.size[0]))
        dpi = int(getattr(inner, "dpi", 96) or 96)
    except Exception:  # noqa: BLE001 - a platform without either: unscaled
        return 1.0, "the platform reports no scale"
    if ratio > 1.01:
        return 1.0, f"the platform scales the window ({ratio:g} pixels a point)"
    name = "Xft.dpi" if os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY") else "display"
    return min(MAX_SCALE, max(1.0, dpi / 96.0)), f"{name} {dpi}"


def has_display() -> bool:
    """Whether a window can open here (Linux: an X or Wayland display named)."""
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def fit_window(wnd, settings, scale: float) -> None:
    """A first run's window (no size saved yet) at the interface scale, within its screen."""
    inner = getattr(wnd, "_window", None)
    if inner is None or scale <= 1.0 or "window_size" in getattr(settings, "saved", {"window_size"}):
        return
    try:
        screen = inner.screen
        w, h = (int(v * scale) for v in settings.window_size)
        wnd.size = (min(w, int(0.9 * screen.width)), min(h, int(0.9 * screen.height)))
    except Exception:  # noqa: BLE001 - a window that cannot be resized keeps its size
        pass


def px(v: float) -> float:
    """``v`` pixels at 100 % in pixels at the interface scale in use."""
    from imgui_bundle import imgui

    return v * imgui.get_style().font_scale_dpi


class UiScale:
    """The scale in use and how it was chosen; ``update`` applies a new one to ImGui's style,
    ImPlot's and ImGuizmo's (from their defaults: scaling twice does not compound)."""

    def __init__(self, settings, override: str | None = None) -> None:
        self.settings = settings
        self.scale = 0.0                 # none applied yet
        self.source = ""
        self.error = ""
        self.override: float | None = None
        self._where = where = "--ui-scale" if override is not None else ENV   # whence the override
        text = override if override is not None else os.environ.get(ENV)
        if text not in (None, ""):
            try:
                self.override = parse_scale(text, where)
            except ValueError as e:
                self.error = str(e)
        self._plot_base: dict | None = None
        self._gizmo_base: dict | None = None
        self._scaled: tuple[str, ...] | None = None

    @staticmethod
    def add_fonts(imgui) -> None:
        """The vector default font (before the first frame): sharp at every size."""
        imgui.get_io().fonts.add_font_default_vector()

    def chosen(self, wnd) -> tuple[float, str]:
        """What the scale should be now, and why."""
        if self.override is not None:
            return self.override, self._where
        setting = getattr(self.settings, "ui_scale", "auto")
        if setting != "auto":
            try:
                return parse_scale(setting, "settings ui_scale"), "View > Interface size"
            except ValueError:
                pass
        s, why = platform_scale(wnd)
        return s, f"auto: {why}"

    def update(self, wnd) -> bool:
        """Apply the scale chosen now if it differs from the one in use; True if it changed."""
        scale, source = self.chosen(wnd)
        self.source = source
        if abs(scale - self.scale) < 1e-6:
            return False
        self.apply(scale)
        return True

    def apply(self, scale: float) -> None:
        from imgui_bundle import imgui, imguizmo, implot

        style = imgui.get_style()
        fresh = imgui.Style()
        fresh.scale_all_sizes(scale)
        for name in self._scaled_fields(imgui):
            setattr(style, name, getattr(fresh, name))
        style.font_scale_dpi = scale
        if implot.get_current_context() is None:
            implot.create_context()
        self._plot_base = _scale_fields(implot.get_style(), _PLOT_SIZES, self._plot_base, scale)
        self._gizmo_base = _scale_fields(imguizmo.im_guizmo.get_style(), _GIZMO_SIZES, self._gizmo_base, scale)
        self.scale = scale

    def _scaled_fields(self, imgui) -> tuple[str, ...]:
        """The style's fields ScaleAllSizes changes (read from ImGui itself, once)."""
        if self._scaled is None:
            a, b = imgui.Style(), imgui.Style()
            b.scale_all_sizes(2.0)
            names = []
            for name in dir(a):
                if name.startswith("_"):
                    continue
                va, vb = getattr(a, name), getattr(b, name)
                if callable(va):
                    continue
                if hasattr(va, "x") and hasattr(va, "y"):
                    if (va.x, va.y) != (vb.x, vb.y):
                        names.append(name)
                elif isinstance(va, float) and va != vb:
                    names.append(name)
            self._scaled = tuple(names)
        return self._scaled


def _scale_fields(style, names, base: dict | None, scale: float) -> dict:
    """Set ``style``'s fields ``names`` to their first-seen values x ``scale``; returns those."""
    from imgui_bundle import imgui

    if base is None:
        base = {}
        for n in names:
            v = getattr(style, n, None)
            if v is not None:
                base[n] = (v.x, v.y) if hasattr(v, "x") else float(v)
    for n, v in base.items():
        if isinstance(v, tuple):
            setattr(style, n, imgui.ImVec2(v[0] * scale, v[1] * scale))
        else:
            setattr(style, n, v * scale)
    return base
