"""Numerical stability at the edges: float32 targets stay finite and in range, and match
the float64 reference within 1 step wherever the reference is smooth."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from lighteditor import reference as ref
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

SIZE = (64, 48)


def log_uniform(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0 ** e)


height = st.one_of(log_uniform(1e-6, 1e4), log_uniform(1e-6, 1e4).map(lambda h: -h), st.just(0.0))
coord = st.floats(-60, 60)
att = st.builds(Attenuation, log_uniform(1e-2, 10), st.floats(0, 1), st.floats(0, 10))
intensity = log_uniform(1e-3, 1e4)
colour = st.tuples(*[st.floats(0, 1)] * 3)


@st.composite
def spot(draw):
    outer = draw(st.floats(0.01, 180))
    inner = outer if draw(st.booleans()) else draw(st.floats(0, outer))
    return SpotLight(color=draw(colour), intensity=draw(intensity),
                     position=(draw(coord), draw(height), draw(coord)),
                     direction=draw(st.tuples(st.floats(-1, 1), st.floats(-1, 0.2), st.floats(-1, 1))
                                    .filter(lambda v: sum(x * x for x in v) > 1e-6)),
                     attenuation=draw(att), inner_cone_deg=inner, outer_cone_deg=outer)


grazing = st.floats(-1e-3, -1e-6).map(lambda y: (1.0, y, 0.3))
light = st.one_of(
    st.builds(PointLight, color=colour, intensity=intensity, attenuation=att,
              position=st.tuples(coord, height, coord)),
    spot(),
    st.builds(DirectionalLight, color=colour, intensity=st.floats(0, 5),
              direction=grazing | st.tuples(st.floats(-1, 1), st.floats(-1, -0.01), st.floats(-1, 1))),
    st.builds(AmbientLight, color=colour, intensity=st.floats(0, 2)),
)


@st.composite
def edge_preset(draw):
    distance = draw(log_uniform(0.5, 1e4))
    elevation = math.radians(draw(st.floats(0.05, 89.9)))      # down to grazing views
    yaw = draw(st.floats(0, 2 * math.pi))
    target = (draw(st.floats(-40, 40)), 0.0, draw(st.floats(-40, 40)))
    eye = (target[0] + distance * math.cos(elevation) * math.sin(yaw), distance * math.sin(elevation),
           target[2] + distance * math.cos(elevation) * math.cos(yaw))
    m = Material(diffuse=draw(colour), specular=draw(colour), shininess=draw(log_uniform(1, 4096)))
    return Preset(scene="plane", camera=Camera(position=eye, target=target, near=1e-3 * distance,
                                                far=4 * distance + 200),
                  material=m, encoding=draw(st.sampled_from(["srgb", "linear"])),
                  background=(0.02, 0.02, 0.03), lights=draw(st.lists(light, min_size=1, max_size=4)))


def peak(preset: Preset) -> float:
    """Largest radiance the model can produce anywhere (no NaN, no overflow above this)."""
    m = preset.material
    k = max(m.diffuse) + max(m.specular)
    total = 0.0
    for x in preset.lights:
        scale = x.intensity * max(x.color)
        if isinstance(x, (PointLight, SpotLight)):
            total += scale * k / x.attenuation.constant
        elif isinstance(x, DirectionalLight):
            total += scale * k
        else:
            total += scale * max(m.diffuse)
    return total


def check(renderer, preset, min_smooth=0.0):
    radiance = renderer.render_float(preset, SIZE)
    assert np.all(np.isfinite(radiance)), "NaN or infinity in the float32 target"
    assert radiance.min() >= 0.0
    assert radiance.max() <= peak(preset) * (1 + 1e-4) + max(preset.background) + 1e-6
    img = renderer.render_image(preset, SIZE)
    expected = ref.render_plane(preset, *SIZE)
    smooth = ref.smooth_mask(preset, *SIZE)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert smooth.mean() >= min_smooth, f"only {smooth.mean():.0%} of the image is checked"
    if smooth.any():
        worst = int(diff[smooth].max())
        assert worst <= 1, f"{worst} steps at {np.argwhere((diff * smooth) == worst)[0]}"


EDGE_CASES = [
    # a light a micrometre above the floor, very bright, with a steep quadratic term
    Preset(scene="plane", camera=Camera(position=(0, 3, 4)),
           lights=[PointLight(color=(1, 1, 1), intensity=1e4, position=(0.1, 1e-6, 0.2),
                              attenuation=Attenuation(1, 1, 10))]),
    # the camera 8 km away zoomed in (0.6 degrees); a hard-edged 180-degree spot
    Preset(scene="plane", camera=Camera(position=(0, 6000, 5000), fov_y_deg=0.6, near=1.0, far=2e4),
           lights=[SpotLight(color=(1, 1, 1), position=(0, 0.5, 0), direction=(0, -1, 0),
                             inner_cone_deg=180, outer_cone_deg=180)]),
    # shininess 4096 head-on, and a light 10 km up
    Preset(scene="plane", camera=Camera(position=(0, 8, 0.5)),
           material=Material(specular=(1, 1, 1), shininess=4096),
           lights=[PointLight(color=(1, 1, 1), intensity=1e4, position=(0, 1e4, 0),
                              attenuation=Attenuation(1, 0, 1e-8)),
                   DirectionalLight(color=(1, 1, 1), direction=(1, -1e-6, 0))]),
]


def test_edge_cases_are_mostly_checked(renderer):
    # the regression cases are not vacuous: most of each image is compared
    for preset in EDGE_CASES:
        renderer.mark_dirty()
        check(renderer, preset, min_smooth=0.2)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@example(preset=EDGE_CASES[0])
@example(preset=EDGE_CASES[1])
@example(preset=EDGE_CASES[2])
@given(preset=edge_preset())
def test_edges_stay_finite_and_exact(renderer, preset):
    renderer.mark_dirty()
    check(renderer, preset)
