"""The shadow cache (lighteditor/gpu/shadow_cache.py): a frame that reuses last frame's
shadow rays is the image that tracing every ray makes, bit for bit, through every kind of
edit; and it does reuse them."""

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
