"""View > Timings: where the last frames' time went, pass by pass (gpu/timing.py), as a
stacked ImPlot bar a frame and a line of medians.

Opening the window turns the renderer's pass clock on (a ``ctx.finish()`` after each pass:
the frames it measures are a little slower than unmeasured ones, as any profiler's);
closing it turns the clock off, and frames pay nothing for it. The editor opens a clock
frame at the start of each frame and closes it after the UI is drawn (``ui``), so the
split adds up to the frame: what lies between passes (events, waiting) is ``other``."""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui

from ..gpu.timing import PASSES

__all__ = ["draw_timings", "set_timings"]

SHOWN = 60          # frames in the chart


def set_timings(editor, on: bool) -> None:
    editor.show_timings = on
    editor.renderer.clock.on = on
    if not on:
        editor.renderer.clock.frames.clear()


def draw_timings(editor) -> None:
    """The Timings window (while ``editor.show_timings``)."""
    from imgui_bundle import implot

    if implot.get_current_context() is None:
        implot.create_context()
    _, H = editor.wnd.size
    editor.layout.timings_pos(imgui, editor.viewport(), H)     # the viewport's bottom right (editor/layout.py)
    opened, keep = imgui.begin("Timings", True, imgui.WindowFlags_.no_move)
    editor.layout.record(imgui, "Timings")
    if not keep:
        set_timings(editor, False)
    if opened:
        frames = list(editor.renderer.clock.frames)[-SHOWN:]
        names = [p for p in PASSES if any(p in f for f in frames)]
        if not frames:
            imgui.text_disabled("no frame measured yet")
        else:
            values = np.array([[1000.0 * f.get(p, 0.0) for f in frames] for p in names], dtype=np.float64)
            med = editor.renderer.clock.medians()
            whole = editor.frame_clock.recent(1.0)     # the whole frame, swap included (editor/frame_clock.py)
            imgui.text_wrapped(f"medians: whole frame {np.median(whole):.1f} ms (last second); passes "
                               f"{med.get('total', 0.0):.1f} ms (of {len(editor.renderer.clock.frames)}): "
                               + ", ".join(f"{p} {med[p]:.1f}" for p in names if med.get(p, 0.0) >= 0.05))
            if implot.begin_plot("passes##timings", imgui.ImVec2(-1, -1)):
                implot.setup_axes("frame", "ms")
                implot.setup_axes_limits(-1.0, float(len(frames)), 0.0, float(max(values.sum(axis=0).max(), 1.0)) * 1.1,
                                         imgui.Cond_.always)
                implot.plot_bar_groups(names, np.ascontiguousarray(values.ravel()), 0.9, 0.0,
                                       implot.Spec(flags=implot.BarGroupsFlags_.stacked))
                implot.end_plot()
    imgui.end()
