"""Where a frame's time goes (gpu/timing.py) and which path an edit frame takes
(gpu/chooser.py): the split adds up to the frame, costs nothing when off, and the chooser
takes the cheaper path given the costs (the decision, not the machine's timings)."""

from __future__ import annotations

import numpy as np
import pytest

from lighteditor import bench
from lighteditor.bench.scenes import few_lights, generated_scene
from lighteditor.gpu.chooser import EXPLORE, PathChooser, choose
from lighteditor.gpu.renderer import Renderer, read_rgb8

SIZE = (160, 96)


def test_the_decision_follows_the_costs():
    assert choose(None, None) == "relight"           # as before the chooser: relight first
    assert choose(3.0, None) == "full"               # then the other path once
    assert choose(3.0, 10.0) == "relight"
    assert choose(12.0, 10.0) == "full"
    c = PathChooser()
    for ms in (5, 6, 5):
        c.record("relight", ms / 1000)
    for ms in (20, 21, 19):
        c.record("full", ms / 1000)
    picks = [c.pick() for _ in range(2 * EXPLORE)]
    assert picks.count("full") == 0                   # far apart: never tried again (no hitch in a drag)
    c.record("full", 0.008)
    c.record("full", 0.007)                           # (median now 19: still far) ...
    c.record("full", 0.008)
    c.record("full", 0.008)                           # ... now 8 ms against 5: close
    c.frames = 0
    picks = [c.pick() for _ in range(2 * EXPLORE)]
    assert picks.count("full") == 2 and picks[EXPLORE - 1] == "full"   # tried once every EXPLORE frames


class _Counting:
    """A context stand-in that counts finish() calls."""

    def __init__(self, ctx) -> None:
        self.ctx, self.finishes = ctx, 0

    def finish(self) -> None:
        self.finishes += 1
        self.ctx.finish()


@pytest.mark.parametrize("scene", ["few", "many"])
def test_the_split_adds_up_to_the_frame_and_costs_nothing_off(gl_ctx, scene):
    r = Renderer(gl_ctx)
    p = few_lights(3) if scene == "few" else generated_scene(40, area=30.0)
    for light in p.lights:
        if hasattr(light, "cast_shadows"):
            light.cast_shadows = True
    counting = _Counting(gl_ctx)
    r.clock.ctx = counting
    r.clock.begin()
    r.render_frame(p, SIZE, 2)
    assert r.clock.end() is None and counting.finishes == 0      # off: no finish() per pass
    r.clock.on = True
    for i in range(3):
        r.clock.begin()
        bench.nudge(p, i)
        r.mark_dirty()
        r.render_frame(p, SIZE, 2)
        split = r.clock.end()
    parts = {k: v for k, v in split.items() if k != "total"}
    assert {"pack", "upload", "phong", "aa", "encode"} <= set(parts) and ("cull" in parts) == (scene == "many")
    assert min(parts.values()) >= 0
    assert abs(sum(parts.values()) - split["total"]) < 1e-9        # the same clock's differences
    assert counting.finishes >= len(parts)
    medians = r.clock.medians()
    assert set(medians) == set(split) and medians["total"] > 0


def _drag(r, p, k, start, frames):
    for i in range(1, frames + 1):
        bench.drag_step(p, k, i, start)
        r.draw_edit(p, SIZE, {k})


@pytest.mark.parametrize("costs, path", [((40.0, 10.0), "full"), ((2.0, 30.0), "relight")])
def test_the_renderer_takes_the_path_the_costs_say(gl_ctx, costs, path):
    """On a large scene (relighting possible) the next drag frame takes the cheaper path
    given the costs, and shows the same image as a fresh frame either way."""
    r = Renderer(gl_ctx)
    p = generated_scene(60, area=40.0, ambient=0.2)
    k = bench.drag_light_index(p)
    start = p.lights[k].position
    _drag(r, p, k, start, 3)
    ch = r.chooser
    ch.costs["relight"].clear()
    ch.costs["full"].clear()
    ch.record("relight", costs[0] / 1000)
    ch.record("full", costs[1] / 1000)
    ch.frames = 1                                     # (no exploration frame next)
    relights = r.stats.relights
    _drag(r, p, k, start, 1)
    assert r.stats.path == path and (r.stats.relights > relights) == (path == "relight")
    out = r.offscreen_target(SIZE)
    r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)      # what the drag frame drew
    shown = read_rgb8(out)
    fresh = Renderer(gl_ctx).render_image(p, SIZE)
    assert np.abs(shown.astype(int) - fresh.astype(int)).max() <= 1


def test_a_small_scene_never_relights(gl_ctx):
    """The seed's three lights: each covers the screen, a full frame is the edit frame."""
    r = Renderer(gl_ctx)
    p = few_lights(3)
    k = bench.drag_light_index(p)
    _drag(r, p, k, p.lights[k].position, 4)
    assert r.stats.relights == 0 and r.stats.rebuilds == 0


@pytest.mark.parametrize("encoding, ev, bg", [("srgb", 0.0, (0.05, 0.05, 0.07)), ("linear", 1.5, (0.3, 0.2, 0.9)),
                                              ("srgb", -2.0, (2.0, 0.001, 0.5))])
def test_a_single_sample_frame_is_its_own_encode_bit_for_bit(gl_ctx, encoding, ev, bg):
    """The Phong pass's own 8 bits (gpu/direct.py) equal the encode pass's, background
    included; the encode pass runs only where they cannot serve (samples accumulated,
    clipping marks, another exposure than the frame's)."""
    r = Renderer(gl_ctx)
    p = generated_scene(40, area=30.0)
    p.encoding, p.exposure_ev, p.background = encoding, ev, bg
    passes = []
    real = r._passes.encode
    r._passes.encode = lambda *a, **k: (passes.append(1), real(*a, **k))[1]
    direct = r.render_image(p, SIZE)
    assert passes == []                               # no encode pass: the pass's own 8 bits copied
    r._direct.holds = None                            # (now the encode pass, on the same radiance)
    out = r.offscreen_target(SIZE)
    r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)
    assert passes == [1] and np.array_equal(read_rgb8(out), direct)
    r.render_image(p, SIZE, 2)
    assert passes == [1, 1]                           # samples accumulated: encoded
    r.clipping = True
    r.render_image(p, SIZE)
    assert passes == [1, 1, 1]                        # clipping marks: encoded
    r.clipping = False
    r.draw_radiance(p, SIZE)
    r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev + 1.0)
    assert passes == [1, 1, 1, 1]                     # another exposure: encoded


@pytest.mark.parametrize("budget", [5.0, 10.0, 20.0, 33.0, 60.0, 100.0])
@pytest.mark.parametrize("fixed, full", [(0.0, 120.0), (3.5, 60.0), (3.5, 300.0), (1.0, 15.0)])
def test_the_scaler_holds_any_budget_with_a_fixed_cost(budget, fixed, full):
    """Frames that cost ``fixed + k * pixels`` (the encode at full size does not shrink),
    5 % noise: after a few frames the median is within 10 % of the budget, or under it at
    full resolution, or at the smallest scale where even that is over."""
    import random

    from lighteditor.gpu.resolution import MIN_SCALE, ResolutionScaler, scaled_size

    rng = random.Random(int(budget * 10 + fixed))
    size = (640, 360)
    k = (full - fixed) / (size[0] * size[1])
    s = ResolutionScaler(budget)
    got = []
    for i in range(30):
        scale = s.choose(size)
        w, h = scaled_size(size, scale) if scale < 1 else size
        ms = (fixed + k * w * h) * rng.uniform(0.95, 1.05)
        s.record(ms, (w, h))
        got.append((ms, scale))
    med = float(np.median([m for m, _ in got[10:]]))
    scales = [sc for _, sc in got[10:]]
    if full <= 0.9 * budget:
        assert min(scales) == 1.0 and med <= budget                # fits: never lower
    elif fixed + k * (size[0] * MIN_SCALE) * (size[1] * MIN_SCALE) > budget:
        assert max(scales) == MIN_SCALE                   # as small as it goes
    else:
        assert abs(med - budget) <= 0.1 * budget, (med, scales)


def test_a_relit_frame_encodes_only_its_change_into_the_offscreen_target(gl_ctx):
    """Dragging a short-range light: the offscreen target is encoded again only where the
    relit light changed the image, and holds what a whole encode would, bit for bit."""
    r = Renderer(gl_ctx)
    p = generated_scene(60, area=40.0, ambient=0.2)
    k = bench.drag_light_index(p)
    start = p.lights[k].position
    out = r.offscreen_target(SIZE)
    rects = []
    real = r._passes.encode
    r._passes.encode = lambda *a, **kw: (rects.append(a[6] if len(a) > 6 else None), real(*a, **kw))[1]
    for i in range(1, 8):
        bench.drag_step(p, k, i, start)
        r.draw_edit(p, SIZE, {k})
        r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)
    partial = [x for x in rects if x is not None]
    assert len(partial) >= 4 and all(w * h < SIZE[0] * SIZE[1] for _, _, w, h in partial)
    held = read_rgb8(out)
    r._direct.encoded(None, -1)                       # forget: the whole image encoded again
    r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)
    assert rects[-1] is None and np.array_equal(read_rgb8(out), held)
    r.draw_edit(p, SIZE, set())                       # nothing changed: nothing encoded
    n = len(rects)
    r.encode_to(out, p.encoding, exposure_ev=p.exposure_ev)
    assert len(rects) == n and np.array_equal(read_rgb8(out), held)


def test_a_moving_frame_is_enlarged_from_its_own_8_bits(gl_ctx):
    """Navigating at reduced resolution: the small frame's own 8 bits are filtered up into
    the full-size target (no float encode pass), close to what the encode pass's upscale
    gives (filtered in encoded values rather than linear ones: a moving view only)."""
    r = Renderer(gl_ctx)
    p = generated_scene(40, area=30.0)
    full, small = (160, 96), (80, 48)
    out = r.offscreen_target(full)
    r.navigating = True
    passes = []
    real = r._passes.encode
    r._passes.encode = lambda *a, **k: (passes.append(1), real(*a, **k))[1]
    r.draw_edit(p, small, changed=set())
    r.encode_to(out, p.encoding, (0, 0, *full), p.exposure_ev)
    enlarged = read_rgb8(out)
    assert passes == []
    r._direct.holds = None
    r.encode_to(out, p.encoding, (0, 0, *full), p.exposure_ev)
    assert passes == [1]
    diff = np.abs(enlarged.astype(int) - read_rgb8(out).astype(int))
    assert diff.mean() < 1.0 and diff.max() <= 24
