"""The shadow cache (lighteditor/gpu/shadow_cache.py): a model's shadow rays in their own
pass, kept while nothing they depend on changes. Its frames are the image that tracing
every ray in the Phong pass makes, bit for bit, through every kind of edit; it traces again
exactly when it must (a casting light moved, the view changed, a casting light newly on a
piece's list) and otherwise not at all."""

from __future__ import annotations

import numpy as np
import pytest

from lighteditor.gpu.renderer import Renderer
from lighteditor.io.preset_files import load
from lighteditor.io.resources import shipped_presets
from lighteditor.scene.lights import PointLight

SIZE = (160, 90)


def _edits(p):
    """(label, edit) pairs applied one after the other, each followed by a frame."""
    caster = next(i for i, x in enumerate(p.lights) if getattr(x, "cast_shadows", False))
    other = next((i for i, x in enumerate(p.lights) if i != caster and x.type != "ambient"), caster)

    def move(i, dx):
        def f(q):
            x = q.lights[i]
            if hasattr(x, "position"):
                x.position = (x.position[0] + dx, x.position[1], x.position[2])
            else:
                x.direction = (x.direction[0] + dx, x.direction[1], x.direction[2])
        return f

    def camera(q):
        c = q.camera
        c.position = (c.position[0] + 0.3, c.position[1], c.position[2])

    return [("nothing", lambda q: None),
            ("intensity", lambda q: setattr(q.lights[caster], "intensity", q.lights[caster].intensity * 0.7)),
            ("colour", lambda q: setattr(q.lights[caster], "color", (0.2, 0.9, 0.4))),
            ("material", lambda q: setattr(q.material, "shininess", 7.0)),
            ("move another light", move(other, 0.4)),
            ("move the casting light", move(caster, 0.25)),
            ("camera", camera),
            ("after the camera", lambda q: None),
            ("add a casting light in front", lambda q: q.lights.insert(0, PointLight(
                position=(0.5, 3.0, 1.0), color=(0.6, 0.5, 0.4), cast_shadows=True))),
            ("intensity 0 and back", lambda q: setattr(q.lights[caster + 1], "intensity", 0.0)),
            ("back", lambda q: setattr(q.lights[caster + 1], "intensity", 1.0)),
            ("nothing again", lambda q: None)]


@pytest.mark.parametrize("name", ["three_lights", "spot_stage", "model"])
def test_cached_frames_equal_traced_frames_through_edits(gl_ctx, name, tmp_path):
    if name == "model":
        from test_bench_scenes import model_scenes

        p = model_scenes(900)[0]
    else:
        p = load(next(f for f in shipped_presets() if f.stem == name))
    cached, traced = Renderer(gl_ctx), Renderer(gl_ctx)
    traced.shadow_cache_on = False
    assert np.array_equal(cached.render_image(p, SIZE), traced.render_image(p, SIZE))
    for label, edit in _edits(p):
        edit(p)
        cached.mark_dirty()
        traced.mark_dirty()
        a, b = cached.render_image(p, SIZE), traced.render_image(p, SIZE)
        assert np.array_equal(a, b), f"{name}: after {label}: {np.abs(a.astype(int) - b.astype(int)).max()} off"
    # only a model's hierarchy is worth caching; the built-in scenes' analytic tests are cheaper
    assert cached._shadow_cache.hits >= (6 if name == "model" else 0) and traced._shadow_cache.hits == 0
    if name != "model":
        assert cached._shadow_cache.hits == 0


def test_a_resize_a_jitter_and_navigation_do_not_reuse(gl_ctx):
    from test_bench_scenes import model_scenes

    p = model_scenes(600)[0]
    r = Renderer(gl_ctx)
    r.render_image(p, SIZE)
    r.render_image(p, (120, 80))
    assert r._shadow_cache.hits == 0                     # another size: nothing valid
    r.render_image(p, (120, 80), samples=4)              # jittered passes: not cached
    r.render_image(p, (120, 80))
    assert r._shadow_cache.hits == 1
    r.navigating = True
    r.render_image(p, (120, 80))
    r.navigating = False
    assert r._shadow_cache.hits == 1
    plain = Renderer(gl_ctx)
    plain.shadow_cache_on = False
    assert np.array_equal(r.render_image(p, (120, 80)), plain.render_image(p, (120, 80)))


def _pair(gl_ctx):
    cached, traced = Renderer(gl_ctx), Renderer(gl_ctx)
    traced.shadow_cache_on = False
    return cached, traced


def _same(cached, traced, p, label):
    cached.mark_dirty()
    traced.mark_dirty()
    a, b = cached.render_image(p, SIZE), traced.render_image(p, SIZE)
    assert np.array_equal(a, b), f"after {label}: {np.abs(a.astype(int) - b.astype(int)).max()} off"


def test_only_what_shadows_depend_on_traces_again(gl_ctx):
    from test_bench_scenes import model_scenes

    p = model_scenes(600)[0]
    cached, traced = _pair(gl_ctx)
    sc = cached._shadow_cache
    _same(cached, traced, p, "the first frame")
    assert (sc.traces, sc.hits) == (1, 0)
    lamp = next(x for x in p.lights if x.name == "lamp")
    for label, edit in [("colour", lambda: setattr(lamp, "color", (0.3, 0.8, 0.2))),
                        ("intensity", lambda: setattr(lamp, "intensity", 2.0)),
                        ("material", lambda: setattr(p.material, "diffuse", (0.3, 0.3, 0.9))),
                        ("falloff", lambda: setattr(lamp.attenuation, "quadratic", 0.2))]:
        edit()
        _same(cached, traced, p, label)
    assert (sc.traces, sc.hits) == (1, 4), "edits that no shadow depends on traced again"
    lamp.position = (lamp.position[0], lamp.position[1] + 0.5, lamp.position[2])
    _same(cached, traced, p, "the lamp moved")
    assert sc.traces == 2
    p.camera.position = (3.0, 3.2, 4.9)
    _same(cached, traced, p, "the camera moved")
    assert sc.traces == 3


def test_a_casting_light_new_on_a_piece_is_traced_there(gl_ctx):
    # many short-range lights over a model on its ground: the lists are culled per ground
    # cell, and raising a casting light's intensity puts it on cells whose pixels never
    # traced its rays; its rays are unchanged (same place), so only those pixels need them
    from lighteditor.scene.lights import Attenuation
    from test_bench_scenes import model_scenes

    p = model_scenes(600)[0]
    p.ground = True
    short = Attenuation(1.0, 0.7, 1.8)
    p.lights = [x for x in p.lights if x.type == "ambient"]
    for i in range(12):
        p.lights.append(PointLight(color=(0.4, 0.35, 0.3), position=(-3.0 + 0.55 * i, 0.6, 1.5 - 0.3 * i),
                                   attenuation=short, cast_shadows=i % 4 == 0, name=f"l{i}"))
    cached, traced = _pair(gl_ctx)
    _same(cached, traced, p, "the first frame")
    assert cached.lists is not None, "the lists are not culled: this test needs them"
    caster = p.lights[1]
    before = cached.lists.keep_point[:, 0].sum()
    caster.intensity = 40.0
    _same(cached, traced, p, "a casting light brightened")
    assert cached.lists.keep_point[:, 0].sum() > before, "the light reaches no new piece"
    assert cached._shadow_cache.traces == 2
    p.lights[2].intensity = 0.5                       # a light that casts none: nothing to trace
    _same(cached, traced, p, "another light dimmed")
    assert cached._shadow_cache.traces == 2


def test_more_casting_lights_than_bits_trace_in_the_phong_pass(gl_ctx):
    from lighteditor.gpu.packing import CACHE_BITS
    from test_bench_scenes import model_scenes

    p = model_scenes(600)[0]
    for i in range(CACHE_BITS - 1):                   # with the lamp and the sun: one too many
        p.lights.append(PointLight(color=(0.02, 0.02, 0.02), position=(0.2 * i - 3.0, 3.0, 1.0), cast_shadows=True))
    cached, traced = _pair(gl_ctx)
    _same(cached, traced, p, "33 casting lights")
    assert cached._shadow_cache.traces == 0
    p.lights.pop()
    _same(cached, traced, p, "32 casting lights")
    assert cached._shadow_cache.traces == 1
