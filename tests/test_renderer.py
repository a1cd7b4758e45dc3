"""GPU image of the plane scene against the float64 reference (llvmpipe headless)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from lighteditor import reference as ref
from lighteditor.gpu.renderer import RenderError
from lighteditor.io.preset_files import load
from lighteditor.io.resources import shipped_presets
from lighteditor.scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    Material,
    PointLight,
    Preset,
    SpotLight,
)
from lighteditor.scene.presets import PresetError, loads, preset_from_dict, preset_to_dict

SIZE = (160, 96)


def check_against_reference(renderer, preset: Preset, size=SIZE, tolerance=1, min_reliable=0.5) -> int:
    """Assert GPU == reference within ``tolerance`` steps on reliable pixels; return max."""
    img = renderer.render_image(preset, size)
    radiance = renderer.render_float(preset, size)
    assert np.all(np.isfinite(radiance)), "NaN or infinity in the float32 target"
    expected = ref.render_plane(preset, *size)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    mask = expected.reliable
    assert mask.mean() >= min_reliable, "test scene mostly unreliable"
    if not mask.any():
        return 0
    worst = int(diff[mask].max())
    assert worst <= tolerance, f"max error {worst} steps at {np.argwhere(diff * mask == worst)[0]}"
    return worst


def plane(*lights, encoding="srgb", eye=(0.0, 6.0, 12.0), target=(0.0, 0.0, 0.0), material=None):
    return Preset(scene="plane", camera=Camera(position=eye, target=target), encoding=encoding,
                  material=material or Material(), background=(0.02, 0.03, 0.04), lights=list(lights))


ONE_OF_EACH = {
    "ambient": AmbientLight(color=(0.3, 0.2, 0.1)),
    "directional": DirectionalLight(color=(0.7, 0.6, 0.5), direction=(-0.3, -1.0, -0.2)),
    "point": PointLight(color=(1.0, 0.7, 0.3), position=(1.0, 1.2, 2.0)),
    "spot": SpotLight(color=(0.4, 0.7, 1.0), intensity=2.0, position=(-1.0, 4.0, 0.0),
                      direction=(0.2, -1.0, 0.1), inner_cone_deg=20, outer_cone_deg=40),
}


@pytest.mark.parametrize("encoding", ["srgb", "linear"])
@pytest.mark.parametrize("kind", list(ONE_OF_EACH))
def test_each_light_type_matches_reference(renderer, kind, encoding):
    check_against_reference(renderer, plane(ONE_OF_EACH[kind], encoding=encoding))


@pytest.mark.parametrize("encoding", ["srgb", "linear"])
def test_example_preset_matches_reference(renderer, example_doc, encoding):
    example_doc["output"]["encoding"] = encoding
    check_against_reference(renderer, loads(json.dumps(example_doc)), size=(320, 180))


@pytest.mark.parametrize("name", ["ogre_rows"])
def test_shipped_plane_presets_match_reference(renderer, name):
    p = [load(f) for f in shipped_presets() if f.stem == name][0]
    assert p.scene == "plane"
    check_against_reference(renderer, p, size=(320, 180))


def test_light_on_the_surface(renderer):
    # point and spot exactly on the plane: L = N, att = 1/Kc at the light, finite everywhere
    pt = PointLight(color=(1, 1, 1), position=(0.0, 0.0, 0.0), attenuation=Attenuation(1, 0.7, 1.8))
    sp = SpotLight(color=(1, 0.5, 0.2), position=(2.0, 0.0, 1.0), direction=(0, -1, 0))
    check_against_reference(renderer, plane(pt, sp))


def test_lights_below_the_surface_are_dark(renderer):
    p = plane(PointLight(color=(1, 1, 1), position=(0, -0.5, 0)),
              SpotLight(color=(1, 1, 1), position=(0, -2, 0), direction=(0, 1, 0)))
    img = renderer.render_image(p, SIZE)
    expected = ref.render_plane(p, *SIZE)
    covered = expected.covered
    assert np.all(img[covered] == ref.to_8bit(ref.encode(np.zeros(3), "srgb")))
    check_against_reference(renderer, p)


@pytest.mark.parametrize("cone", [(30.0, 30.0), (0.0, 0.5), (0.0, 180.0), (180.0, 180.0), (90.0, 90.0)])
def test_spot_cone_extremes_hard_edges(renderer, cone):
    s = SpotLight(color=(1, 1, 1), position=(0.0, 3.0, 0.0), direction=(0.1, -1.0, 0.0),
                  attenuation=Attenuation(1, 0.09, 0.032), inner_cone_deg=cone[0], outer_cone_deg=cone[1])
    check_against_reference(renderer, plane(s, eye=(0.0, 10.0, 6.0)))


@pytest.mark.parametrize("shininess", [1.0, 4096.0, 0.01])
def test_shininess_extremes(renderer, shininess):
    m = Material(diffuse=(0.5, 0.5, 0.5), specular=(1, 1, 1), shininess=shininess)
    p = plane(PointLight(color=(1, 1, 1), position=(0.0, 1.0, 3.0)),
              DirectionalLight(color=(0.5, 0.5, 0.5), direction=(0, -1, 1)), material=m)
    check_against_reference(renderer, p)


def test_grazing_light_and_view(renderer):
    p = plane(DirectionalLight(color=(1, 1, 1), direction=(1.0, -1e-4, 0.0)),
              PointLight(color=(1, 1, 1), position=(-30.0, 0.01, 0.0)),
              eye=(0.0, 0.3, 20.0), target=(0.0, 0.0, -30.0))
    check_against_reference(renderer, p)


def test_bright_lights_clamp_without_nan(renderer):
    p = plane(PointLight(color=(1, 1, 1), intensity=1e4, position=(0, 0.5, 0)))
    check_against_reference(renderer, p)


vec = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
    lambda v: sum(x * x for x in v) > 1e-3)
colour = st.tuples(*[st.floats(0, 1)] * 3)
att = st.sampled_from([(1, 0.7, 1.8), (1, 0.22, 0.2), (1, 0.09, 0.032), (1, 0.014, 0.0007)]).map(
    lambda c: Attenuation(*c)) | st.builds(Attenuation, st.floats(0.2, 3), st.floats(0, 1), st.floats(0, 2))
pos = st.tuples(st.floats(-8, 8), st.floats(-1, 6), st.floats(-8, 8))


@st.composite
def spot(draw):
    outer = draw(st.floats(1, 180))
    # soft edges at least 2 degrees wide, or hard (inner == outer)
    inner = outer if draw(st.booleans()) and outer < 170 else draw(st.floats(0, max(0.0, outer - 2)))
    return SpotLight(color=draw(colour), intensity=draw(st.floats(0, 3)), position=draw(pos),
                     direction=draw(vec), attenuation=draw(att), inner_cone_deg=inner,
                     outer_cone_deg=outer, enabled=draw(st.booleans() | st.just(True)))


light = st.one_of(
    st.builds(AmbientLight, color=colour, intensity=st.floats(0, 0.3)),
    st.builds(DirectionalLight, color=colour, intensity=st.floats(0, 2), direction=vec),
    st.builds(PointLight, color=colour, intensity=st.floats(0, 3), position=pos, attenuation=att),
    spot(),
)


@st.composite
def random_preset(draw):
    eye = (draw(st.floats(-10, 10)), draw(st.floats(1, 15)), draw(st.floats(-10, 10)))
    target = (draw(st.floats(-3, 3)), 0.0, draw(st.floats(-3, 3)))
    m = Material(diffuse=draw(colour), specular=draw(colour), shininess=draw(st.floats(1, 512)))
    p = Preset(scene="plane", camera=Camera(position=eye, target=target, fov_y_deg=draw(st.floats(20, 90))),
               material=m, encoding=draw(st.sampled_from(["srgb", "linear"])),
               background=draw(colour), lights=draw(st.lists(light, min_size=1, max_size=6)))
    try:                                   # only presets a file could hold (e.g. up not along the view)
        preset_from_dict(preset_to_dict(p))
    except PresetError:
        assume(False)
    return p


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(random_preset())
def test_random_presets_match_reference(renderer, preset):
    renderer.mark_dirty()
    # light grazing the whole plane (N.L = 0 everywhere) leaves nothing to compare
    check_against_reference(renderer, preset, size=(96, 64), min_reliable=0.0)


def test_programs_cached_by_bucketed_counts(gl_ctx):
    from lighteditor.gpu.renderer import Renderer

    r = Renderer(gl_ctx)
    p = plane(*[PointLight(position=(i, 1, 0)) for i in range(3)])
    r.render_image(p, SIZE)
    assert r.stats.compiles == 1 and r.stats.program_keys == [(0, 4, 0)]
    p.lights.append(PointLight(position=(0, 1, 3)))      # 4 lights: same bucket
    r.mark_dirty()
    r.render_image(p, SIZE)
    assert r.stats.compiles == 1
    p.lights.append(DirectionalLight())                   # a new type: one more program
    r.mark_dirty()
    r.render_image(p, SIZE)
    assert r.stats.compiles == 2 and r.stats.program_keys[-1] == (1, 4, 0)


def test_nothing_repacked_when_nothing_changed(gl_ctx):
    from lighteditor.gpu.renderer import Renderer

    r = Renderer(gl_ctx)
    p = plane(ONE_OF_EACH["point"], ONE_OF_EACH["spot"])
    first = r.render_image(p, SIZE)
    packs, uploads = r.stats.packs, r.stats.uploads
    again = r.render_image(p, SIZE)
    assert (r.stats.packs, r.stats.uploads) == (packs, uploads)
    assert np.array_equal(first, again)
    p.lights[0].color = (0.0, 1.0, 0.0)
    r.mark_dirty()
    changed = r.render_image(p, SIZE)
    assert r.stats.packs == packs + 1
    assert not np.array_equal(first, changed)


def test_disabled_and_black_lights_are_not_uploaded(renderer):
    from lighteditor.gpu.packing import pack

    lights = [PointLight(enabled=False), PointLight(color=(0, 0, 0)), PointLight(intensity=0),
              PointLight(), AmbientLight(color=(0.1, 0.1, 0.1)), AmbientLight(color=(0.2, 0, 0))]
    packed = pack(lights)
    assert packed.counts == {"directional": 0, "point": 1, "spot": 0, "area": 0, "area_kinds": 0, "area_spec": True}
    assert np.allclose(packed.ambient, [0.3, 0.1, 0.1])


def test_lights_beyond_the_uniform_block_cap_render_from_textures(gl_ctx):
    from lighteditor.gpu.renderer import Renderer

    for strategy in ("exact", "culled"):
        r = Renderer(gl_ctx, strategy)
        n = r.max_lights("spot") + 1
        p = plane(*[SpotLight(color=(0.001, 0.001, 0.001), position=(0.01 * i - 5, 1, 0)) for i in range(n)])
        check_against_reference(r, p)
        assert r.light_textures


def test_showcase_renders_all_shipped_presets(renderer):
    for f in shipped_presets():
        p = load(f)
        renderer.mark_dirty()
        img = renderer.render_image(p, (128, 72))
        assert img.shape == (72, 128, 3)
        assert img.std() > 2, f"{f.name} renders flat"
        assert np.all(np.isfinite(renderer.render_float(p, (128, 72))))


def test_any_size(renderer):
    p = plane(ONE_OF_EACH["directional"])
    for size in ((1, 1), (7, 300), (333, 17)):
        assert renderer.render_image(p, size).shape == (size[1], size[0], 3)


def test_a_new_preset_repacks_even_at_a_reused_address(gl_ctx):
    """A fresh preset object is never confused with a freed one that had the same id."""
    from lighteditor.gpu.renderer import Renderer

    r = Renderer(gl_ctx)
    seen = []
    for colour in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)):
        img = r.render_image(plane(DirectionalLight(color=colour, direction=(0, -1, 0))), (8, 8))
        seen.append(tuple(img[4, 4]))
    assert len(set(seen)) == 3
