"""One frame budget for every interaction (issue 43): a change is drawn within the budget
(relit, whole, or reduced), the exact frame and its samples at rest come in bands of rows,
each within the budget, bit for bit the whole frame's; a change cancels them after at most
one band; inside a gesture nothing at rest starts (editor/scene_step.py, editor/rest_bands.py,
gpu/bands.py)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from lighteditor.gpu.bands import MIN_ROWS, BandedPass
from lighteditor.gpu.passes import read_float
from lighteditor.gpu.renderer import Renderer
from lighteditor.io.preset_files import load
from lighteditor.io.resources import data_dir
from tests.test_editor import frames
from tests.test_editor_tools import _press_in_view_corner, rest_steps

SIZE = (203, 157)


def _presets():
    from tests.test_bench_scenes import model_scenes

    model = model_scenes(600)[0]          # a model on its ground, a casting lamp: the shadow cache's passes
    model.ground = True
    return [("three_lights", load(data_dir("presets") / "three_lights.json")),
            ("hundred_short", load(data_dir("presets") / "hundred_short.json")), ("model", model)]


class _EveryBandTakesTheBudget:
    """A clock for gpu/bands.py under which every band takes just under its 1 ms budget, so the
    bands stay MIN_ROWS thin, one piece each, however fast the machine is (on a fast CI run,
    three_lights' bands had grown to 12 rows on the wall clock: 13 seams, not 40)."""

    def __init__(self):
        self.t = 0.0

    def perf_counter(self):
        self.t += 1.0 / 1024       # (0.98 ms a band: exact in binary, just under the budget)
        return self.t


@pytest.mark.parametrize("offset", [(0.0, 0.0), (0.375, -0.125)])
def test_a_frame_in_bands_is_the_whole_frame_bit_for_bit(gl_ctx, offset, monkeypatch):
    from lighteditor.gpu import bands

    r = Renderer(gl_ctx)
    for name, p in _presets():
        whole = read_float(r.draw_radiance(p, SIZE, offset, encode=False)).copy()
        shown = (r._shown, r._serial)
        monkeypatch.setattr(bands, "time", _EveryBandTakesTheBudget())
        job = BandedPass(r, p, SIZE, offset, budget_ms=1.0)     # bands as thin as they get
        while not job.step():
            assert (r._shown, r._serial) == shown, f"{name}: a band changed the image shown"
        monkeypatch.undo()
        assert job.bands == -(-SIZE[1] // MIN_ROWS) and set(job.heights) == {MIN_ROWS, SIZE[1] % MIN_ROWS}, \
            (name, job.bands, job.heights)
        assert np.array_equal(read_float(job.texture), whole), name


def test_a_band_is_sized_to_the_budget(gl_ctx):
    r = Renderer(gl_ctx)
    p = load(data_dir("presets") / "hundred_short.json")
    size = (640, 480)
    r.draw_radiance(p, size)
    job = BandedPass(r, p, size, budget_ms=6.0)
    while not job.step():
        pass
    assert job.bands >= 3
    later = np.array(job.ms[1:-1])       # (the first from a guess, the last what is left)
    thin = all(rows == MIN_ROWS for rows in job.heights[1:-1])     # (a band cannot be thinner)
    assert np.median(later) <= 6.0 * 1.5 or thin, list(zip(job.ms, job.heights))
    if min(job.ms) < 6.0 / 2:                           # (a loaded machine may not allow thicker bands)
        assert max(job.heights) > MIN_ROWS, "the bands never grew to the budget"
    assert sum(h * w for h, w in zip(job.heights, job.widths)) == size[0] * size[1]


@pytest.fixture
def slow(ed):
    """The editor with a budget no full frame fits (every frame on this machine is over it)."""
    s = ed.state.settings
    s.frame_budget_ms, s.samples = 4.0, 2
    s.gizmos.update({k: False for k in s.gizmos})
    yield ed
    s.frame_budget_ms, s.samples = 1e6, type(s)().samples
    s.gizmos.clear()
    s.gizmos.update(type(s)().gizmos)


def _orbit(ed, steps=4, release=True):
    x, y = _press_in_view_corner(ed)
    frames(ed)
    for i in range(1, steps + 1):
        ed.on_mouse_drag(x - 6 * i, y, -6, 0)
        frames(ed)
        assert ed.frame_clock.kind == "scene" and ed.scale < 1.0     # every moving frame reduced
    if release:
        ed.on_mouse_button(x - 6 * steps, y, 1, False)
        frames(ed)
    return x - 6 * steps, y


def test_at_rest_the_exact_frame_and_samples_come_in_bands_then_idle(slow):
    ed = slow
    _orbit(ed)
    ed._last_input -= 5.0
    kinds, bands = [], ed.rest.bands
    for _ in range(rest_steps(ed, 1 + ed.state.settings.samples)):
        frames(ed)
        ed._last_input = -1e9
        kinds.append(ed.frame_clock.kind)
        if not ed.needs_frame():
            break
    assert not ed.needs_frame(), "it never came to rest"
    assert ed.scale == 1.0 and not ed.aa.pending(2)
    assert ed.rest.bands - bands >= 3 * ed.gl_viewport()[3] // (2 * 64)   # the frame and 2 samples, in bands
    assert "prime" not in kinds                        # (a full frame: not drawn over the budget)
    # the image shown is the 2-sample one, exactly as render --samples 2 draws it
    gx, gy, gw, gh = ed.gl_viewport()
    from tests.test_editor import screen

    shown = screen(ed)
    top = shown.shape[0] - (gy + gh)
    exact = ed.renderer.render_image(ed.view_preset(), (gw, gh), samples=2)
    region = (slice(gh // 2, gh - 10), slice(60, gw - 60))      # below the tool bar and windows
    assert np.array_equal(shown[top:top + gh, gx:gx + gw][region], exact[region])


def test_a_move_during_refinement_is_answered_in_the_next_frame(slow):
    ed = slow
    x, y = _orbit(ed)
    ed._last_input -= 5.0
    for _ in range(3):
        frames(ed)
    assert ed.rest.job is not None and 0.0 < ed.rest.progress < 1.0, "no refinement under way"
    ed.on_mouse_button(x, y, 1, True)
    frames(ed)                                         # (the press is decided in a frame)
    ed.on_mouse_drag(x - 6, y, -6, 0)
    frames(ed)
    assert ed.frame_clock.kind == "scene" and ed.scale < 1.0 and ed.rest.job is None
    ed.on_mouse_button(x - 6, y, 1, False)
    frames(ed)


def test_a_gesture_that_pauses_draws_no_exact_frame(slow):
    ed = slow
    x, y = _orbit(ed, release=False)                   # the button still held
    ed._last_input -= 5.0                              # a long pause
    for _ in range(5):
        frames(ed)
        assert ed.frame_clock.kind == "ui" and ed.scale < 1.0 and ed.rest.job is None
    ed.on_mouse_button(x, y, 1, False)                 # released: now it refines
    frames(ed)
    ed._last_input -= 5.0
    frames(ed)
    assert ed.frame_clock.kind == "refine"


def test_a_light_and_a_material_edit_over_the_budget_are_drawn_reduced(slow):
    ed = slow
    frames(ed, 3)
    st = ed.state
    i = next(k for k, x in enumerate(st.preset.lights) if x.type == "point")
    for step in range(3):                              # a slider held on a light's intensity
        st.edit("light intensity", f"light{i}.intensity").lights[i].intensity *= 1.1
        frames(ed)
        assert ed.frame_clock.kind == "scene" and ed.scale < 1.0, step
    for step in range(3):                              # and on the material's shininess
        st.edit("shininess", "material.shininess").material.shininess += 1.0
        frames(ed)
        assert ed.frame_clock.kind == "scene" and ed.scale < 1.0, step


def test_frames_that_fit_keep_full_resolution_and_draw_whole(ed):
    st = ed.state
    frames(ed, 2)
    st.edit("shininess", "material.shininess").material.shininess += 1.0
    frames(ed)
    assert ed.scale == 1.0
    ed._last_input -= 5.0
    frames(ed)
    assert ed.rest.job is None and ed.rest.progress is None


def test_a_relit_light_encodes_only_where_it_changed(ed):
    from tests.test_editor import screen

    st = ed.state
    st.settings.gizmos.update({k: False for k in st.settings.gizmos})
    try:
        assert st.open(data_dir("presets") / "hundred_short.json")
        st.selected = 2
        for _ in range(4):                      # at rest: primed for a relight of light 2
            ed._last_input = -1e9
            frames(ed)
        relights, patches = ed.renderer.stats.relights, ed.renderer.screen_cache.patches
        for k in range(3):
            st.edit("intensity", "light2.intensity").lights[2].intensity *= 1.5
            ed._last_input = time.monotonic()
            frames(ed)
        assert ed.renderer.stats.relights > relights, "not relit: this test needs the relighter"
        assert ed.renderer.screen_cache.patches > patches
        gx, gy, gw, gh = ed.gl_viewport()
        top = screen(ed).shape[0] - (gy + gh)
        region = (slice(top + gh // 2, top + gh - 10), slice(gx + 60, gx + gw - 60))   # below the windows
        patched = screen(ed)[region].copy()
        ed.renderer.screen_cache.forget()            # the same image encoded whole
        ed._last_input = time.monotonic()       # (not at rest: nothing else is drawn)
        frames(ed)
        assert ed.frame_clock.kind == "ui"
        assert np.array_equal(patched, screen(ed)[region])
        exact = ed.renderer.render_image(ed.view_preset(), (gw, gh))[gh // 2:gh - 10, 60:gw - 60]
        assert np.abs(patched.astype(int) - exact).max() <= 1      # (relighting's own bound: test_relight)
    finally:
        st.settings.gizmos.update(type(st.settings)().gizmos)


def _segments(lines):
    """A line list's segments in a canonical order (the kept lines and build_lines may order
    them differently: each light's own, or the icons in one batch)."""
    seg = np.asarray(lines).reshape(-1, 14)
    return seg[np.lexsort(seg.T[::-1])]


def test_gizmo_lines_rebuild_only_the_light_that_changed(ed):
    from lighteditor.editor.gizmos import build_lines
    from lighteditor.editor.viewport import GizmoLines

    st = ed.state
    assert st.open(data_dir("presets") / "hundred_short.json")
    st.selected = 2
    lines = GizmoLines()
    first = lines.get(st)
    st.changed_view()
    lines.get(st)                                      # (the second frame keeps what each light drew)
    assert lines.rebuilt == 2 * len(st.preset.lights)
    for k, edit in enumerate([lambda p: setattr(p.lights[2], "intensity", 3.0),
                              lambda p: setattr(p.lights[7], "position", (1.0, 2.0, 3.0)),
                              lambda p: setattr(p.lights[7].attenuation, "quadratic", 0.5)]):   # nested, in place
        before = lines.rebuilt
        edit(st.edit("edit", f"light{k}.x"))
        got = lines.get(st)
        assert lines.rebuilt == before + 1, k
        assert np.array_equal(_segments(got), _segments(build_lines(st.preset, st.selected, st.settings.gizmos, st.hovered))), k
    st.edit("shininess", "material.shininess").material.shininess += 10.0     # every light's reach
    before = lines.rebuilt
    assert np.array_equal(_segments(lines.get(st)), _segments(build_lines(st.preset, st.selected, st.settings.gizmos, st.hovered)))
    assert len(first) and lines.rebuilt == before        # (the reach depends on kd + ks, not the exponent)
    st.edit("diffuse", "material.diffuse").material.diffuse = (0.2, 0.2, 0.2)         # it does on kd
    before = lines.rebuilt
    assert np.array_equal(_segments(lines.get(st)), _segments(build_lines(st.preset, st.selected, st.settings.gizmos, st.hovered)))
    assert lines.rebuilt == before + len(st.preset.lights)
    st.changed_view()
    lines.get(st)
    assert lines.rebuilt == before + 2 * len(st.preset.lights)


def test_the_audit_in_bands_finds_what_the_whole_audit_finds(gl_ctx):
    from lighteditor.footprints.footprint import audit_steps

    p = load(data_dir("presets") / "three_lights.json")

    def run(band_ms):
        steps, job = 0, audit_steps(Renderer(gl_ctx), p, (160, 96), band_ms)
        while True:
            try:
                next(job)
                steps += 1
            except StopIteration as done:
                return done.value, steps

    whole, whole_steps = run(None)
    banded, banded_steps = run(0.5)
    assert banded_steps > 3 * whole_steps            # each image in bands
    assert np.array_equal(banded.visible_per_pixel, whole.visible_per_pixel)
    assert [(f.pixels, f.max_steps) for f in banded.lights] == [(f.pixels, f.max_steps) for f in whole.lights]


class _Scaler:
    """A resolution scaler that answers ``scale`` (editor/scene_step.py's _reduced asks it)."""

    def __init__(self, scale, measured=True):
        self.scale, self.ms_per_pixel, self.budget_ms, self.recorded = scale, 1.0 if measured else None, 0.0, []

    def choose(self, size):
        return self.scale

    def predict(self, size, scale=1.0):
        return 1e9 if scale >= 1.0 else 1.0          # a full frame never fits, a reduced one does

    def record(self, ms, size):
        self.recorded.append(size)


def test_moving_frames_drop_the_shadows_first_where_that_keeps_them_readable(slow):
    from lighteditor.editor.scene_step import READABLE, _reduced

    ed = slow
    real = ed.scaler, ed.scaler_bare
    try:
        for shadowed, bare, casts, want in [(0.2, 0.5, True, (0.5, True)), (0.2, 0.22, True, (0.2, False)),
                                            (0.2, 0.5, False, (0.2, False)), (READABLE, 0.9, True, (READABLE, False))]:
            ed.scaler, ed.scaler_bare = _Scaler(shadowed), _Scaler(bare)
            assert _reduced(ed, (800, 600), casts, 10.0) == want, (shadowed, bare, casts)
        ed.scaler, ed.scaler_bare = _Scaler(0.2), _Scaler(0.5, measured=False)
        assert _reduced(ed, (800, 600), True, 10.0) == (0.2, True)      # unmeasured: tried (and measured)
        # in the editor: an orbit on three shadowed lights draws without them, says so, and at
        # rest the exact frame has them again
        ed.scaler, ed.scaler_bare = _Scaler(0.2), _Scaler(0.5)
        _orbit(ed)
        assert ed.dropped == "shadows" and ed.scale == 0.5 and ed.scaler_bare.recorded
        from lighteditor.editor.layout import quality_note

        assert quality_note(ed).startswith("moving: shadows off, 50% resolution")
    finally:
        ed.scaler, ed.scaler_bare = real
    ed._last_input -= 5.0
    for _ in range(rest_steps(ed, 1 + ed.state.settings.samples)):
        frames(ed)
        ed._last_input = -1e9
        if not ed.needs_frame():
            break
    assert ed.renderer.shadows and ed.scale == 1.0
    gx, gy, gw, gh = ed.gl_viewport()
    from tests.test_editor import screen

    shown = screen(ed)
    top = shown.shape[0] - (gy + gh)
    exact = ed.renderer.render_image(ed.view_preset(), (gw, gh), samples=2)
    region = (slice(gh // 2, gh - 10), slice(60, gw - 60))
    assert np.array_equal(shown[top:top + gh, gx:gx + gw][region], exact[region])


def test_the_lean_seed_is_one_pass_into_8_bits_and_the_image_the_float_route_gives(gl_ctx):
    """bench --strategy seed draws as the deck does (gpu/seed.py draw_lean): straight into an
    8-bit framebuffer, the encoding in its shader; the image is the one its float target and
    our encode pass give, bit for bit, through an exposure and both encodings."""
    from lighteditor.bench.scenes import few_lights
    from lighteditor.gpu.passes import read_rgb8

    r = Renderer(gl_ctx, strategy="seed")
    size = (160, 90)
    for p in (few_lights(3), load(data_dir("presets") / "three_lights.json")):
        for encoding, ev in (("srgb", 0.5), ("linear", -1.0)):
            p.encoding, p.exposure_ev = encoding, ev
            frames_before = r.stats.frames
            fbo = r.render_frame(p, size)
            assert r.stats.frames == frames_before + 1 and fbo.color_attachments[0].dtype == "f1"
            lean = read_rgb8(fbo)
            r.draw_radiance(p, size)                      # the float route, then our encode pass
            out = r.offscreen_target(size)
            r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)
            assert np.array_equal(lean, read_rgb8(out)), (p.name, encoding)
            r.draw_edit(p, size, {1})                     # a drag frame: the lean frame, copied
            r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)
            assert np.array_equal(read_rgb8(out), lean), (p.name, encoding, "drag")


def test_the_view_sharpens_band_by_band(slow):
    from tests.test_editor import screen

    ed = slow
    _orbit(ed)
    ed._last_input -= 5.0
    for _ in range(200):
        frames(ed)
        ed._last_input = -1e9
        if ed.rest.what == "exact" and ed.rest.job.y >= 60:
            break
    job = ed.rest.job
    assert job is not None and ed.rest.what == "exact" and 60 <= job.y < job.size[1]
    frames(ed, 0)
    gx, gy, gw, gh = ed.gl_viewport()
    shown = screen(ed)
    H = shown.shape[0]
    exact = ed.renderer.render_image(ed.view_preset(), (gw, gh))
    done = job.y - MIN_ROWS                       # (a band may have been drawn since the last frame shown)
    cols = slice(60, gw - 60)
    got = shown[H - gy - done:H - gy, gx:gx + gw][:, cols]        # the viewport's bottom rows, top row first
    assert np.array_equal(got, exact[gh - done:, cols])
    above = shown[H - gy - gh + 40:H - gy - job.y - 8, gx:gx + gw][:, cols]     # not drawn yet: the reduced image
    assert not np.array_equal(above, exact[40:gh - job.y - 8, cols])


def test_a_hover_rebuilds_the_gizmo_lines_of_the_lights_it_changes_only(ed):
    from lighteditor.editor.gizmos import build_lines
    from lighteditor.editor.viewport import GizmoLines

    st = ed.state
    assert st.open(data_dir("presets") / "hundred_short.json")
    st.selected, st.hovered = 2, None
    lines = GizmoLines()
    lines.get(st)
    st.changed_view()
    lines.get(st)
    for hovered in (5, 9, None):
        before = lines.rebuilt
        st.hovered = hovered
        got = lines.get(st)
        assert lines.rebuilt - before <= 2, hovered
        assert np.array_equal(_segments(got), _segments(build_lines(st.preset, st.selected, st.settings.gizmos, st.hovered))), hovered
    st.hovered = None


def test_a_pass_after_another_sizes_its_bands_by_what_each_row_cost(gl_ctx):
    """An anti-aliasing sample after the exact frame: each band takes the rows whose cost in
    the earlier pass fits the budget (a model's rows cost more than the floor's), and its
    pixels are still the whole frame's."""
    r = Renderer(gl_ctx)
    p = _presets()[-1][1]                               # the model on its ground, shadows cast
    first = BandedPass(r, p, SIZE, budget_ms=4.0)
    while not first.step():
        pass
    assert np.isfinite(first.row_ms).all() and first.row_ms.min() > 0
    offset = (0.375, -0.125)
    whole = read_float(r.draw_radiance(p, SIZE, offset, encode=False)).copy()
    job = BandedPass(r, p, SIZE, offset, budget_ms=4.0, profile=first.row_ms)
    while not job.step():
        pass
    assert np.array_equal(read_float(job.texture), whole)
    assert sum(h * w for h, w in zip(job.heights, job.widths)) == SIZE[0] * SIZE[1]
    # the rule itself, on a made-up profile: 1 ms a row over the first 64 rows, 0.1 above
    h = SIZE[1]
    made = np.where(np.arange(h) < 64, 1.0, 0.1)
    fit = BandedPass(r, p, SIZE, budget_ms=16.0, profile=made)
    assert fit.rows == 16                               # 16 rows of 1 ms
    fit.y = 64
    assert fit._fit(1.0) == min(h - 64, 160) // MIN_ROWS * MIN_ROWS    # 160 rows of 0.1 ms
    assert fit._fit(2.0) == 80                          # twice as slow as the profile said
    partial = made.copy()
    partial[100:] = np.nan                              # rows the earlier pass never reached
    assert BandedPass(r, p, SIZE, budget_ms=16.0, profile=partial).rows == 16


def test_the_first_band_after_a_change_is_sized_by_the_last_views_rows(slow):
    """The scaler learns the moving frames (whose shadows may be dropped), so after a change the
    first band's rows come from the last view's complete pass where that says a row costs more."""
    ed = slow
    rest = ed.rest
    size = tuple(ed.gl_viewport()[2:])
    rest._profile, rest._width = np.full(size[1], 50.0), size[0] // 2     # 50 ms a row, at half the width
    rest.changed()
    assert rest._row_ms == (50.0, size[0] // 2) and rest._profile is None
    try:
        rest.exact(ed, ed.view_preset(), size, 20.0)
        job = rest.job
        assert job.rows == MIN_ROWS and job.cols > 1       # 4 rows of "100 ms" (the width twice): in pieces
        assert job.bands == 1 and job.x > 0
    finally:
        rest.changed()
        rest._row_ms = None
