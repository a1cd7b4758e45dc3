"""View > Light complexity (issue 33): the viewport in false colour, two ways.

- **Lights shaded per pixel**: how many lights the Phong pass evaluates at each pixel after
  culling, counted by the renderer's own program (gpu/complexity.py): what the GPU pays,
  as Unreal's Light Complexity view shows it.
- **Lights visible per pixel**: how many lights visibly change each pixel (removing one alone
  moves it by half an 8-bit step or more): the footprints of the last audit at rest
  (editor/footprint_view.py) summed.

The gap between the two is what culling could still skip. Both use ImPlot's Hot colormap
on one scale, 0 (black) to the most lights shaded at any pixel in view (white), so that
switching between them shows the gap; the legend is ImPlot's scale of it.
While either mode is on, the viewport's renderer draws counts instead of light (its
heat-map programs: no relighting, no anti-aliasing passes)."""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui

from .ui_scale import px

__all__ = ["MODES", "ComplexityView", "complexity_menu", "draw_legend", "show_viewport", "shows_heatmap"]

MODES = {"off": "Off", "shaded": "Lights shaded per pixel (after culling)",
         "visible": "Lights that visibly change each pixel"}


def _implot():
    from imgui_bundle import implot

    if implot.get_current_context() is None:
        implot.create_context()
    return implot


def colormap_keys() -> np.ndarray:
    """ImPlot's Hot colormap's keys, (N, 4) in 0..1: the overlay's colours and the legend's."""
    implot = _implot()
    cmap = implot.Colormap_.hot
    out = []
    for i in range(implot.get_colormap_size(cmap)):
        c = implot.get_colormap_color(i, cmap)
        out.append((c.x, c.y, c.z, c.w))
    return np.asarray(out, dtype=np.float32)


class ComplexityView:
    """The overlay's GL pass (made on first use) and what the legend says."""

    def __init__(self) -> None:
        self._overlay = None
        self._shaded_key = None
        self.shaded: tuple[float, float] | None = None      # (mean, max) lights shaded per pixel
        self._visible_of = None
        self._visible_tex = None
        self.visible: tuple[float, float] | None = None     # (mean, max) lights visible per pixel
        self.showing = "off"                                # what the viewport shows now

    def overlay(self, ctx):
        if self._overlay is None:
            from ..gpu.complexity import ComplexityOverlay

            self._overlay = ComplexityOverlay(ctx)
        return self._overlay

    def _shaded_stats(self, editor) -> None:
        tex = editor.renderer.radiance_texture
        key = (editor._drawn, tex.glo)
        if key != self._shaded_key:
            from ..gpu.complexity import count_range

            self.shaded, self._shaded_key = count_range(tex), key

    def draw(self, editor, screen, rect, mode: str) -> None:
        ctx, r = editor.ctx, editor.renderer
        ov = self.overlay(ctx)
        self._shaded_stats(editor)
        audit = editor.footprints.audit
        if mode == "visible" and audit is not None and editor.footprints.lights == len(editor.state.preset.lights):
            if self._visible_of is not audit:
                self.visible = (audit.visible_mean, float(audit.visible_max))
                self._visible_tex = ov.counts_texture(audit.visible_per_pixel.astype(np.float32))
                self._visible_of = audit
            tex, self.showing = self._visible_tex, "visible"
        else:
            tex, self.showing = r.radiance_texture, "shaded"
        ov.draw(screen, tex, rect, self.top(), colormap_keys())

    def top(self) -> float:
        """The count drawn white, in both modes alike (so that switching shows the gap): the
        most lights shaded at any pixel in view."""
        return max(1.0, self.shaded[1], self.visible[1] if self.visible else 0.0)


def shows_heatmap(editor) -> bool:
    """Whether the viewport shows View > Light complexity's counts, not the image."""
    return editor.state.settings.complexity in ("shaded", "visible") and editor.renderer.heatmap


def show_viewport(editor, screen, preset, rect) -> None:
    """The viewport's image: the renderer's (encoded, exposed) or, with View > Light
    complexity on, the counts in false colour."""
    r = editor.renderer
    if r.radiance_texture is None:
        return
    if shows_heatmap(editor):
        editor.complexity.draw(editor, screen, rect, editor.state.settings.complexity)
        return
    editor.complexity.showing = "off"
    r.clipping = editor.state.settings.clipping
    r.encode_to(screen, preset.encoding, rect, preset.exposure_ev)


def complexity_menu(editor) -> None:
    """View > Light complexity: off, or one of the two modes."""
    s = editor.state.settings
    if not imgui.begin_menu("Light complexity"):
        return
    for mode, label in MODES.items():
        if imgui.menu_item(label, "", s.complexity == mode)[0] and s.complexity != mode:
            s.complexity = mode
            editor.state.changed_view()
    imgui.separator()
    clicked, on = imgui.menu_item("Measure light footprints at rest", "", s.footprints)
    if imgui.is_item_hovered():
        imgui.set_tooltip("each light's visible footprint in the light list, measured when the view is at rest\n"
                          "(lighteditor audit: each light drawn alone where its bounds do not rule it out)")
    if clicked:
        s.footprints = on
    imgui.end_menu()


def draw_legend(editor) -> None:
    """The legend at the viewport's bottom left: the scale, and the two means per pixel."""
    view = editor.complexity
    if view.showing == "off" or view.shaded is None:
        return
    implot = _implot()
    x, y, _, h = editor.viewport()
    g = px(8.0)
    imgui.set_next_window_pos(imgui.ImVec2(x + g, y + h - g), imgui.Cond_.always, imgui.ImVec2(0.0, 1.0))
    flags = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_collapse
             | imgui.WindowFlags_.no_saved_settings)
    imgui.begin("Light complexity", None, flags)
    editor.layout.record(imgui, "Light complexity")
    imgui.text(MODES[view.showing].split(" (")[0])
    implot.colormap_scale("##complexity", 0.0, view.top(), imgui.ImVec2(px(90), px(160)), "%g", 0,
                          implot.Colormap_.hot)
    imgui.same_line()
    imgui.begin_group()
    n = len(editor.state.preset.lights)
    imgui.text(f"shaded: {view.shaded[0]:.2f} per pixel")
    imgui.text_disabled(f"  (most {view.shaded[1]:.0f} of {n} lights)")
    mon = editor.footprints
    if mon.current(editor.state) and mon.audit is not None:
        a = mon.audit
        imgui.text(f"visible: {a.visible_mean:.2f} per pixel")
        imgui.text_disabled(f"  (most {a.visible_max})")
        imgui.text(f"culling could still skip {max(0.0, view.shaded[0] - a.visible_mean):.2f}")
    elif mon.progress:
        imgui.text_disabled(f"visible: measuring {mon.progress[0]}/{mon.progress[1]}")
    elif mon.error:
        imgui.text_disabled(mon.error)
    else:
        imgui.text_disabled("visible: measured at rest")
    imgui.end_group()
    imgui.end()
