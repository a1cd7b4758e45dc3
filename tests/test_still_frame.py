"""A frame that would draw what the screen shows already draws nothing and swaps nothing
(issue 43 item 3, editor/still_frame.py): the interface is built, and where its draw data,
the viewport's kept image and the gizmos are the last frame's, the frame is ``still``; any
change draws the screen whole again, pixel for pixel the frame drawn without the shortcut."""

from __future__ import annotations

import numpy as np
import pytest

from tests.test_editor import ROOT, frames, screen, settle


@pytest.fixture
def held(ed, monkeypatch):
    """The Status's frame plot held still (it refreshes four times a second); the gizmos shown."""
    from lighteditor.editor.settings import Settings

    monkeypatch.setattr(ed.frame_clock, "shown", lambda *a, **k: np.array([20.0, 21.0, 19.0]))
    monkeypatch.setattr(ed.state.settings, "gizmos", dict(Settings().gizmos))
    return ed


def _at(app, fx, fy=0.5):
    vx, vy, w, h = app.viewport()
    app.on_mouse_move(vx + w * fx, vy + h * fy, 1, 0)
    app._last_input = -1e9


def _drawn_whole(app):
    """The same frame with every shortcut off: all of it drawn."""
    app.ui.on = app.still.on = False
    try:
        frames(app)
        return screen(app).copy()
    finally:
        app.ui.on = app.still.on = True


@pytest.mark.parametrize("preset", ["three_lights.json", "hundred_short.json"])
def test_a_frame_that_is_the_last_one_again_draws_nothing(held, preset):
    ed = held
    assert ed.state.open(ROOT / "presets" / preset)
    settle(ed)
    _at(ed, 0.31)
    frames(ed, 2)
    shown, still = screen(ed).copy(), ed.still.still
    for _ in range(3):
        _at(ed, 0.31)                                   # the mouse still, or back where it was
        frames(ed)
        assert ed.frame_clock.kind == "still" and not ed.presented
    assert ed.still.still == still + 3
    assert np.array_equal(screen(ed), shown)            # (the screen keeps the frame drawn)
    assert np.array_equal(_drawn_whole(ed), shown)      # ... which is the frame drawn whole
    assert shown.std() > 10


def test_any_change_draws_again(held):
    ed = held
    settle(ed)
    _at(ed, 0.3)
    frames(ed, 3)
    assert ed.frame_clock.kind == "still"
    before = screen(ed).copy()
    ed.state.selected = 1                               # a selection: the gizmos and the panel change
    ed.state.changed_view()
    frames(ed)
    assert ed.presented and ed.frame_clock.kind != "still"
    assert not np.array_equal(before, screen(ed))
    settle(ed)                                          # (the view refines meanwhile)
    _at(ed, 0.3)
    frames(ed, 3)
    assert ed.frame_clock.kind == "still"
    after = screen(ed).copy()
    assert np.array_equal(after, _drawn_whole(ed))
    ed.state.edit("dimmer", key="light1.intensity").lights[1].intensity *= 0.5   # the image changes
    frames(ed)
    assert ed.presented
    assert not np.array_equal(screen(ed), after)
    settle(ed)
    _at(ed, 0.3)
    frames(ed, 2)
    assert np.array_equal(screen(ed), _drawn_whole(ed))


def test_a_screenshot_taken_by_the_interface_leaves_the_viewport_alone(held, monkeypatch, tmp_path):
    """The interface draws a screenshot through the renderer (another size) while a frame's
    viewport waits to be composed: the viewport shows the scene, not the screenshot."""
    import lighteditor.editor.app as app_mod

    ed = held
    ed.state.settings.screenshot_dir = str(tmp_path)
    settle(ed)
    _at(ed, 0.3)
    frames(ed, 3)
    before = screen(ed).copy()
    monkeypatch.setattr(ed, "screenshot_size", [64, 40])     # (the app is shared: put back after)
    real = app_mod.draw_ui

    def with_a_screenshot(editor):
        assert editor.screenshot() is not None      # (its message is in this frame's Status)
        real(editor)
    monkeypatch.setattr(app_mod, "draw_ui", with_a_screenshot)
    waited = ed.still.waited
    frames(ed)
    assert ed.still.waited == waited + 1 and ed.presented     # (composed after the interface: the message)
    monkeypatch.setattr(app_mod, "draw_ui", real)
    vx, vw = ed.gl_viewport()[0], ed.gl_viewport()[2]
    assert np.array_equal(screen(ed)[:, vx:vx + vw][40:-40], before[:, vx:vx + vw][40:-40])
    settle(ed)
    frames(ed, 2)
    assert np.array_equal(screen(ed), _drawn_whole(ed))


def test_the_frame_log_says_still_and_the_budget_leaves_it_out(tmp_path):
    from lighteditor.editor.frame_clock import FrameClock

    clock = FrameClock(tmp_path / "f.jsonl")
    for kind, ms in (("scene", 0.0), ("still", 0.0), ("still", 0.0)):
        clock.begin()
        clock.kind = kind
        clock.mark("ui")
        clock.end(swapped=kind != "still")
    clock.close()
    rows = [line for line in (tmp_path / "f.jsonl").read_text().splitlines() if line]
    assert [r.count('"still"') for r in rows] == [0, 1, 1]
    assert all('"swap"' not in r for r in rows[1:])
