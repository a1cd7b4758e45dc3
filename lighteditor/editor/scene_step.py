"""The scene's work in one editor frame (``scene_step``), held to View > Navigation's frame
budget for every interaction.

- **A change** (a gizmo drag, a slider, a colour pick, a placement tool, navigation, a
  click) is drawn at once: relit (only the edited light) where relighting fits the budget
  (or costs less than the reduced frame would), else whole at full resolution where a full
  frame fits, else at the reduced resolution that fits (gpu/resolution.py), without the
  shadows where that keeps the resolution above READABLE (``_reduced``).
- **At rest** (no button held, no wheel, AT_REST s without input) the exact image follows:
  a frame that fits is drawn whole; one that does not is drawn in bands of rows, one per
  editor frame, each within the budget (editor/rest_bands.py), so input is answered within
  one budget and a change drops at most one band. Then the anti-aliasing samples, the same
  way, then the selected light's first relight and the lights' footprints.
- **Inside a gesture** (press to release, or a wheel's) nothing at rest starts: its pauses
  draw no full frame that the next move would throw away.

The budget is the whole frame's: the scene gets what the rest of the frame (gizmos,
interface, swap; their median over the last second) leaves of ``TARGET`` of it, at least
``MIN_SHARE`` of it.
Returns what it drew (editor/frame_clock.py)."""

from __future__ import annotations

import time
from collections import deque

import numpy as np

from ..gpu.resolution import scaled_size
from .input import WHEEL_PAUSE

__all__ = ["AT_REST", "MIN_SHARE", "in_gesture", "scene_budget", "scene_step"]

AT_REST = 0.15      # seconds without input: the view refines (full resolution, then anti-aliasing)
MIN_SHARE = 0.2     # of the frame budget, the scene's at least (when the rest of the frame overruns it)
TARGET = 0.9        # of the frame budget, what frames aim at (their spread stays under the budget)
READABLE = 0.5      # a moving frame's scale below which dropping the shadows is tried first


def in_gesture(editor) -> bool:
    """A gesture under way: a mouse button held (a gizmo, slider, colour pick, tool, orbit,
    pan) or a wheel's events still coming."""
    imgui = editor.imgui
    held = editor._drag_mode is not None or any(imgui.is_mouse_down(b) for b in range(3))
    return held or time.monotonic() - editor._last_wheel < WHEEL_PAUSE


def scene_budget(editor) -> float:
    """The ms the scene may take this frame: the frame budget less what the rest of the
    frame took lately (at least MIN_SHARE of the budget)."""
    budget = editor.state.settings.frame_budget_ms
    rest = editor.frame_clock.rest_ms()
    return max(MIN_SHARE * budget, TARGET * budget - rest)


def _fits(editor, size, budget: float) -> bool:
    """Whether a full frame of ``size`` is expected within ``budget`` (unmeasured: yes)."""
    s = editor.scaler
    return not editor.state.settings.adaptive or s.ms_per_pixel is None or s.predict(size) <= budget


class RelitCost:
    """What the last frames through the relighter took (relit, or drawn whole where it chose
    to: gpu/chooser.py); the resolution scaler does not see them."""

    def __init__(self) -> None:
        self.ms: deque[float] = deque(maxlen=5)
        self.gesture = False          # measured anew in each gesture (a slider and a move of one light differ)

    def during(self, gesture: bool) -> None:
        if gesture and not self.gesture:
            self.ms.clear()
        self.gesture = gesture

    def fits(self, budget: float, reduced_ms: float | None = None) -> bool:
        """Whether relighting fits ``budget``, or costs no more than the reduced frame that
        would be drawn instead (``reduced_ms``, predicted)."""
        if not self.ms:
            return True
        ms = float(np.median(self.ms))
        return ms <= budget or (reduced_ms is not None and ms <= reduced_ms)


def scene_step(editor, preset, key, viewport_size) -> str:
    w, h = viewport_size
    idle = time.monotonic() - editor._last_input
    budget = scene_budget(editor)
    editor.scaler.budget_ms = budget
    gesture = in_gesture(editor)
    editor.relit.during(gesture)
    if editor._drawn != key:
        editor.rest.changed()
        return _draw_change(editor, preset, key, (w, h), budget)
    if gesture or idle <= AT_REST:
        return "ui"
    s = editor.state.settings
    editor.renderer.shadows = s.shadows          # (a moving frame may have dropped them)
    if editor.scale < 1.0:                       # at rest after a reduced frame: the exact one
        if _fits(editor, (w, h), budget) or editor.renderer.heatmap:
            editor._drawn = None
            return _draw_change(editor, preset, key, (w, h), budget, exact=True)
        if editor.rest.exact(editor, preset, (w, h), budget):
            editor.scale = editor.frame_clock.scale = 1.0
            editor.aa.restart()
        return "refine"
    if editor.aa.pending(s.samples):
        if _fits(editor, (w, h), budget) or editor.renderer.heatmap:
            editor.aa.step(editor.renderer, preset, (w, h), s.samples)
        else:
            editor.rest.sample(editor, preset, (w, h), budget)
        return "refine"
    if editor.aa.prime_due(editor.state, key, idle):
        if not _fits(editor, (w, h), budget):     # priming is a full frame: not over the budget
            editor.aa.primed = (key, editor.state.selected)
            return "ui"
        editor.aa.prime(editor.renderer, editor.state, preset, key, (w, h))   # its first drag: a relight
        return "prime"
    if editor.footprints.due(editor, idle):
        editor.footprints.step(editor, budget)   # each light's footprint, at rest (editor/footprint_view.py)
        return "footprints"
    return "ui"


def _reduced(editor, size, casts: bool, budget: float) -> tuple[float, bool]:
    """The scale of a moving frame over the budget, and whether it drops the shadows: only
    where with them it would fall below READABLE and without them it gains a third (thin
    parts stay visible: a chair's legs vanish at a tenth of the resolution). The first such
    frame without shadows measures what they cost."""
    scale = editor.scaler.choose(size)
    if not casts or scale >= READABLE:
        return scale, False
    bare = editor.scaler_bare
    bare.budget_ms = budget
    if bare.ms_per_pixel is None:
        return scale, True
    other = bare.choose(size)
    return (other, True) if other > 1.3 * scale else (scale, False)


def _draw_change(editor, preset, key, size, budget: float, exact: bool = False) -> str:
    """The view after a change: relit, whole, or at the scale that fits (``exact``: whole)."""
    r, s = editor.renderer, editor.state.settings
    t0 = time.perf_counter()
    r.budget = s.budget
    r.heatmap = s.complexity in ("shaded", "visible")
    r.shadows = s.shadows
    changed = editor.state.take_changed()
    if changed is None or changed:
        r.mark_dirty()                         # edited in place (a camera move re-packs by itself)
    fits = _fits(editor, size, budget)
    reduced = None if fits else editor.scaler.predict(size, editor.scaler.choose(size))
    relight = bool(changed) and r._relighter_for(preset) is not None and editor.relit.fits(budget, reduced)
    editor.scale, editor.dropped = 1.0, ""
    if s.adaptive and not exact and not relight and not fits:
        casts = r.shadows and any(x.enabled and getattr(x, "cast_shadows", False) for x in preset.lights)
        editor.scale, bare = _reduced(editor, size, casts, budget)
        if bare:
            r.shadows, editor.dropped = False, "shadows"
    drawn = scaled_size(size, editor.scale) if editor.scale < 1.0 else size
    r.navigating = editor.scale < 1.0
    relights, unchanged, compiles = r.stats.relights, r.stats.unchanged, r.stats.compiles
    try:
        r.draw_edit(preset, drawn, changed)    # relights what changed
        editor.ctx.finish()
    except Exception as e:  # noqa: BLE001 - RenderError: too many lights
        editor.state.last_error = str(e)
    ms = 1000 * (time.perf_counter() - t0)
    if r.stats.compiles > compiles:
        pass                                   # (a program compiled: not what the next frame costs)
    elif relight:
        editor.relit.ms.append(ms)             # the relighter's route (relit, or drawn whole as it chose)
    elif r.stats.unchanged == unchanged and r.stats.relights == relights:
        # a full frame: what the next one costs (with its shadows, or without)
        (editor.scaler_bare if editor.dropped else editor.scaler).record(ms, drawn)
    editor.scene_draws += 1
    editor._drawn = key
    editor.aa.restart()
    editor.frame_clock.scale = editor.scale
    return "scene"
