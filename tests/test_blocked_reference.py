"""The blocked float64 reference (lighteditor/reference/blocked.py) against the per-light
loop it replaced (tests/oracle_reference.py): the same numbers to float64 rounding on
random scenes, whatever the block sizes, and the same discontinuity mask."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import oracle_reference as oracle
from test_model_specular import folder, write  # noqa: F401 - the fixture: a model with its own ks and Ns
from lighteditor import reference as ref
from lighteditor.reference import blocked
from lighteditor.reference.plane import _discontinuities
from lighteditor.scene.lights import (AmbientLight, Attenuation, Camera, DirectionalLight, Material, PointLight,
                                      Preset, SpotLight)

SIZE = (48, 32)


@st.composite
def scenes(draw):
    rng = np.random.default_rng(draw(st.integers(0, 2**31)))
    n = draw(st.integers(1, 40))
    lights = [AmbientLight(color=(0.03, 0.03, 0.03))]
    for i in range(n):
        kind = rng.choice(["point", "spot", "directional"], p=[0.45, 0.45, 0.1])
        c = tuple(rng.uniform(0, 1.5, 3))
        pos = (rng.uniform(-6, 6), rng.choice([rng.uniform(0.0, 3.0), 0.0, 2e-6]), rng.uniform(-6, 6))
        att = Attenuation(rng.uniform(0.2, 1.5), rng.uniform(0, 0.5), rng.uniform(0, 0.3))
        r = float(rng.uniform(1, 8)) if rng.random() < 0.3 else None
        enabled = rng.random() > 0.1
        if kind == "point":
            lights.append(PointLight(color=c, position=pos, attenuation=att, range=r, enabled=enabled))
        elif kind == "spot":
            inner = float(rng.uniform(0, 90))
            outer = inner if rng.random() < 0.3 else float(min(180.0, inner + rng.uniform(0.5, 60)))
            lights.append(SpotLight(color=c, position=pos, attenuation=att, range=r, enabled=enabled,
                                    direction=(rng.uniform(-1, 1), -1.0, rng.uniform(-1, 1)),
                                    inner_cone_deg=inner, outer_cone_deg=max(outer, 0.01)))
        else:
            lights.append(DirectionalLight(color=c, direction=(rng.uniform(-1, 1), -1.0, rng.uniform(-1, 1)),
                                           enabled=enabled))
    shininess = draw(st.sampled_from([0.5, 1.0, 8.0, 64.0]))
    scene = draw(st.sampled_from(["plane", "showcase"]))
    return Preset(scene=scene, camera=Camera(position=(0.5, 7.0, 9.0), target=(0, 0, 0)),
                  material=Material(diffuse=(0.7, 0.6, 0.5), specular=(0.4, 0.4, 0.4), shininess=shininess),
                  lights=lights)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(preset=scenes(), lights=st.sampled_from([1, 7, 128]), pixels=st.sampled_from([5, 300, 2048]))
def test_blocked_sum_equals_the_per_light_loop(preset, lights, pixels):
    geom = ref.Geometry.of(preset)
    hits = ref.primary_hits(preset, geom, *SIZE)
    old, old_bits = oracle.shade_scene(preset, hits, None)
    saved = blocked.LIGHTS, blocked.PIXELS
    blocked.LIGHTS, blocked.PIXELS = lights, pixels
    try:
        new, new_bits = ref.shade_scene(preset, hits, None)
    finally:
        blocked.LIGHTS, blocked.PIXELS = saved
    scale = max(1.0, float(np.abs(old).max()))
    assert np.abs(new - old).max() <= 1e-12 * scale * len(preset.lights)
    P = np.where((hits.obj >= 0)[..., None], hits.P, 0.0)
    N = np.where((hits.obj >= 0)[..., None], hits.N, [0.0, 1.0, 0.0])
    assert np.array_equal(_discontinuities(preset, P, N), oracle._discontinuities(preset, P, N))


def test_casting_lights_and_shadows_are_unchanged():
    p = Preset(scene="showcase", camera=Camera(position=(0, 6, 12), target=(0, 0.5, 0)),
               lights=[AmbientLight(color=(0.05, 0.05, 0.05)),
                       PointLight(color=(1, 0.8, 0.6), position=(2, 3, 1), cast_shadows=True),
                       SpotLight(color=(0.4, 0.6, 1), position=(-2, 5, -1), direction=(0.3, -1, 0.1),
                                 cast_shadows=True),
                       PointLight(color=(0.3, 0.3, 0.3), position=(-3, 1, 2))])
    geom = ref.Geometry.of(p)
    hits = ref.primary_hits(p, geom, *SIZE)
    old, old_bits = oracle.shade_scene(p, hits, geom)
    new, new_bits = ref.shade_scene(p, hits, geom)
    assert np.abs(new - old).max() <= 1e-13
    assert len(new_bits) == len(old_bits) == 2 and all(np.array_equal(a, b) for a, b in zip(new_bits, old_bits))


@pytest.mark.parametrize("model", ["s.obj", "pbr.glb"])
def test_model_colours_per_pixel_go_through_the_blocks(folder, model):
    """kd, ks and the exponent per pixel (a model's own materials) reach the blocked sum."""
    preset = write(folder, model)
    geom = ref.Geometry.of(preset)
    hits = ref.primary_hits(preset, geom, *SIZE)
    assert hits.ks is not None and hits.shininess is not None
    old, _ = oracle.shade_scene(preset, hits, None)
    new, _ = ref.shade_scene(preset, hits, None)
    assert np.abs(new - old).max() <= 1e-13 * max(1.0, float(np.abs(old).max()))


def test_progress_counts_every_block():
    seen = []
    P = np.random.default_rng(1).uniform(-5, 5, (5000, 3))
    P[:, 1] = 0.0
    N = np.tile([0.0, 1.0, 0.0], (5000, 1))
    V = np.tile([0.0, 0.6, 0.8], (5000, 1))
    lights = [PointLight(position=(i * 0.1, 1.0, 0.0)) for i in range(300)]
    blocked.direct_sum(lights, P, N, V, (0.8,) * 3, (0.5,) * 3, 32.0, progress=lambda d, t: seen.append((d, t)))
    total = math.ceil(5000 / blocked.PIXELS) * math.ceil(300 / blocked.LIGHTS)
    assert seen[-1] == (total, total) and len(seen) == total


def test_the_near_light_rule_on_a_light_that_touches_a_surface():
    p = Preset(scene="plane", camera=Camera(position=(0.5, 7.0, 9.0), target=(0, 0, 0)),
               lights=[PointLight(color=(1, 1, 1), position=(0, 0, 0))])
    hits = ref.primary_hits(p, ref.Geometry.of(p), *SIZE)
    at = tuple(hits.P[10, 20])
    p.lights = [PointLight(color=(1, 0.5, 0.2), position=at, attenuation=Attenuation(0.5, 0.3, 0.2)),
                SpotLight(color=(0.2, 0.5, 1), position=tuple(hits.P[20, 30]), direction=(0, -1, 0.2),
                          inner_cone_deg=10, outer_cone_deg=40)]
    old, _ = oracle.shade_scene(p, hits, None)
    new, _ = ref.shade_scene(p, hits, None)
    assert np.abs(new - old).max() <= 1e-13 * float(np.abs(old).max())
    assert old[10, 20, 0] >= 1.0 / 0.5 * 0.7               # att = 1 / Kc there, L = N


def test_a_long_reference_shows_a_progress_bar_and_a_short_one_does_not(capsys, monkeypatch):
    """The bar is tqdm's (lighteditor/progress.py): silent for a quick reference, then the
    blocks done, the label, and a line ended at 100 %."""
    import io

    import lighteditor as le
    from lighteditor import progress as bar
    from lighteditor.bench import generated_scene

    p = generated_scene(300, (7, 13), area=20.0, seed=3)
    quiet = io.StringIO()
    ref.render_scene(p, 64, 36, progress=bar.ProgressBar(stream=quiet))          # well under 2 s
    assert quiet.getvalue() == ""
    shown = io.StringIO()
    ref.render_scene(p, 64, 36, progress=bar.ProgressBar("ref", stream=shown, delay=0.0))
    text = shown.getvalue()
    assert "blocks" in text and "ref" in text and text.endswith("\n")
    last = text.rstrip().split("\r")[-1]
    assert "100%" in last and "#" * 10 in last                                  # ends full
    total = last.split("/")[1].split(" ")[0]
    assert last.split("|")[2].strip().startswith(f"{total}/{total}")
    monkeypatch.setattr(bar, "DELAY", 0.0)
    le.render_reference(p, (64, 36), samples=1, progress=True)
    assert "blocks" in capsys.readouterr().err
    le.render_reference(p, (64, 36), samples=1)
    assert capsys.readouterr().err == ""
