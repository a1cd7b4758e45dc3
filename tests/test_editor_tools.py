"""The editor's placement tools, aim handle and look-through mode (issue 17), driven through
the headless window's input as a user would: each gesture is one undo step, and the editor
places lights with the same code as lighteditor.place_light."""

from __future__ import annotations

import numpy as np
import pytest

import lighteditor as le
from lighteditor.placement.picking import pick
from tests.test_editor import frames, key


@pytest.fixture(autouse=True)
def _select_tool_after(app):
    yield
    app.tools.set_tool(app, "select")
    app.state.look_through = None


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _index(st, kind):
    return [i for i, x in enumerate(st.preset.lights) if x.type == kind][0]


def press_drag_release(app, start, end=None, steps=4):
    x, y = start
    app.on_mouse_move(x, y, 0, 0)
    frames(app)
    app.on_mouse_button(x, y, 1, True)
    frames(app)
    ex, ey = end or start
    for i in range(1, steps + 1):
        px, py = x + (ex - x) * i / steps, y + (ey - y) * i / steps
        app.on_mouse_drag(px, py, (ex - x) / steps, (ey - y) / steps)
        frames(app)
    app.on_mouse_button(ex, ey, 1, False)
    frames(app, 2)


def _surface_pixel(ed, want_object=None, avoid=()):
    """A window pixel of the viewport over a surface (of ``want_object`` if given)."""
    vx, vy, w, h = ed.viewport()
    view = ed.view_preset()
    for fy in np.linspace(0.3, 0.9, 13):
        for fx in np.linspace(0.2, 0.8, 13):
            x, y = vx + fx * w, vy + fy * h
            hit = pick(view, x - vx, y - vy, (w, h))
            if hit is not None and (want_object is None or hit.object_id == want_object) \
                    and hit.object_id not in avoid:
                return x, y, hit
    raise AssertionError("no such surface in view")


def test_specular_tool_click_and_slide_is_one_undo_step(ed):
    st = ed.state
    lamp = _index(st, "point")
    st.selected = lamp
    before = st.preset.lights[lamp].position
    key(ed, "H")
    assert ed.tools.tool == "specular"
    x, y, _ = _surface_pixel(ed, want_object=0)
    press_drag_release(ed, (x, y), (x + 30, y + 10))
    vx, vy, w, h = ed.viewport()
    expected = le.place_light(st.preset.copy(), lamp, "specular", (x + 30 - vx, y + 10 - vy), (w, h))
    # placing again where the slide ended changes nothing: the light is already there
    assert np.allclose(st.preset.lights[lamp].position, expected.lights[lamp].position, atol=1e-9)
    assert st.preset.lights[lamp].position != before
    key(ed, "Z", ctrl=True)
    assert st.preset.lights[lamp].position == before
    key(ed, "ESCAPE")
    assert ed.tools.tool == "select"


def test_diffuse_and_target_tools(ed):
    st = ed.state
    s = _index(st, "spot")
    st.selected = s
    key(ed, "T")
    x, y, hit = _surface_pixel(ed)
    press_drag_release(ed, (x, y), steps=1)
    light = st.preset.lights[s]
    assert np.abs(_unit(light.direction) - _unit(hit.point - np.asarray(light.position))).max() < 1e-9
    key(ed, "N")
    press_drag_release(ed, (x, y), steps=1)
    light = st.preset.lights[s]
    assert np.abs(_unit(np.asarray(light.position) - hit.point) - hit.normal).max() < 1e-9
    assert np.abs(_unit(light.direction) + hit.normal).max() < 1e-9
    assert st.history.undo_label.endswith("placement")
    key(ed, "ESCAPE")


def test_shadow_tool_press_on_the_occluder_release_on_the_floor(ed):
    st = ed.state
    lamp = _index(st, "point")
    st.selected = lamp
    key(ed, "B")
    ox, oy, O = _surface_pixel(ed, avoid=(0,))                     # a box or sphere
    sx, sy, S = _surface_pixel(ed, want_object=0)                  # the floor
    before = st.preset.lights[lamp].position
    press_drag_release(ed, (ox, oy), (sx, sy))
    p = np.asarray(st.preset.lights[lamp].position)
    a, b = p - O.point, S.point - O.point
    assert np.linalg.norm(np.cross(_unit(a), _unit(b))) < 1e-9 and np.dot(a, b) < 0
    key(ed, "Z", ctrl=True)
    assert st.preset.lights[lamp].position == before
    key(ed, "ESCAPE")


def test_a_tool_on_nothing_or_an_ambient_light_says_so(ed):
    st = ed.state
    st.selected = _index(st, "ambient")
    key(ed, "H")
    before = st.preset.copy()
    x, y, _ = _surface_pixel(ed)
    press_drag_release(ed, (x, y), steps=1)
    assert "ambient" in st.message and st.preset == before
    st.selected = _index(st, "point")
    vx, vy, w, h = ed.viewport()
    st.preset.camera.target = (0.0, 60.0, -500.0)          # look at the sky
    st.changed_view()
    frames(ed)
    press_drag_release(ed, (vx + w / 2, vy + 80), steps=1)
    assert "nothing under the cursor" in st.message
    key(ed, "ESCAPE")


def test_aim_handle_drag_reaims_the_spot_in_one_step(ed):
    st = ed.state
    s = _index(st, "spot")
    st.selected = s
    st.changed_view()
    frames(ed, 2)
    handle = ed.tools.handle(ed)
    assert handle is not None
    (hx, hy), _ = handle
    before = st.preset.lights[s].direction
    position = st.preset.lights[s].position
    press_drag_release(ed, (hx, hy), (hx + 60, hy + 20))
    light = st.preset.lights[s]
    assert light.position == position and light.direction != before
    vx, vy, w, h = ed.viewport()
    hit = pick(ed.view_preset(), hx + 60 - vx, hy + 20 - vy, (w, h))
    if hit is not None:                                      # aimed at what is under the cursor
        assert np.abs(_unit(light.direction) - _unit(hit.point - np.asarray(position))).max() < 1e-9
    key(ed, "Z", ctrl=True)
    assert st.preset.lights[s].direction == before


def test_look_through_a_spot_and_steer_it(ed):
    st = ed.state
    s = _index(st, "spot")
    st.selected = s
    camera = st.preset.camera
    ed.toggle_look_through()
    frames(ed, 2)
    view = ed.view_preset().camera
    light = st.preset.lights[s]
    assert view.position == tuple(light.position) and view.fov_y_deg == light.outer_cone_deg
    before = (light.position, light.direction)
    _drag_in_viewport(ed)
    light = st.preset.lights[s]
    assert (light.position, light.direction) != before
    assert st.preset.camera == camera                          # the camera stays as it was
    key(ed, "Z", ctrl=True)                                   # the whole orbit: one step
    assert (st.preset.lights[s].position, st.preset.lights[s].direction) == before
    ed.toggle_look_through()
    frames(ed)
    assert ed.view_preset().camera == camera and st.look_through is None


def test_look_through_needs_a_spot_or_directional_light(ed):
    st = ed.state
    st.selected = _index(st, "point")
    ed.toggle_look_through()
    assert st.look_through is None and "select a spot, rect, disk or directional light" in st.message


@pytest.mark.parametrize("tool", ["T", "H", "N", "B"])
def test_tools_are_in_the_help_table(tool):
    from lighteditor.editor.menus import SHORTCUTS

    assert any(k == tool for k, _ in SHORTCUTS)


def test_a_click_within_one_frame_still_places(ed):
    """Press and release before the next frame (a slow frame, a quick click): the press is
    decided first, then the release, as if a frame had come between."""
    st = ed.state
    lamp = _index(st, "point")
    st.selected = lamp
    key(ed, "H")
    x, y, _ = _surface_pixel(ed, want_object=0)
    before = st.preset.lights[lamp].position
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed)
    ed.on_mouse_button(x, y, 1, True)
    ed.on_mouse_button(x, y, 1, False)
    frames(ed, 2)
    assert st.preset.lights[lamp].position != before and ed._drag_mode is None
    key(ed, "Z", ctrl=True)
    assert st.preset.lights[lamp].position == before


# ---- one gesture, one undo step, however slow the frames (issue 18) -----------------------
@pytest.fixture
def slow_frames(monkeypatch):
    """Every history record happens 1.2 s after the one before (the frames are that slow,
    more than the 0.5 s merge window): only holding a gesture's key can merge its edits."""
    import lighteditor.editor.commands as commands

    clock = {"t": 1000.0}

    class Slow:
        @staticmethod
        def monotonic():
            clock["t"] += 1.2
            return clock["t"]

    monkeypatch.setattr(commands, "time", Slow)


def _drag_in_viewport(ed, button=1, shift=False, steps=6):
    vx, vy, w, h = ed.viewport()
    x, y = vx + w - 80, vy + h - 80
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed)
    ed.wnd.modifiers.shift = shift
    ed.on_mouse_button(x, y, button, True)
    frames(ed)
    for i in range(1, steps + 1):
        ed.on_mouse_drag(x - 8 * i, y - 3 * i, -8, -3)
        frames(ed)
    ed.on_mouse_button(x - 8 * steps, y - 3 * steps, button, False)
    ed.wnd.modifiers.shift = False
    frames(ed)


@pytest.mark.parametrize("gesture", ["orbit", "pan", "wheel", "look-through orbit"])
def test_navigation_gestures_are_one_step_with_slow_frames(ed, slow_frames, gesture):
    st = ed.state
    if gesture == "look-through orbit":
        st.selected = _index(st, "spot")
        ed.toggle_look_through()
        frames(ed)
    before = st.preset.copy()
    if gesture == "orbit" or gesture == "look-through orbit":
        _drag_in_viewport(ed)
    elif gesture == "pan":
        _drag_in_viewport(ed, button=3)
    else:
        vx, vy, w, h = ed.viewport()
        ed.on_mouse_move(vx + w / 2, vy + h / 2, 0, 0)
        frames(ed)
        for _ in range(4):
            ed.on_scroll(0, 1.0)
            frames(ed)
    assert st.preset != before
    key(ed, "Z", ctrl=True)
    assert st.preset == before, gesture


def test_two_wheel_gestures_are_two_steps(ed, monkeypatch):
    import lighteditor.editor.input as input_mod

    st = ed.state
    wall = {"t": 50.0}
    monkeypatch.setattr(input_mod.time, "monotonic", lambda: wall["t"])
    vx, vy, w, h = ed.viewport()
    ed.on_mouse_move(vx + w / 2, vy + h / 2, 0, 0)
    frames(ed)
    start = st.preset.camera.position
    for _ in range(3):
        wall["t"] += 0.1
        ed.on_scroll(0, 1.0)
        frames(ed)
    middle = st.preset.camera.position
    wall["t"] += 2.0                                   # a pause: a new gesture
    for _ in range(3):
        wall["t"] += 0.1
        ed.on_scroll(0, 1.0)
        frames(ed)
    monkeypatch.undo()
    assert st.preset.camera.position != middle
    key(ed, "Z", ctrl=True)
    assert st.preset.camera.position == middle
    key(ed, "Z", ctrl=True)
    assert st.preset.camera.position == start


def test_editing_gestures_are_one_step_with_slow_frames(ed, slow_frames):
    from tests.test_editor import click, drag

    st = ed.state
    click(ed, "add.spot")
    n = len(st.preset.lights) - 1
    frames(ed, 2)
    before = st.preset.copy()
    drag(ed, f"light{n}.outer", 60, steps=8)                 # a slider
    assert st.preset != before
    key(ed, "Z", ctrl=True)
    assert st.preset == before
    lamp = _index(st, "point")                               # a placement slide
    st.selected = lamp
    key(ed, "H")
    x, y, _ = _surface_pixel(ed, want_object=0)
    press_drag_release(ed, (x, y), (x + 40, y + 15), steps=6)
    assert st.preset != before
    key(ed, "Z", ctrl=True)
    assert st.preset == before
    key(ed, "ESCAPE")
    s = _index(st, "spot")                                   # the aim handle
    st.selected = s
    st.changed_view()
    frames(ed, 2)
    (hx, hy), _ = ed.tools.handle(ed)
    press_drag_release(ed, (hx, hy), (hx + 50, hy + 25), steps=6)
    assert st.preset != before
    key(ed, "Z", ctrl=True)
    assert st.preset == before


# ---- adaptive resolution while the view moves (issue 18) -----------------------------------
def test_scaler_holds_the_budget_and_never_drops_when_it_fits():
    from lighteditor.gpu.resolution import MIN_SCALE, ResolutionScaler

    s = ResolutionScaler(budget_ms=33.0)
    assert s.choose((800, 600)) == 1.0                      # nothing measured yet: full
    s.record(132.0, (800, 600))                             # 4x over the budget at full size
    assert s.choose((800, 600)) == 0.5                      # half the pixels per side
    for _ in range(6):
        s.record(2.0, (800, 600))
    assert s.choose((800, 600)) == 1.0                      # frames that fit: never lower
    s.ms_per_pixel = 1.0
    assert s.choose((800, 600)) == MIN_SCALE


def _press_in_view_corner(ed) -> tuple[float, float]:
    """Press the left button on empty viewport near its lower right corner (an orbit starts)."""
    vx, vy, w, h = ed.viewport()
    x, y = vx + w - 80, vy + h - 80
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed)
    ed.on_mouse_button(x, y, 1, True)
    return x, y


def rest_steps(ed, passes: int = 1) -> int:
    """The most frames the rest can take to draw ``passes`` banded passes (the exact frame, then
    each sample) over the viewport: a band of MIN_ROWS rows each, in as many pieces as fit
    across at MIN_COLS (gpu/bands.py), and a frame between passes. How many pieces a band needs
    depends on its measured cost, so on the machine's load: a fixed count of 400 frames ran out
    on a loaded CI machine (stop 57) with the rest still going, band after band."""
    from lighteditor.gpu.bands import MIN_COLS, MIN_ROWS

    _, _, gw, gh = ed.gl_viewport()
    return passes * (-(-gh // MIN_ROWS) * max(1, gw // MIN_COLS) + 2) + 10


def test_orbit_draws_smaller_and_rest_is_the_exact_image(ed):
    st = ed.state
    s = st.settings
    old = (s.frame_budget_ms, s.samples, dict(s.gizmos))
    s.frame_budget_ms, s.samples = 0.5, 1                     # every full frame is over budget
    s.gizmos.update({k: False for k in s.gizmos})
    try:
        x, y = _press_in_view_corner(ed)
        frames(ed)
        scales = []
        for i in range(1, 6):
            ed.on_mouse_drag(x - 6 * i, y, -6, 0)
            frames(ed)
            scales.append(ed.scale)
            assert ed.renderer.radiance_texture.size[0] <= ed.gl_viewport()[2]
        ed.on_mouse_button(x - 30, y, 1, False)
        assert min(scales) < 1.0 and ed.renderer.radiance_texture.size[0] < ed.gl_viewport()[2]
        frames(ed)                                            # (the release is handled in a frame)
        ed._last_input -= 5.0                                 # at rest: the exact frame, in bands
        bands = ed.rest.bands
        for _ in range(rest_steps(ed)):
            frames(ed)
            if ed.scale == 1.0:
                break
            assert ed.rest.job is not None and ed.frame_clock.kind == "refine"
        assert ed.scale == 1.0 and ed.rest.bands - bands > 4      # (each band within its budget: test_frame_budget)
        gx, gy, gw, gh = ed.gl_viewport()
        assert ed.renderer.radiance_texture.size == (gw, gh)
        from tests.test_editor import screen

        shown = screen(ed)
        H = shown.shape[0]
        exact = ed.renderer.render_image(ed.view_preset(), (gw, gh), samples=1)
        region = (slice(gh // 2, gh - 10), slice(60, gw - 60))    # below the tool bar and windows
        top = H - (gy + gh)
        got = shown[top:top + gh, gx:gx + gw][region]
        assert np.array_equal(got, exact[region])
    finally:
        s.frame_budget_ms, s.samples = old[0], old[1]
        s.gizmos.clear()
        s.gizmos.update(old[2])


def test_a_budget_the_frames_fit_keeps_full_resolution(ed):
    st = ed.state
    st.settings.frame_budget_ms = 1e6
    try:
        x, y = _press_in_view_corner(ed)
        for i in range(1, 4):
            ed.on_mouse_drag(x - 6 * i, y, -6, 0)
            frames(ed)
            assert ed.scale == 1.0
        ed.on_mouse_button(x - 18, y, 1, False)
        frames(ed)
    finally:
        st.settings.frame_budget_ms = 33.0
