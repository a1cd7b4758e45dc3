"""The interface scale and the layout (issue 30), in the headless editor: how the scale is
chosen, what it scales (from ImGui's defaults, never compounding), and that no window covers
another at any window size or scale from 800x600 at 100 % to 3840x2160 at 200 %. The real
window at 96 and 192 dpi: tests/test_window.py."""

from __future__ import annotations

import itertools

import pytest
from test_editor import click, frames

from lighteditor.editor.settings import Settings
from lighteditor.editor.ui_scale import ENV, UiScale, parse_scale


def test_parse_scale_takes_numbers_and_percentages_and_names_the_source():
    assert parse_scale("1.5", "x") == 1.5
    assert parse_scale("200%", "x") == 2.0
    with pytest.raises(ValueError, match=r"^--ui-scale: 'big' is not a scale"):
        parse_scale("big", "--ui-scale")
    with pytest.raises(ValueError, match=r"^LIGHTEDITOR_UI_SCALE: '9' is outside 0.5 to 4"):
        parse_scale("9", ENV)
    with pytest.raises(ValueError, match="outside"):
        parse_scale("nan", "x")


def test_the_command_line_wins_over_the_environment_which_wins_over_the_setting(monkeypatch):
    s = Settings()
    s.ui_scale = 1.25
    monkeypatch.delenv(ENV, raising=False)
    assert UiScale(s).chosen(None) == (1.25, "View > Interface size")
    monkeypatch.setenv(ENV, "150%")
    assert UiScale(s).chosen(None) == (1.5, ENV)
    assert UiScale(s, override="2").chosen(None) == (2.0, "--ui-scale")
    monkeypatch.setenv(ENV, "huge")
    bad = UiScale(s)
    assert bad.error.startswith("LIGHTEDITOR_UI_SCALE: 'huge'") and bad.chosen(None)[0] == 1.25
    monkeypatch.delenv(ENV)
    s.ui_scale = "auto"
    assert UiScale(s).chosen(None) == (1.0, "auto: no display scale (headless)")


@pytest.fixture
def scaled(ed):
    """The editor at a scale and size set by the test; 100 % and its size again afterwards."""
    size = ed.wnd.size
    yield ed
    ed.ui_scale.override = None
    resize(ed, size)
    frames(ed, 3)


def at(ed, scale: float, size=None):
    ed.ui_scale.override = scale
    if size is not None:
        resize(ed, size)
    frames(ed, 4)


def resize(ed, size) -> None:
    ed.wnd.size = size
    # moderngl-window's headless window releases its framebuffer, the one bound, and makes a
    # new one without binding it: moderngl would bind the deleted one again when it next
    # makes a framebuffer (GL_INVALID_OPERATION). A real window's framebuffer is the default
    # one, never released.
    ed.wnd.fbo.use()
    assert ed.ctx.error in ("GL_NO_ERROR", "GL_INVALID_OPERATION")


def test_sizes_and_fonts_scale_from_the_defaults(scaled):
    from imgui_bundle import imgui, imguizmo, implot

    ed = scaled
    at(ed, 1.0)
    base = imgui.Style()
    menu1 = ed.menu_height
    line1 = ed.layout.line_height
    plot1 = implot.get_style().plot_padding.x
    gizmo1 = imguizmo.im_guizmo.get_style().translation_line_thickness
    at(ed, 2.0)
    at(ed, 1.5)                                        # from the defaults: 1.5, not 2 x 1.5
    st = imgui.get_style()
    assert st.font_scale_dpi == 1.5
    assert st.frame_padding.x == pytest.approx(base.frame_padding.x * 1.5, abs=0.5)
    assert st.scrollbar_size == pytest.approx(base.scrollbar_size * 1.5, abs=0.5)
    assert implot.get_style().plot_padding.x == pytest.approx(plot1 * 1.5)
    assert imguizmo.im_guizmo.get_style().translation_line_thickness == pytest.approx(gizmo1 * 1.5)
    at(ed, 2.0)
    assert abs(ed.menu_height - 2 * menu1) <= 2, (menu1, ed.menu_height)
    assert abs(ed.layout.line_height - 2 * line1) <= 2, (line1, ed.layout.line_height)
    # a click on a control at 200 % hits it
    n = len(ed.state.preset.lights)
    click(ed, "add.spot")
    assert len(ed.state.preset.lights) == n + 1
    ed.state.undo()


def _overlap(a, b) -> bool:
    return a[0] < b[2] - 0.5 and b[0] < a[2] - 0.5 and a[1] < b[3] - 0.5 and b[1] < a[3] - 0.5


@pytest.mark.parametrize("timings", [False, True])
def test_no_window_covers_another_at_any_size_or_scale(scaled, timings):
    from imgui_bundle import imgui

    from lighteditor.editor.timings import set_timings

    ed = scaled
    set_timings(ed, timings)
    try:
        for (w, h), s, collapsed in itertools.product(((800, 600), (1280, 800), (1920, 1080), (3840, 2160)),
                                                      (1.0, 1.25, 1.5, 2.0), (True, False)):
            imgui.set_window_collapsed("Screenshot", collapsed)
            at(ed, s, (w, h))
            rects = dict(ed.layout.rects)
            names = {"menu", "panel", "tools", "Screenshot"} | ({"Timings"} if timings else set())
            assert names <= set(rects), rects
            for a, b in itertools.combinations(sorted(names), 2):
                assert not _overlap(rects[a], rects[b]), (w, h, s, collapsed, a, rects[a], b, rects[b])
            vx, vy, vw, vh = ed.viewport()
            for name in names - {"menu", "panel"}:
                x0, y0, x1, y1 = rects[name]
                assert vx - 0.5 <= x0 and x1 <= vx + vw + 0.5 and vy - 0.5 <= y0 and y1 <= vy + vh + 0.5, \
                    (w, h, s, name, rects[name], ed.viewport())
            assert rects["panel"][3] <= h + 0.5
    finally:
        set_timings(ed, False)
        imgui.set_window_collapsed("Screenshot", True)


def test_a_short_window_scrolls_the_panel_and_a_new_scale_resizes_it(scaled):
    ed = scaled
    at(ed, 1.0, (1280, 1000))
    assert ed.layout.panel_scroll == 0.0               # all of it shows
    w1 = ed.panel_width
    at(ed, 2.0, (3840, 2160))
    assert ed.panel_width == pytest.approx(w1 * 2.0, abs=2)
    at(ed, 2.0, (800, 600))
    assert ed.layout.panel_scroll > 0.0                # too short at 200 %: it scrolls, nothing is cut
    assert ed.panel_width <= 0.6 * 800 + 1             # the viewport keeps room
    at(ed, 1.0, (1280, 1000))                          # and back: the width it had, not the squeezed one
    assert ed.panel_width == pytest.approx(w1, abs=1)


def test_the_panel_edge_drags_and_the_width_survives_a_new_scale(scaled):
    ed = scaled
    at(ed, 1.0, (1280, 1000))
    w1 = ed.panel_width
    x, y = w1 - 1, 600
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed, 2)
    ed.on_mouse_button(x, y, 1, True)
    frames(ed)
    for i in range(1, 9):
        ed.on_mouse_drag(x + 10 * i, y, 10, 0)
        frames(ed)
    ed.on_mouse_button(x + 80, y, 1, False)
    frames(ed, 2)
    assert ed.panel_width == pytest.approx(w1 + 80, abs=2)     # the user's width
    at(ed, 1.5, (1920, 1200))
    assert ed.panel_width == pytest.approx((w1 + 80) * 1.5, abs=2)
    at(ed, 1.0, (1280, 1000))
    assert ed.panel_width == pytest.approx(w1 + 80, abs=2)
    ed.layout.panel_base = w1                                   # (the session's editor as it was)
    frames(ed, 2)
