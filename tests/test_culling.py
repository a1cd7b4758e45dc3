"""Error-bounded culling: the bounds hold, and the image stays within the budget."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lighteditor import reference as ref
from lighteditor.bench import generated_scene
from lighteditor.gpu.culling import Culler, Pieces, _bounds, cull, floor_grid, live_lights
from lighteditor.gpu.renderer import Renderer
from lighteditor.io.preset_files import load
from lighteditor.io.resources import data_dir
from lighteditor.scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    Material,
    PointLight,
    Preset,
    SpotLight,
)


def max_error(renderer, preset, size):
    img = renderer.render_image(preset, size)
    expected = ref.render_plane(preset, *size)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=2)
    return int(diff[expected.reliable].max())


def test_default_budget_keeps_every_pixel_within_one_step(gl_ctx):
    p = load(data_dir("presets") / "hundred_short.json")
    r = Renderer(gl_ctx)                         # culled is the default
    assert r.strategy == "culled"
    assert max_error(r, p, (320, 180)) <= 1
    counts = r.lists.counts()
    assert counts[counts > 0].mean() < 0.6 * len(p.lights)   # and it does skip lights


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(8, 40), seed=st.integers(0, 10_000), budget=st.sampled_from([0.5, 0.9, 2.0, 5.0]),
       ambient=st.sampled_from([0.0, 0.05, 0.3]), rows=st.sampled_from([(7, 13), (13, 20, 32), (50, 100)]),
       encoding=st.sampled_from(["srgb", "linear"]))
def test_measured_error_never_exceeds_budget_plus_rounding(gl_ctx, n, seed, budget, ambient, rows, encoding):
    p = generated_scene(n, rows, area=30.0, ambient=ambient, seed=seed)
    p.encoding = encoding
    p.camera.position = (seed % 7 - 3.0, 25.0, 18.0)
    r = Renderer(gl_ctx, "culled", budget)
    assert max_error(r, p, (128, 72)) <= budget + 1


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), kind=st.sampled_from(["point", "spot"]))
def test_bounds_hold_over_sampled_points(seed, kind):
    """Each light's upper bound over a patch is >= what it gives anywhere on the patch,
    and its lower bound <= (sampled on a 9 x 9 grid of the patch, with the reference)."""
    rng = np.random.default_rng(seed)
    pos = (rng.uniform(-6, 6), rng.uniform(-1, 4), rng.uniform(-6, 6))
    att = Attenuation(rng.uniform(0.2, 2), rng.uniform(0, 1), rng.uniform(0, 2))
    if kind == "point":
        light = PointLight(color=tuple(rng.uniform(0, 1, 3)), position=pos, attenuation=att)
    else:
        inner = rng.uniform(0, 90)
        light = SpotLight(color=tuple(rng.uniform(0, 1, 3)), position=pos, attenuation=att,
                          direction=tuple(rng.normal(size=3)), inner_cone_deg=inner,
                          outer_cone_deg=inner + rng.uniform(0.5, 60))
    eye = np.array([rng.uniform(-8, 8), rng.uniform(1, 10), rng.uniform(-8, 8)])
    m = Material(diffuse=tuple(rng.uniform(0, 1, 3)), specular=tuple(rng.uniform(0, 1, 3)),
                 shininess=float(rng.uniform(1, 200)))
    grid = floor_grid(6.0, 4)
    up, low = _bounds(kind, [light], grid, m, eye, np.ones((1, len(grid)), bool))
    preset = Preset(scene="plane", camera=Camera(position=tuple(eye)), material=m, lights=[light])
    for i in range(len(grid)):
        xs = np.linspace(grid.lo[i, 0] + 1e-4, grid.hi[i, 0] - 1e-4, 9)
        zs = np.linspace(grid.lo[i, 2] + 1e-4, grid.hi[i, 2] - 1e-4, 9)
        X, Z = np.meshgrid(xs, zs)
        P = np.stack([X, np.zeros_like(X), Z], -1).reshape(-1, 3)
        c = ref.shade(preset, P, np.tile([0.0, 1.0, 0.0], (len(P), 1)))
        assert c.max() <= up[0, i] * (1 + 1e-6) + 1e-12
        assert c.min(axis=1).min() >= low[0, i] * (1 - 1e-6) - 1e-12


def test_lights_that_cannot_reach_are_dropped_exactly():
    grid = floor_grid(10.0, 4)
    below = PointLight(color=(1, 1, 1), position=(0, -1, 0))                  # behind the floor
    away = SpotLight(color=(1, 1, 1), position=(0, 2, 0), direction=(0, 1, 0))  # cone points up
    near = PointLight(color=(1, 1, 1), position=(0, 1, 0))
    lists = cull([near, below], Material(), "srgb", grid, budget=1e-9)
    assert lists.keep_point[:, 0].all() and not lists.keep_point[:, 1].any()
    lists = cull([away], Material(), "srgb", grid, budget=1e-9)
    assert not lists.keep_spot.any()


def test_saturated_pieces_drop_everything():
    grid = floor_grid(5.0, 2)
    lights = [AmbientLight(color=(5, 5, 5))] + [PointLight(position=(i, 1, 0)) for i in range(4)]
    assert not cull(lights, Material(), "srgb", grid).keep_point.any()


def test_culler_rebounds_only_what_changed(monkeypatch):
    import lighteditor.gpu.culling as culling

    p = generated_scene(20)
    grid = floor_grid(50.0, 8)
    c = Culler()
    c.cull(p.lights, p.material, p.encoding, grid, eye=p.camera.position)
    calls = []
    real = culling._bounds
    monkeypatch.setattr(culling, "_bounds", lambda kind, group, *a: calls.append(len(group)) or real(kind, group, *a))
    p.lights[3].intensity *= 1.5
    c.cull(p.lights, p.material, p.encoding, grid, eye=p.camera.position)
    assert calls == [1]                       # only the edited light was bounded again
    calls.clear()
    c.cull(p.lights, p.material, p.encoding, grid, eye=(0.0, 10.0, 10.0))   # the camera moved
    assert sum(calls) == 20


def test_nothing_recomputed_when_nothing_changed(gl_ctx):
    p = generated_scene(20)
    r = Renderer(gl_ctx)
    r.render_image(p, (64, 36))
    culls, packs = r.stats.culls, r.stats.packs
    r.render_image(p, (64, 36))
    assert (r.stats.culls, r.stats.packs) == (culls, packs)


@pytest.mark.parametrize("strategy", ["seed", "exact", "culled"])
def test_exact_strategies_match_reference(gl_ctx, strategy):
    p = generated_scene(24, (7, 13, 20), area=20.0, ambient=0.05, seed=5)
    assert max_error(Renderer(gl_ctx, strategy), p, (160, 90)) <= 1


def test_windowed_is_the_inexact_fast_end(gl_ctx):
    p = generated_scene(40, (7, 13, 20), area=20.0, seed=6)
    r = Renderer(gl_ctx, "windowed")
    assert max_error(r, p, (160, 90)) > 1          # it cuts light off: visibly inexact
    assert np.all(np.isfinite(r.render_float(p, (160, 90))))


def test_seed_design_refuses_too_many_lights(gl_ctx):
    from lighteditor.gpu.renderer import RenderError
    from lighteditor.gpu.seed import SeedRenderer

    most = SeedRenderer.max_lights(gl_ctx)
    p = generated_scene(most + 1)
    with pytest.raises(RenderError, match=f"{most + 1} lights: the seed design holds at most {most}"):
        Renderer(gl_ctx, "seed").render_image(p, (32, 18))


def test_light_complexity_counts_the_lights_each_pixel_shades(gl_ctx):
    """The heat-map program writes how many lights its loops run over at each pixel: the
    length of the piece's lists after culling (plus the directional lights), every light
    where the renderer does not cull; 0 on the background."""
    from lighteditor.gpu.complexity import lights_shaded
    from lighteditor.scene.lights import AmbientLight, DirectionalLight

    p = generated_scene(40, (7,), area=40.0, seed=8)
    p.lights.append(DirectionalLight(direction=(0.2, -1.0, 0.1), color=(0.1, 0.1, 0.1)))
    p.lights.append(AmbientLight(color=(0.02, 0.02, 0.02)))         # counted as the audit counts it
    r = Renderer(gl_ctx)
    counts = lights_shaded(r, p, (96, 54))
    assert not r.heatmap                                            # put back
    assert np.array_equal(counts, np.round(counts))                 # whole lights
    per_piece = r.lists.counts()
    shown = set(np.unique(counts).astype(int))
    assert shown <= {int(n) + 2 for n in per_piece} | {0}           # a piece's list, the sun, the ambient
    assert 1 < counts.mean() < len(p.lights) and len(shown) > 3     # culled: far fewer than all, and uneven
    exact = lights_shaded(Renderer(gl_ctx, "exact"), p, (96, 54))
    assert set(np.unique(exact)) <= {0.0, float(len(p.lights))}     # every light everywhere
    assert (exact == len(p.lights)).mean() > 0.5


def test_one_more_light_does_not_recompile(gl_ctx):
    r = Renderer(gl_ctx)
    p = generated_scene(20)
    r.render_image(p, (32, 18))
    n = r.stats.compiles
    for extra in range(3, 12):                # 23..31 positional lights: all in bucket 16/16
        p.lights.append(PointLight(position=(extra, 1, 0), name=f"x{extra}"))
        r.mark_dirty()
        r.render_image(p, (32, 18))
    assert r.stats.compiles <= n + 1


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_one_light_bounds_are_the_culling_bounds(seed):
    # relighting's OneLightBounds re-states _bounds for one light (for speed): they must agree
    import random

    from lighteditor.gpu.one_light_bounds import OneLightBounds
    from lighteditor.scene.lights import SpotLight

    rng = random.Random(seed)
    pieces = floor_grid(20.0, 16)
    material = Material(diffuse=(0.7, 0.5, 0.3), specular=(0.4, 0.4, 0.6), shininess=rng.choice([1.0, 32.0, 400.0]))
    eye = (rng.uniform(-10, 10), rng.uniform(2, 15), rng.uniform(-10, 10))
    one = OneLightBounds(pieces, material, eye)
    flat = np.any(pieces.normal != 0, axis=1)[None]
    for _ in range(20):
        pos = (rng.uniform(-15, 15), rng.uniform(-1, 6), rng.uniform(-15, 15))
        att = Attenuation(1.0, rng.uniform(0, 0.7), rng.uniform(0, 1.8))
        rng_ = rng.choice([None, rng.uniform(0.5, 20)])
        if rng.random() < 0.5:
            light = PointLight(color=(1.0, 0.8, 0.6), position=pos, attenuation=att, range=rng_)
        else:
            inner = rng.uniform(0, 90)
            light = SpotLight(color=(0.6, 0.8, 1.0), intensity=2.0, position=pos, attenuation=att, range=rng_,
                              direction=(rng.uniform(-1, 1), -1.0, rng.uniform(-1, 1)), inner_cone_deg=inner,
                              outer_cone_deg=inner + rng.choice([0.0, 20.0]))
        want = _bounds(light.type, [light], pieces, material, np.asarray(eye), flat)[0][0]
        np.testing.assert_allclose(one.up(light, light.type), want, rtol=1e-12, atol=1e-300)


def test_navigating_lists_ignore_the_camera_and_stay_within_budget(gl_ctx):
    """While the view moves the renderer bounds lights without the camera (looser, fixed):
    the image is still within the budget of the reference, and moving re-bounds nothing."""
    from lighteditor.gpu import culling

    from lighteditor.io.resources import shipped_presets

    p = load([f for f in shipped_presets() if f.stem == "hundred_short"][0])
    r = Renderer(gl_ctx)
    r.navigating = True
    img = r.render_image(p, (160, 90))
    expected = ref.render_scene(p, 160, 90)
    assert np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)[expected.reliable].max() <= 1
    calls = []
    real = culling._bounds
    culling._bounds = lambda *a, **k: calls.append(1) or real(*a, **k)
    try:
        p.camera.position = (p.camera.position[0] + 0.5, p.camera.position[1], p.camera.position[2])
        r.render_image(p, (160, 90))
    finally:
        culling._bounds = real
    assert calls == []


def test_leaving_navigation_culls_again_for_the_same_view(gl_ctx):
    """The lists bounded without the camera are not kept once the view is at rest, even
    when nothing else changed (no mark_dirty needed)."""
    from lighteditor.io.resources import shipped_presets

    p = load([f for f in shipped_presets() if f.stem == "hundred_short"][0])
    r = Renderer(gl_ctx)
    r.navigating = True
    moving = r.render_image(p, (160, 90))
    culls = r.stats.culls
    r.navigating = False
    still = r.render_image(p, (160, 90))
    assert r.stats.culls == culls + 1
    assert np.array_equal(still, Renderer(gl_ctx).render_image(p, (160, 90)))
    assert moving.shape == still.shape


def test_a_camera_move_while_navigating_packs_nothing_again(gl_ctx):
    """Moving the view with nothing else edited (draw_edit with changed=set()): no re-pack,
    no re-cull, no relighter's deep framebuffer; an edited light re-packs; at rest the
    image is the exact one again."""
    from lighteditor.bench.orbit import orbit_step
    from lighteditor.io.resources import shipped_presets

    p = load([f for f in shipped_presets() if f.stem == "hundred_short"][0])
    r = Renderer(gl_ctx)
    r.navigating = True
    r.draw_edit(p, (160, 90), changed=None)
    packs, culls, rebuilds = r.stats.packs, r.stats.culls, r.stats.rebuilds
    for _ in range(4):
        orbit_step(p, 5.0)
        r.draw_edit(p, (160, 90), changed=set())
    assert (r.stats.packs, r.stats.culls, r.stats.rebuilds) == (packs, culls, rebuilds)
    p.lights[3].position = (p.lights[3].position[0] + 0.3, p.lights[3].position[1], p.lights[3].position[2])
    r.draw_edit(p, (160, 90), changed={3})
    assert r.stats.packs == packs + 1
    r.navigating = False
    r.draw_edit(p, (160, 90), changed=set())
    from lighteditor.gpu.renderer import read_rgb8

    out = r.offscreen_target((160, 90))
    r.encode_to(out, p.encoding)
    assert np.array_equal(read_rgb8(out), Renderer(gl_ctx).render_image(p, (160, 90)))
