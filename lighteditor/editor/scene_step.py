"""The scene's work in one editor frame (``scene_step``): the view redrawn after a change
(at a reduced resolution while a full-frame change moves, within View > Navigation's budget,
exact at rest), else one slice of the work at rest: an anti-aliasing sample, the selected
light's first relight, a light's footprint. Returns what it drew (editor/frame_clock.py)."""

from __future__ import annotations

import time

from ..gpu.resolution import scaled_size

__all__ = ["AT_REST", "scene_step"]

AT_REST = 0.15      # seconds without input: the view refines (full resolution, then anti-aliasing)


def scene_step(editor, preset, key, viewport_size) -> str:
    w, h = viewport_size
    idle = time.monotonic() - editor._last_input
    if editor._drawn == key and editor.scale < 1.0 and idle > AT_REST:
        editor._drawn = None                   # at rest after moving: full resolution, exact
    if editor._drawn != key:
        t0 = time.perf_counter()
        editor.renderer.budget = editor.state.settings.budget
        editor.renderer.heatmap = editor.state.settings.complexity in ("shaded", "visible")
        editor.renderer.shadows = editor.state.settings.shadows
        changed = editor.state.take_changed()
        if changed is None or changed:
            editor.renderer.mark_dirty()       # edited in place (a camera move re-packs by itself)
        s = editor.state.settings
        editor.scaler.budget_ms = s.frame_budget_ms
        editor.scale = editor.scaler.choose((w, h)) if s.adaptive and editor._moving(changed, idle) else 1.0
        size = scaled_size((w, h), editor.scale) if editor.scale < 1.0 else (w, h)
        editor.renderer.navigating = editor.scale < 1.0
        relit = editor.renderer.stats.relights + editor.renderer.stats.unchanged
        try:
            editor.renderer.draw_edit(preset, size, changed)   # relights what changed
            editor.ctx.finish()
        except Exception as e:  # noqa: BLE001 - RenderError: too many lights
            editor.state.last_error = str(e)
        ms = 1000 * (time.perf_counter() - t0)
        if editor.renderer.stats.relights + editor.renderer.stats.unchanged == relit:
            editor.scaler.record(ms, size)      # a full frame: what the next moving one costs
        editor.scene_draws += 1
        editor._drawn = key
        editor.aa.restart()
        editor.frame_clock.scale = editor.scale
        return "scene"
    if editor.aa.pending(editor.state.settings.samples) and idle > AT_REST:
        editor.aa.step(editor.renderer, preset, (w, h), editor.state.settings.samples)
        return "refine"
    if editor.aa.prime_due(editor.state, key, idle):
        editor.aa.prime(editor.renderer, editor.state, preset, key, (w, h))   # its first drag: a relight
        return "prime"
    if editor.footprints.due(editor, idle):
        editor.footprints.step(editor)           # each light's footprint, at rest (editor/footprint_view.py)
        return "footprints"
    return "ui"
