"""Which lights matter, in the editor (issue 33): each light's visible footprint for the
current view, measured at rest a step at a time (lighteditor/footprints: the exact audit),
shown in the light list (a figure per light; lights with no visible effect greyed, their
tooltip saying why), and Edit > Select lights with no visible effect (Delete then removes
them in one undo step).

The audit draws with a renderer of its own on the editor's context (the viewport's
renderer keeps its relighting state), at the viewport's size or, above
:data:`MAX_PIXELS`, at the largest size of the same shape under it; the figure is the share
of the view's pixels. It starts once the view is at rest and anti-aliased, runs for at most
:data:`STEP_S` per frame (one light drawn alone per step), and starts over after any edit.
"""

from __future__ import annotations

import math
import time

from imgui_bundle import imgui

from ..footprints.results import Audit, LightFootprint
from .ui_scale import px

__all__ = ["MAX_PIXELS", "STEP_S", "FootprintMonitor", "row_begin", "row_end", "select_silent"]

MAX_PIXELS = 640 * 400      # the audit's image at most (the view's shape)
STEP_S = 0.04               # seconds of audit per frame at most (past one light's image)
REST_S = 0.3                # seconds without input before it starts


def audit_size(size: tuple[int, int]) -> tuple[int, int]:
    w, h = size
    k = min(1.0, math.sqrt(MAX_PIXELS / max(1, w * h)))
    return max(1, round(w * k)), max(1, round(h * k))


class FootprintMonitor:
    """The editor's running audit: ``audit`` the last one finished (for ``version`` of the
    state), ``progress`` (lights done, lights) of the one under way."""

    def __init__(self) -> None:
        self.audit: Audit | None = None
        self.version: int | None = None
        self.lights = 0                 # how many lights the preset had when it was audited
        self.progress: tuple[int, int] | None = None
        self.error = ""
        self.seconds = 0.0              # the last audit's time, its steps summed
        self._done_key = None
        self._job = None
        self._job_key = None
        self._renderer = None
        self._lights = 0                # how many lights the preset under audit has
        self._spent = 0.0
        self._settle = 0                # frames still to draw after an audit finished

    # ---- what the panel reads ------------------------------------------------------
    def current(self, state) -> bool:
        """The last audit is of the preset as it is now."""
        return self.audit is not None and self.version == state.version

    def of(self, state, i: int) -> LightFootprint | None:
        """Light ``i``'s footprint from the last audit (kept through later edits while the
        light list keeps its length: a drag shows the figures from before it)."""
        if self.audit is None or self.lights != len(state.preset.lights) or not 0 <= i < len(self.audit.lights):
            return None
        return self.audit.lights[i]

    # ---- the work at rest -------------------------------------------------------------
    def _key(self, editor):
        s = editor.state.settings
        return (editor.state.version, audit_size(editor.gl_viewport()[2:]), s.shadows)

    def due(self, editor, idle: float) -> bool:
        s = editor.state.settings
        on = s.footprints or s.complexity == "visible"
        return self._settle > 0 or (on and idle > REST_S and self._key(editor) != self._done_key)

    def step(self, editor, budget_ms: float | None = None) -> None:
        """Run the audit for up to ``budget_ms`` (default STEP_S; its images drawn in bands
        of about that: gpu/bands.py), starting it for the view as it is now."""
        key = self._key(editor)
        if self._settle > 0:
            self._settle -= 1            # a frame more after it finished: windows sized to what it says
            return
        if self._job is None or self._job_key != key:
            self.stop()
            from ..footprints.footprint import audit_steps

            state = editor.state
            preset = state.preset.copy()
            preset.camera = editor.view_preset().camera      # looking through a light: its view
            if self._renderer is None:
                self._renderer = type(editor.renderer)(editor.ctx)
                self._renderer.scenes = editor.renderer.scenes     # one copy of a model's buffers
            self._renderer.shadows = state.settings.shadows
            self._job, self._job_key, self._spent = audit_steps(self._renderer, preset, key[1], budget_ms), key, 0.0
            self._lights = len(preset.lights)
            self.progress = (0, self._lights)
        t0 = time.perf_counter()
        try:
            limit = STEP_S if budget_ms is None else budget_ms / 1000.0
            while time.perf_counter() - t0 < limit:
                self.progress = next(self._job)
        except StopIteration as done:
            self.audit, self.version, self.lights = done.value, key[0], self._lights
            self._done_key, self._job, self.progress, self.error = key, None, None, ""
            self._settle = 2
        except Exception as e:  # noqa: BLE001 - a RenderError: said, not retried for this view
            self.error, self._done_key, self._job, self.progress = f"audit: {e}", key, None, None
        self._spent += time.perf_counter() - t0
        if self._job is None and not self.error:
            self.seconds = self._spent

    def stop(self) -> None:
        if self._job is not None:
            self._job.close()            # (puts the renderer's strategy back)
        self._job = None


def _why(fp: LightFootprint) -> str:
    if fp.visible:
        return ""
    return fp.reason or "below half a step"


def row_begin(state, i: int) -> bool:
    """Before light ``i``'s row in the list: greys it when it has no visible effect; True then."""
    fp = state.footprints.of(state, i) if state.footprints is not None else None
    quiet = fp is not None and not fp.visible
    if quiet:
        imgui.push_style_color(imgui.Col_.text, imgui.get_style_color_vec4(imgui.Col_.text_disabled))
    return quiet


def row_end(state, i: int, quiet: bool) -> None:
    """After light ``i``'s row: its footprint figure (the share of the view it visibly
    changes), and on hover what it changes or why it changes nothing."""
    mon = state.footprints
    fp = mon.of(state, i) if mon is not None else None
    hovered = imgui.is_item_hovered()
    if quiet:
        imgui.pop_style_color()
    if fp is None:
        return
    w, h = mon.audit.size
    share = fp.pixels / max(1, w * h)
    figure = "none" if not fp.visible else ("<1%" if share < 0.01 else f"{share:.0%}")
    imgui.same_line(imgui.get_window_width() - px(46))
    (imgui.text_disabled if quiet or not mon.current(state) else imgui.text)(figure)
    hovered = hovered or imgui.is_item_hovered()
    if hovered:
        stale = "" if mon.current(state) else "\n(as of the last rest: measuring again)"
        if fp.visible:
            imgui.set_tooltip(f"visibly changes {fp.pixels} of {w}x{h} pixels ({share:.1%} of the view),\n"
                              f"by up to {fp.max_steps:.1f} steps of 8 bits{stale}")
        else:
            imgui.set_tooltip(f"no visible effect in this view: {_why(fp)}{stale}")


def row_width() -> float:
    """The width of a row's label, leaving room for its figure."""
    return max(px(40), imgui.get_content_region_avail().x - px(50))


def select_silent(state) -> None:
    """Edit > Select lights with no visible effect: mark them (Delete removes them all, one undo step)."""
    mon = state.footprints
    if mon is None or not mon.current(state):
        return
    silent = {x.index for x in mon.audit.silent}
    state.marked = silent
    if not silent:
        state.message = "every light visibly changes this view"
        return
    state.selected = min(silent)
    state.message = (f"{len(silent)} light{'s' if len(silent) > 1 else ''} with no visible effect selected: "
                     "Delete removes them (one undo step)")


def select_label(state) -> tuple[str, bool]:
    """Edit menu's item: its label and whether it can be chosen now."""
    mon = state.footprints
    if mon is None or not (state.settings.footprints or mon.current(state)):
        return "Select lights with no visible effect (View > Light complexity: measure)", False
    if mon.current(state):
        return f"Select lights with no visible effect ({len(mon.audit.silent)})", True
    done = f" (measuring: {mon.progress[0]}/{mon.progress[1]})" if mon.progress else " (measured at rest)"
    return "Select lights with no visible effect" + done, False
