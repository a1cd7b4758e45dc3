"""The interface beside the viewport kept while it is the same (issue 43 item 3,
editor/ui_layer.py): a frame whose panel, menu bar and Status are the last frame's copies them
in and draws only what lies over the viewport, pixel for pixel the frame drawn whole; a change
in the panel draws it again. The gizmos' lines over the same kept viewport likewise
(editor/viewport.py GizmoDrawer)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.test_editor import ROOT, frames, screen, settle


@pytest.fixture
def still(ed, monkeypatch):
    """The Status's frame plot held still (it refreshes four times a second); the gizmos shown."""
    from lighteditor.editor.settings import Settings

    monkeypatch.setattr(ed.frame_clock, "shown", lambda *a, **k: np.array([20.0, 21.0, 19.0]))
    monkeypatch.setattr(ed.state.settings, "gizmos", dict(Settings().gizmos))     # (another test's toggles)
    monkeypatch.setattr(ed.still, "on", False)         # every frame drawn (not left still: test_still_frame.py)
    return ed


def _hover(app, k):
    vx, vy, w, h = app.viewport()
    app.on_mouse_move(vx + w * (0.3 + 0.05 * k), vy + h * 0.5, 1, 0)
    app._last_input = -1e9


def _whole(app):
    """The same frame with everything drawn."""
    app.ui.on = False
    try:
        frames(app)
        return screen(app).copy()
    finally:
        app.ui.on = True


@pytest.mark.parametrize("preset", ["three_lights.json", "hundred_short.json"])
def test_a_frame_whose_interface_beside_the_viewport_is_unchanged_copies_it_in(still, preset):
    ed = still
    assert ed.state.open(ROOT / "presets" / preset)
    settle(ed)
    for k in range(3):
        _hover(ed, k)
        frames(ed)
    hits = ed.ui.hits
    _hover(ed, 3)
    frames(ed, 2)
    assert ed.ui.hits == hits + 2                      # the panel copied, not drawn
    kept = screen(ed).copy()
    assert np.array_equal(kept, _whole(ed))
    vx = ed.gl_viewport()[0]
    assert kept[:, :vx].std() > 10                     # (the panel is there: text, widgets)


def test_a_change_in_the_panel_draws_it_again(still):
    ed = still
    settle(ed)
    _hover(ed, 0)
    frames(ed, 3)
    before = screen(ed).copy()
    hits = ed.ui.hits
    ed.state.selected = 1
    ed.state.edit("dimmer", key="light1.intensity").lights[1].intensity *= 0.5
    frames(ed)
    assert ed.ui.hits == hits                          # the panel's slider moved: drawn
    after = screen(ed).copy()
    vx = ed.gl_viewport()[0]
    assert not np.array_equal(before[:, :vx], after[:, :vx])
    settle(ed)                                         # (the viewport refines meanwhile)
    _hover(ed, 1)
    frames(ed, 2)
    assert ed.ui.hits > hits
    assert np.array_equal(screen(ed), _whole(ed))



def test_a_change_in_one_window_beside_the_viewport_draws_only_around_it(still, monkeypatch):
    """The Status's frame plot refreshed (a child window, a draw list of its own): the rest of
    the interface is copied in and only the rectangle around the plot drawn anew, pixel for
    pixel the frame drawn whole."""
    ed = still
    settle(ed)
    _hover(ed, 0)
    frames(ed, 3)
    for k in range(3):
        frames(ed)                                     # (kept again after the frame drawn whole)
        monkeypatch.setattr(ed.frame_clock, "shown", lambda *a, k=k, **kw: np.array([20.0, 25.0 + 3 * k, 19.0]))
        damaged, hits = ed.ui.damaged, ed.ui.hits
        _hover(ed, 1 + k % 2)
        frames(ed)
        assert ed.ui.damaged == damaged + 1 and ed.ui.hits == hits
        shown = screen(ed).copy()
        assert np.array_equal(shown, _whole(ed))
    vx = ed.gl_viewport()[0]
    assert shown[:, :vx].std() > 10
