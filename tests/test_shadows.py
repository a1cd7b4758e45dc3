"""Shadows and anti-aliasing: the GPU against the whole-scene float64 reference
(lighteditor.reference.render_scene), on the showcase, the plane and models."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lighteditor import reference as ref
from lighteditor.gpu.renderer import Renderer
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
from lighteditor.scene.presets import PresetError, dumps, loads

SIZE = (160, 96)


def compare(renderer, preset, size=SIZE, samples=1, min_reliable=0.5, shadows=True):
    """Max error in steps over the reference's reliable pixels (asserts within 1)."""
    renderer.shadows = shadows
    try:
        img = renderer.render_image(preset, size, samples=samples)
        radiance = renderer.render_float(preset, size, samples=samples)
    finally:
        renderer.shadows = True
    assert np.all(np.isfinite(radiance)), "NaN or infinity in the float32 target"
    expected = ref.render_scene(preset, *size, samples=samples, shadows=shadows)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    mask = expected.reliable
    assert mask.mean() >= min_reliable, f"only {mask.mean():.0%} of the pixels can be checked"
    worst = int(diff[mask].max())
    assert worst <= 1, f"max error {worst} steps at {np.argwhere((diff * mask) == worst)[0]}"
    return worst, img, expected


def showcase(*lights, eye=(0.0, 6.0, 12.0), target=(0.0, 0.5, 0.0)):
    return Preset(scene="showcase", camera=Camera(position=eye, target=target), lights=list(lights),
                  background=(0.02, 0.03, 0.04))


def casting(light):
    light.cast_shadows = True
    return light


def test_spot_over_the_sphere_draws_its_shadow(renderer):
    spot = casting(SpotLight(color=(1, 1, 1), intensity=3.0, position=(0.0, 6.0, 0.0), direction=(0, -1, 0),
                             inner_cone_deg=50, outer_cone_deg=70))
    p = showcase(AmbientLight(color=(0.02, 0.02, 0.02)), spot, eye=(0.0, 9.0, 6.0), target=(0, 0, 0))
    _, img, expected = compare(renderer, p)
    renderer.shadows = False
    try:
        lit = renderer.render_image(p, SIZE)
    finally:
        renderer.shadows = True
    # a floor point just beside the sphere's contact point, hidden from the spot by it
    hits = ref.primary_hits(p, ref.Geometry.of(p), *SIZE)
    under = (hits.obj == 0) & (np.hypot(hits.P[..., 0], hits.P[..., 2]) < 0.9)
    assert under.sum() > 5
    assert img[under].max() < lit[under].min(), "the floor under the sphere is lit as if it were not there"


def test_lamp_behind_a_box_is_hidden(renderer):
    # the box at (-3, 0.75, -1), size 1.5; the lamp low behind it, the camera in front
    lamp = casting(PointLight(color=(1, 0.8, 0.6), intensity=2.0, position=(-3.0, 0.5, -2.5),
                              attenuation=Attenuation(1, 0.09, 0.032)))
    p = showcase(AmbientLight(color=(0.03, 0.03, 0.03)), lamp, eye=(-3.0, 1.5, 6.0), target=(-3.0, 0.5, 0.0))
    compare(renderer, p)


@pytest.mark.parametrize("name", ["three_lights", "spot_stage"])
def test_shipped_showcase_presets_match_reference(renderer, name):
    p = [load(f) for f in shipped_presets() if f.stem == name][0]
    assert any(getattr(x, "cast_shadows", False) for x in p.lights)
    compare(renderer, p, size=(320, 180))


def test_shadows_off_is_the_unshadowed_model(renderer):
    p = [load(f) for f in shipped_presets() if f.stem == "three_lights"][0]
    compare(renderer, p, shadows=False)
    on = renderer.render_image(p, SIZE)
    renderer.shadows = False
    try:
        off = renderer.render_image(p, SIZE)
    finally:
        renderer.shadows = True
    assert (np.abs(on.astype(int) - off.astype(int)).max(axis=-1) > 8).mean() > 0.02


def test_plane_scene_with_shadows_matches(renderer):
    p = Preset(scene="plane", camera=Camera(position=(0, 6, 12)), lights=[
        casting(DirectionalLight(color=(0.5, 0.5, 0.4), direction=(-0.3, -1, -0.2))),
        casting(PointLight(color=(1, 0.6, 0.3), position=(2, 1.5, 1))),
        casting(SpotLight(color=(0.3, 0.6, 1), position=(-2, 5, -1), direction=(0.3, -1, 0.1)))])
    compare(renderer, p)


def test_light_below_the_floor_is_blocked_on_objects(renderer):
    # the floor blocks a light under it from the tops of the boxes and spheres
    lamp = casting(PointLight(color=(1, 1, 1), intensity=5.0, position=(0.0, -3.0, 0.0),
                              attenuation=Attenuation(1, 0.0, 0.01)))
    p = showcase(AmbientLight(color=(0.05, 0.05, 0.05)), lamp)
    _, img, expected = compare(renderer, p)
    dark = ref.to_8bit(ref.encode(np.full(3, 0.05 * 0.8), "srgb"))
    covered = expected.covered & expected.reliable
    assert np.all(np.abs(img[covered].astype(int) - dark.astype(int)) <= 1)


light_pos = st.tuples(st.floats(-6, 6), st.floats(0.3, 7), st.floats(-6, 6))
direction = st.tuples(st.floats(-1, 1), st.floats(-1, -0.05), st.floats(-1, 1))
eye = st.tuples(st.floats(-12, 12), st.floats(0.5, 12), st.floats(-12, 12)).filter(
    lambda e: (max(abs(e[0]), abs(e[2])) > 5.5 or e[1] > 3) and abs(e[0]) + abs(e[2]) > 1.0)


@st.composite
def shadow_scene(draw):
    lights = [AmbientLight(color=(0.03, 0.03, 0.03))]
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["directional", "point", "spot"]))
        colour = draw(st.tuples(*[st.floats(0.2, 1)] * 3))
        if kind == "directional":
            x = DirectionalLight(color=colour, direction=draw(direction))
        elif kind == "point":
            x = PointLight(color=colour, position=draw(light_pos), attenuation=Attenuation.ogre(20))
        else:
            inner = draw(st.floats(0, 60))
            x = SpotLight(color=colour, intensity=2.0, position=draw(light_pos), direction=draw(direction),
                          attenuation=Attenuation.ogre(32), inner_cone_deg=inner,
                          outer_cone_deg=inner + draw(st.sampled_from([0.0, 10.0, 30.0])))
        x.cast_shadows = draw(st.booleans()) or kind == "spot"
        lights.append(x)
    return showcase(*lights, eye=draw(eye), target=(0.0, 0.5, 0.0))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(preset=shadow_scene())
def test_random_showcase_scenes_with_shadows_match(renderer, preset):
    compare(renderer, preset, min_reliable=0.3)


def test_many_casting_lights_culled_within_budget(gl_ctx):
    # culling keeps its proven bound with shadows: a casting light's lower bound is 0
    from lighteditor.bench import generated_scene

    p = generated_scene(40, (7, 13, 20), area=12.0, seed=7)
    p.scene = "showcase"
    p.camera = Camera(position=(0.0, 12.0, 9.0), target=(0.0, 0.0, 0.0))
    for k, x in enumerate(p.lights):
        x.position = (x.position[0], x.position[1] + 2.5, x.position[2])
        x.cast_shadows = k % 2 == 0
    r = Renderer(gl_ctx, "culled")
    compare(r, p, size=(200, 120), min_reliable=0.15)
    assert r.lists is not None and r.lists.counts().max() < 40


# ---- models -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def model_scene(tmp_path_factory):
    trimesh = pytest.importorskip("trimesh")
    folder = tmp_path_factory.mktemp("model")
    ground = trimesh.creation.box(extents=(8, 0.2, 8))
    ground.apply_translation((0, -0.1, 0))
    ball = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    ball.apply_translation((0, 1.0, 0))
    ring = trimesh.creation.torus(major_radius=1.2, minor_radius=0.3, major_sections=24, minor_sections=12)
    ring.apply_translation((2.5, 0.3, 1.0))
    trimesh.util.concatenate([ground, ball, ring]).export(folder / "scene.glb")
    doc = {"format": "lighteditor-preset", "version": 2, "scene": {"model": "scene.glb"},
           "camera": {"position": [5, 5, 7], "target": [0, 0.5, 0]},
           "lights": [{"type": "ambient", "color": [0.05, 0.05, 0.05]},
                      {"type": "point", "color": [1, 0.9, 0.8], "position": [-2, 4, 1], "cast_shadows": True,
                       "attenuation": {"constant": 1, "linear": 0.09, "quadratic": 0.032}},
                      {"type": "directional", "color": [0.4, 0.4, 0.5], "direction": [0.5, -1, -0.3],
                       "cast_shadows": True},
                      {"type": "spot", "color": [0.3, 0.5, 1], "position": [3, 4, 3], "direction": [-0.5, -1, -0.5],
                       "inner_cone_deg": 30, "outer_cone_deg": 50, "cast_shadows": True}]}
    path = folder / "scene.json"
    path.write_text(json.dumps(doc))
    return path


def test_model_shadows_itself_and_matches(renderer, model_scene):
    p = load(model_scene)
    compare(renderer, p, size=(200, 120))
    renderer.shadows = False
    try:
        off = renderer.render_image(p, (200, 120))
    finally:
        renderer.shadows = True
    on = renderer.render_image(p, (200, 120))
    assert (np.abs(on.astype(int) - off.astype(int)).max(axis=-1) > 10).mean() > 0.02


def test_model_shadow_data_built_once(gl_ctx, model_scene):
    r = Renderer(gl_ctx)
    p = load(model_scene)
    for k in range(4):                       # dragging a light does not rebuild the hierarchy
        p.lights[1].position = (-2.0 + 0.1 * k, 4.0, 1.0)
        r.mark_dirty()
        r.render_image(p, (64, 48))
    assert r.stats.shadow_builds == 1


def test_model_anti_aliased_matches(renderer, model_scene):
    compare(renderer, load(model_scene), size=(120, 72), samples=4)


# ---- anti-aliasing ------------------------------------------------------------------------
@pytest.mark.parametrize("samples", [2, 4, 5])
def test_anti_aliased_image_matches_averaged_reference(renderer, samples):
    p = [load(f) for f in shipped_presets() if f.stem == "three_lights"][0]
    _, img, expected = compare(renderer, p, samples=samples, min_reliable=0.8)
    # the outlines are compared too: the reliable pixels include them
    ident = ref.primary_hits(p, ref.Geometry.of(p), *SIZE).obj
    outline = ref._edges(ident[..., None])
    assert (outline & expected.reliable).sum() > 50


def test_one_sample_is_the_exact_image(renderer):
    p = [load(f) for f in shipped_presets() if f.stem == "three_lights"][0]
    one = renderer.render_image(p, SIZE, samples=1)
    assert np.array_equal(one, renderer.render_image(p, SIZE))
    four = renderer.render_image(p, SIZE, samples=4)
    assert not np.array_equal(one, four)         # outlines are smoothed


def test_anti_aliasing_smooths_outlines(renderer):
    p = showcase(AmbientLight(color=(0.5, 0.5, 0.5)), eye=(0.0, 3.0, 6.0), target=(0.0, 1.0, 0.0))
    p.background = (0.0, 0.0, 0.0)
    one = renderer.render_image(p, SIZE, samples=1)
    aa = renderer.render_image(p, SIZE, samples=8)
    levels = lambda img: len(np.unique(img[..., 0]))  # noqa: E731
    assert levels(aa) > levels(one) + 5


# ---- the format -----------------------------------------------------------------------------
def test_cast_shadows_format(example_doc):
    p = loads(json.dumps(example_doc))                       # v1 reads as before
    assert not any(getattr(x, "cast_shadows", False) for x in p.lights)
    example_doc["lights"][2]["cast_shadows"] = True
    with pytest.raises(PresetError, match=r'lights\[2\].cast_shadows: needs "version": 2'):
        loads(json.dumps(example_doc), "a.json")
    example_doc["version"] = 2
    p = loads(json.dumps(example_doc))
    assert p.lights[2].cast_shadows and not p.lights[1].cast_shadows
    assert json.loads(dumps(p))["version"] == 2
    p.lights[2].cast_shadows = False
    assert json.loads(dumps(p))["version"] == 1              # older builds can still read it
    example_doc["lights"][0]["cast_shadows"] = True
    with pytest.raises(PresetError, match=r"a.json: lights\[0\].cast_shadows: ambient lights cast no shadows"):
        loads(json.dumps(example_doc), "a.json")
    example_doc["lights"][0].pop("cast_shadows")
    example_doc["lights"][1]["cast_shadows"] = "yes"
    with pytest.raises(PresetError, match=r"lights\[1\].cast_shadows"):
        loads(json.dumps(example_doc))


# ---- the linear BVH (models over bvh.SAH_LIMIT triangles) --------------------------------
def test_linear_bvh_is_a_valid_hierarchy():
    from lighteditor.bench.model import sphere_glb
    from lighteditor.gpu import bvh
    from lighteditor.io.models import load_mesh

    with tempfile.TemporaryDirectory() as d:
        mesh = load_mesh(sphere_glb(Path(d) / "s.glb", 20_000))
    faces = mesh.indices.reshape(-1, 3).astype(np.int64)
    tree = bvh.build_linear(mesh.positions, faces)
    assert sorted(tree.order.tolist()) == list(range(len(faces)))
    leaves = np.flatnonzero(tree.count > 0)
    cover = np.zeros(len(faces), int)
    for a, n in zip(tree.first[leaves], tree.count[leaves]):
        cover[a:a + n] += 1
    assert (cover == 1).all() and tree.count.max() <= bvh.LEAF and tree.depth <= bvh.MAX_DEPTH
    for node in leaves:
        tri = mesh.positions[faces[tree.order[tree.first[node]:tree.first[node] + tree.count[node]]]].reshape(-1, 3)
        assert (tri >= tree.lo[node]).all() and (tri <= tree.hi[node]).all()
    inner = np.flatnonzero(tree.count == 0)
    for k in (tree.first[inner], tree.first[inner] + 1):
        assert (tree.lo[k] >= tree.lo[inner]).all() and (tree.hi[k] <= tree.hi[inner]).all()


def test_model_shadows_through_the_linear_bvh_match(gl_ctx, model_scene, monkeypatch):
    from lighteditor.gpu import bvh
    from lighteditor.gpu.renderer import Renderer

    monkeypatch.setattr(bvh, "SAH_LIMIT", 0)             # this small model through the linear build
    r = Renderer(gl_ctx)
    compare(r, load(model_scene), size=(120, 72))
    assert r.stats.shadow_builds == 1



def test_model_shadows_through_textures_match(gl_ctx, model_scene, monkeypatch):
    # the GL 3.3 path: the hierarchy in float textures instead of shader storage buffers
    from lighteditor.gpu import shadows as shadows_mod
    from lighteditor.gpu.programs import BVH_BUFFERS, BVH_TEXTURES
    from lighteditor.gpu.renderer import Renderer

    p = load(model_scene)
    kinds = []
    for use in (True, False):
        monkeypatch.setattr(shadows_mod, "USE_BUFFERS", use)
        r = Renderer(gl_ctx)
        compare(r, p, size=(120, 72))
        kinds.append(r.scene_parts(p).shadow_tex[2])
    assert kinds == [BVH_BUFFERS if gl_ctx.version_code >= 430 else BVH_TEXTURES, BVH_TEXTURES]
