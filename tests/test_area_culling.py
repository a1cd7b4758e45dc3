"""Culling of the lights with a size (gpu/area_bounds.py): the bound holds against the
reference's integral over the light's surface, lights that cannot reach a piece are dropped
exactly, and a culled frame of many of them stays within the budget while shading fewer."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lighteditor import reference as ref
from lighteditor.gpu.area_bounds import area_lower
from lighteditor.gpu.culling import Culler, _area_up, cull, floor_grid, many_lights
from lighteditor.gpu.frame_setup import area_table
from lighteditor.gpu.one_light_bounds import OneLightBounds
from lighteditor.gpu.renderer import Renderer
from lighteditor.scene.area_lights import DiskLight, RectLight, SphereLight, TubeLight
from lighteditor.scene.lights import Camera, Material, PointLight, Preset, SpotLight

pytestmark = pytest.mark.once       # numerics alike on every Python: .ci/run's first only (conftest.py)

KINDS = ["rect", "disk", "sphere", "tube", "spot"]


def _light(kind: str, rng):
    pos = (rng.uniform(-4, 4), rng.uniform(0.05, 3), rng.uniform(-4, 4))
    d = tuple(rng.normal(size=3))
    colour = tuple(rng.uniform(0.2, 1, 3))
    if kind == "rect":
        return RectLight(position=pos, direction=d, width=rng.uniform(0.1, 3), height=rng.uniform(0.1, 3), color=colour)
    if kind == "disk":
        return DiskLight(position=pos, direction=d, radius=rng.uniform(0.05, 1.5), color=colour)
    if kind == "sphere":
        return SphereLight(position=pos, radius=min(rng.uniform(0.05, 1.0), 0.9 * pos[1]), color=colour)
    if kind == "tube":
        return TubeLight(position=pos, direction=d, length=rng.uniform(0.1, 3), radius=min(rng.uniform(0.02, 0.4), 0.9 * pos[1]),
                         color=colour)
    inner = rng.uniform(0, 80)
    return SpotLight(position=pos, direction=d, radius=min(rng.uniform(0.05, 0.8), 0.9 * pos[1]), color=colour,
                     inner_cone_deg=inner, outer_cone_deg=inner + rng.uniform(1, 60), cone_falloff="smooth")


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), kind=st.sampled_from(KINDS))
def test_bounds_hold_over_sampled_points(seed, kind):
    """Each light's upper bound over a patch is >= what the reference (Gauss-Legendre over the
    light's surface, reference/area_lights.py) gives anywhere on a 7 x 7 grid of the patch."""
    rng = np.random.default_rng(seed)
    light = _light(kind, rng)
    eye = np.array([rng.uniform(-8, 8), rng.uniform(1, 10), rng.uniform(-8, 8)])
    m = Material(diffuse=tuple(rng.uniform(0, 1, 3)), specular=tuple(rng.uniform(0, 1, 3)),
                 shininess=float(rng.choice([1.0, 7.5, 64.0])))
    grid = floor_grid(6.0, 3)
    up = _area_up([light], grid, m.shininess, np.ones(len(grid), bool), m.diffuse, m.specular, eye)[0]
    low = area_lower([light], grid, np.ones(len(grid), bool), m.diffuse)[0]
    preset = Preset(scene="plane", camera=Camera(position=tuple(eye)), material=m, lights=[light])
    for i in range(len(grid)):
        xs = np.linspace(grid.lo[i, 0] + 1e-4, grid.hi[i, 0] - 1e-4, 7)
        zs = np.linspace(grid.lo[i, 2] + 1e-4, grid.hi[i, 2] - 1e-4, 7)
        X, Z = np.meshgrid(xs, zs)
        P = np.stack([X, np.zeros_like(X), Z], -1).reshape(-1, 3)
        c = ref.shade(preset, P, np.tile([0.0, 1.0, 0.0], (len(P), 1)))
        assert c.max() <= up[i] * (1 + 1e-6) + 1e-12, (i, float(c.max()), float(up[i]))
        assert c.min() >= low[i] * (1 - 1e-6) - 1e-12, (i, float(c.min()), float(low[i]))



def test_lights_that_cannot_reach_are_dropped_exactly():
    grid = floor_grid(10.0, 4)
    facing_up = RectLight(position=(0, 1, 0), direction=(0, 1, 0), width=1, height=1)     # one-sided, away
    below = SphereLight(position=(0, -2, 0), radius=0.5)                                   # behind the floor
    near = DiskLight(position=(0, 1, 0), radius=0.5)
    aimed_up = SpotLight(position=(0, 3, 0), direction=(0, 1, 0), radius=0.3, outer_cone_deg=60, inner_cone_deg=50)
    lists = cull([near, facing_up, below, aimed_up], Material(), "srgb", grid, budget=1e-9)
    keep = lists.keep_area                     # the records' order: rect, disk, sphere (the spot is a sphere)
    assert keep.shape == (16, 4)
    assert not keep[:, 0].any(), "a rect facing away from the floor"
    assert keep[:, 1].all(), "the disk above it, with no budget to spare"
    assert not keep[:, 2].any() and not keep[:, 3].any(), "a sphere below the floor, a spot aimed up"


def test_a_far_light_falls_within_half_a_step():
    """Past e + sqrt(Le A (kd + ks) / half a step) a light cannot matter: a small rect at one
    corner of a 100 x 100 floor under an ambient light is on the lists of the pieces near it
    only (a light falling as 1 / d^2 in the dark reaches far: a half step of sRGB near black is
    1.4e-4)."""
    from lighteditor.scene.lights import AmbientLight

    grid = floor_grid(50.0, 16)
    light = RectLight(position=(-45, 0.5, -45), width=0.5, height=0.5, intensity=0.1)
    lists = cull([AmbientLight(intensity=0.2), light], Material(), "srgb", grid)
    near = np.linalg.norm(grid.centre - np.array(light.position), axis=1) < 8
    assert lists.keep_area[near, 0].any()
    assert lists.keep_area[:, 0].sum() < 0.1 * len(grid)


def test_the_area_table_packs_the_shapes_of_each_piece():
    keep = np.array([[1, 1, 0, 1, 1, 0], [0, 0, 1, 0, 0, 1]], bool)        # 2 rects, 1 disk, 2 spheres, 1 tube
    t = area_table(keep, np.array([7, 11]), (2, 1, 2, 1))
    assert t.tolist() == [[7, 2 | (0 << 16), 2 | (0 << 16), 4], [11, 0 | (1 << 16), 0 | (1 << 16), 2]]
    with pytest.raises(ValueError):
        area_table(keep, np.array([0, 0]), (2, 1, 2, 2))


def test_one_light_bounds_are_the_culling_bounds():
    grid = floor_grid(6.0, 4)
    m = Material()
    for kind in KINDS:
        light = _light(kind, np.random.default_rng(3))
        one = OneLightBounds(grid, m, (0.0, 5.0, 5.0)).up(light, "area")
        many = _area_up([light], grid, m.shininess, np.ones(len(grid), bool), m.diffuse, m.specular,
                        np.array([0.0, 5.0, 5.0]))[0]
        assert np.allclose(one, many), kind


def test_lights_with_a_size_count_towards_lists():
    assert not many_lights([PointLight() for _ in range(3)])
    assert many_lights([PointLight() for _ in range(3)] + [RectLight(), TubeLight()])


def _field(n: int, seed: int, ambient: float = 0.1) -> Preset:
    rng = np.random.default_rng(seed)
    lights = []
    for i in range(n):
        x, z = rng.uniform(-40, 40, 2)           # intensities of a few W: a lamp's
        lights.append([RectLight(position=(x, 1.0, z), direction=(0.2, -1, 0), width=1.0, height=0.5, intensity=3.0),
                       DiskLight(position=(x, 0.8, z), radius=0.4, intensity=3.0),
                       SphereLight(position=(x, 0.7, z), radius=0.2, intensity=3.0),
                       TubeLight(position=(x, 0.6, z), direction=(1, 0, 0), length=1.0, radius=0.05, intensity=3.0),
                       SpotLight(position=(x, 1.2, z), direction=(0, -1, 0.2), radius=0.2, intensity=3.0,
                                 outer_cone_deg=60, inner_cone_deg=40)][i % 5])
    from lighteditor.scene.lights import AmbientLight

    return Preset(scene="plane", lights=[AmbientLight(intensity=ambient)] + lights,
                  camera=Camera(position=(0, 30, 34), target=(0, 0, -4)))


def test_a_culled_frame_of_lights_with_a_size_stays_within_the_budget(gl_ctx):
    """Culled against exact: within the budget at every pixel (the exact strategy's area terms
    are the reference's within 1 code: tests/test_area_lights.py); against the reference itself
    at a sample of the pixels (its integral over 30 lights' surfaces at every pixel is minutes)."""
    from lighteditor.reference.encode import encode
    from lighteditor.reference.plane import _hit_plane, pixel_rays

    p = _field(30, 1)
    size = (160, 90)
    r = Renderer(gl_ctx, "culled")
    img = r.render_image(p, size)
    exact = Renderer(gl_ctx, "exact").render_image(p, size)
    assert np.abs(exact.astype(int) - img.astype(int)).max() <= 1
    assert exact.max() > 60, "the lights show"
    assert r.lists is not None and r.lists.keep_area.shape[1] == 30
    counts = r.lists.keep_area.sum(axis=1)
    assert counts[r.visible].mean() < 5, "it skips lights"
    P, ok = _hit_plane(p, pixel_rays(p, *size))
    idx = np.flatnonzero(ok.reshape(-1))[::97]
    lin = ref.shade(p, P.reshape(-1, 3)[idx], np.tile([0.0, 1.0, 0.0], (len(idx), 1)))
    want = np.round(encode(np.clip(lin, 0.0, 1.0), "srgb") * 255.0)
    got = img.reshape(-1, 3)[idx].astype(float)
    assert np.abs(got - want).max() <= 1


def test_culler_rebounds_only_the_light_that_changed(monkeypatch):
    import lighteditor.gpu.culling as culling

    calls = []
    real = culling._area_up
    monkeypatch.setattr(culling, "_area_up", lambda group, *a: calls.append(len(group)) or real(group, *a))
    p = _field(10, 2)
    grid = floor_grid(50.0, 8)
    c = Culler()
    c.cull(p.lights, p.material, "srgb", grid)
    p.lights[3].intensity = 0.5
    c.cull(p.lights, p.material, "srgb", grid)
    assert calls == [10, 1]


def test_light_complexity_counts_the_lights_with_a_size_each_piece_shades(gl_ctx):
    """The heat map counts a piece's list of lights with a size where the renderer culls them."""
    from lighteditor.gpu.complexity import lights_shaded

    p = _field(20, 4)
    r = Renderer(gl_ctx)
    counts = lights_shaded(r, p, (96, 54))
    per_piece = r.lists.counts()
    shown = set(np.unique(counts).astype(int))
    assert shown <= {int(n) + 1 for n in per_piece} | {0}             # a piece's list and the ambient
    assert 1 < counts.mean() < 21 and len(shown) > 3


def test_the_audit_settles_lights_with_a_size_by_their_bounds(gl_ctx):
    """The audit (footprints/footprint.py) draws a light alone only where the bounds cannot
    settle it: a rect facing away from everything is "facing away" undrawn; a spot with a
    radius over the floor is drawn and moves pixels (its bounds are a sphere's, not a spot's)."""
    from lighteditor.footprints.footprint import audit

    p = Preset(scene="plane", lights=[RectLight(position=(0, 1, 0), direction=(0, 1, 0), width=1, height=1),
                                      SpotLight(position=(0, 0.5, 0), direction=(0, -1, 0), radius=0.3, intensity=2.0,
                                                outer_cone_deg=90, inner_cone_deg=60)],
               camera=Camera(position=(0, 6, 6), target=(0, 0, 0)))
    a = audit(Renderer(gl_ctx), p, (64, 36))
    away, spot = a.lights
    assert away.reason.startswith("facing away") and not away.drawn
    assert spot.drawn and spot.pixels > 20 and not spot.reason


def test_the_reach_drawn_is_where_the_bound_falls_under_a_step():
    """View > Light reach for a light with a size: beyond it the culling bound, and so the
    reference, stays under one 8-bit step above black; the gizmo draws it as three circles."""
    from lighteditor.editor.gizmos import build_lines, light_range
    from lighteditor.scene.attenuation import one_step_linear

    m = Material()
    step = one_step_linear("srgb")
    for light in (RectLight(position=(0, 1, 0), width=1, height=0.5, intensity=3.0),
                  SphereLight(position=(0, 1, 0), radius=0.2, intensity=3.0),
                  SpotLight(position=(0, 1, 0), direction=(0, -1, 0), radius=0.2, intensity=3.0)):
        p = Preset(scene="plane", lights=[light], material=m, camera=Camera(position=(0, 1, 30)))
        r = light_range(light, p)
        assert 5 < r < 1e3, (light.type, r)
        for d in (1.001 * r, 2 * r):       # the reference at points that far, on every side it lights
            P = np.array([[d, 1.0, 0.0], [0.0, 1.0 - d, 0.0], [0.0, 1.0, d]])
            N = -(P - np.array(light.position)) / d
            assert ref.shade(p, P, N).max() < step
        lines = build_lines(p, None, {"ranges": True, "icons": False, "cones": False})
        radii = np.linalg.norm(lines[:, :3] + np.asarray(p.camera.position) - np.array(light.position), axis=1)
        assert (np.abs(radii - r) < 1e-3 * r).sum() >= 3 * 48
