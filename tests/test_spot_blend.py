"""Blender's spot blend (issue 41, item 3): a spot's ``cone_falloff`` "smooth" is Cycles'
smoothstep over the cosine, drawn within a code of the float64 reference (exact and culled,
with shadows), the seed design refuses it, and it goes through glTF (Blender's convention) and
USD (softness as Blender's blend) both ways."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.bench import generated_scene
from lighteditor.gpu.renderer import Renderer, RenderError
from lighteditor.io.gltf.cones import BLENDER_GENERATOR
from lighteditor.io.gltf.lights import export_lights, import_lights
from lighteditor.io.preset_files import load
from lighteditor.io.resources import shipped_presets
from lighteditor.scene.lighting import blend_of_cone, inner_of_blend
from lighteditor.scene.lights import Camera, Material, Preset, SpotLight


def cycles_spot(cos_theta, size_deg: float, blend: float) -> np.ndarray:
    """Cycles 4.x spot_light_attenuation, written from its definition: smoothstep(0, 1,
    (cos - cos(size/2)) / ((1 - cos(size/2)) blend))."""
    ch = math.cos(math.radians(size_deg) / 2)
    t = np.clip((np.asarray(cos_theta) - ch) / ((1 - ch) * blend), 0.0, 1.0)
    return t * t * (3 - 2 * t)


@pytest.mark.parametrize("size, blend", [(60.0, 0.15), (45.0, 1.0), (120.0, 0.5), (10.0, 0.02), (170.0, 0.9)])
def test_the_reference_is_cycles_curve(size, blend):
    inner = inner_of_blend(size, blend)
    assert blend_of_cone(inner, size) == pytest.approx(blend, abs=1e-12)
    c = np.cos(np.radians(np.linspace(0.0, size / 2 * 1.1, 4001)))
    ours = ref.spot_factor(c, inner, size, "smooth")
    assert np.abs(ours - cycles_spot(c, size, blend)).max() < 1e-12
    linear = ref.spot_factor(c, inner, size, "linear")
    assert np.abs(ours - linear).max() > 0.09            # the curve matters: up to 0.096 at t = 0.21


def _stage(falloff: str) -> Preset:
    p = load(next(x for x in shipped_presets() if x.name == "spot_stage.json"))
    for x in p.lights:
        if isinstance(x, SpotLight):
            x.cone_falloff = falloff
    return p


@pytest.mark.parametrize("strategy", ["exact", "culled"])
def test_smooth_spots_with_shadows_within_a_code(gl_ctx, strategy):
    p = _stage("smooth")
    size = (320, 180)
    img = Renderer(gl_ctx, strategy).render_image(p, size)
    expected = ref.render_scene(p, *size)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=2)
    assert diff[expected.reliable].max() <= 1
    linear = Renderer(gl_ctx, strategy).render_image(_stage("linear"), size)
    assert np.abs(linear.astype(int) - img.astype(int)).max() >= 10     # the image without it is off


def test_culling_keeps_its_bound_on_many_smooth_spots(gl_ctx):
    p = generated_scene(150, (7, 13, 20), area=20.0, seed=5)
    spots = [x for x in p.lights if isinstance(x, SpotLight)]
    assert len(spots) > 50
    for x in spots:
        x.cone_falloff = "smooth"
    r = Renderer(gl_ctx, "culled")
    size = (320, 180)
    img = r.render_image(p, size)
    assert r.lists is not None and r.lists.counts().mean() < len(p.lights) / 4      # it culls
    expected = ref.render_scene(p, *size)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=2)
    assert diff[expected.reliable].max() <= 1


def test_the_seed_design_refuses_a_smooth_edge(gl_ctx):
    with pytest.raises(RenderError, match="smooth .Blender. cone edge; the seed design draws its linear one only"):
        Renderer(gl_ctx, "seed").render_image(_stage("smooth"), (64, 36))


def _one_spot(falloff: str) -> Preset:
    return Preset(scene="plane", camera=Camera(position=(0, 6, 6), target=(0, 0, 0)), material=Material(),
                  lights=[SpotLight(name="key", position=(0, 4, 0), direction=(0, -1, 0), inner_cone_deg=40.0,
                                    outer_cone_deg=60.0, cone_falloff=falloff)])


def test_gltf_writes_a_smooth_spot_as_blender_does_and_reads_it_back(tmp_path):
    p = _one_spot("smooth")
    path = tmp_path / "spot.gltf"
    export_lights(p.lights, path)
    doc = json.loads(path.read_text())
    spot = doc["extensions"]["KHR_lights_punctual"]["lights"][0]["spot"]
    blend = blend_of_cone(40.0, 60.0)
    assert spot["outerConeAngle"] == pytest.approx(math.radians(30))
    assert spot["innerConeAngle"] == pytest.approx(math.radians(30) * (1 - blend))   # Blender's convention
    back, _ = import_lights(path)
    assert back[0].cone_falloff == "smooth" and back[0].inner_cone_deg == pytest.approx(40.0)   # extras: exact
    # the same file as Blender would write it (its generator, no extras of ours): Blender's blend
    defn = doc["extensions"]["KHR_lights_punctual"]["lights"][0]
    del defn["extras"]
    doc["asset"]["generator"] = BLENDER_GENERATOR + " v4.5.51"
    path.write_text(json.dumps(doc))
    back, msgs = import_lights(path)
    assert back[0].cone_falloff == "smooth" and back[0].inner_cone_deg == pytest.approx(40.0, abs=1e-6)
    assert any("Blender's blend" in m for m in msgs)
    doc["asset"]["generator"] = "some other tool"                   # anyone else's: the linear edge
    path.write_text(json.dumps(doc))
    back, _ = import_lights(path)
    assert back[0].cone_falloff == "linear"
    assert back[0].inner_cone_deg == pytest.approx(60.0 * (1 - blend))


def test_usd_softness_is_blenders_blend_both_ways(tmp_path):
    pytest.importorskip("pxr")
    from pxr import Usd, UsdLux

    from lighteditor.api import import_usd
    from lighteditor.io.usd.layer import write_usd_lights

    p = _one_spot("smooth")
    out = tmp_path / "lights.usda"
    write_usd_lights(p, out)
    stage = Usd.Stage.Open(str(out))
    prim = next(x for x in stage.Traverse() if x.IsA(UsdLux.SphereLight))
    shaping = UsdLux.ShapingAPI(prim)
    assert shaping.GetShapingConeAngleAttr().Get() == pytest.approx(30.0)
    assert shaping.GetShapingConeSoftnessAttr().Get() == pytest.approx(blend_of_cone(40.0, 60.0), rel=1e-6)
    prim.SetCustomData({})                        # as Blender or anyone else would have it: no extras
    stage.GetRootLayer().Save()
    with pytest.warns(UserWarning):
        back = import_usd(out)
    assert back.lights[0].cone_falloff == "smooth"
    assert back.lights[0].inner_cone_deg == pytest.approx(40.0, abs=1e-4)
