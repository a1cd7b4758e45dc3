"""Photometry against glTF: the conventions, the export fit, and our picture against an
independent KHR viewer (lighteditor.reference.khr_viewer.khr_plane_image, the spec's recommended formulas)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from lighteditor.io import photometry as interop
from lighteditor.io.gltf.lights import export_lights, import_lights, to_gltf
from lighteditor.io.photometry import IMPORT_KC, fit_light
from lighteditor.reference.khr_viewer import plane_comparison
from lighteditor.scene.lights import Attenuation, DirectionalLight, PointLight, SpotLight

SIZE = (240, 135)
INV_SQ = Attenuation(IMPORT_KC, 0.0, 1.0)

# plane scenes: (name, lights, largest difference in 8-bit steps allowed)
SCENES = {
    "directional": ([DirectionalLight(intensity=0.8, direction=(-0.3, -1.0, -0.2))], 1),
    "inverse-square point": ([PointLight(intensity=8.0, color=(1.0, 0.7, 0.4), position=(0.5, 3.0, 1.0),
                                         attenuation=INV_SQ)], 1),
    "inverse-square spot": ([SpotLight(intensity=30.0, position=(-1.0, 5.0, 0.0), direction=(0.2, -1.0, 0.1),
                                       attenuation=INV_SQ, inner_cone_deg=0.0, outer_cone_deg=60.0)], None),
    "inverse-square point, range 6": ([PointLight(intensity=8.0, position=(0.0, 2.0, 0.0), attenuation=INV_SQ,
                                                  range=6.0)], None),
    "Ogre 32 point, intensity 2, 7 above": ([PointLight(intensity=2.0, position=(0.0, 7.0, 0.0),
                                                        attenuation=Attenuation.ogre(32))], None),
    "Ogre 13 spot": ([SpotLight(intensity=3.0, position=(1.0, 3.0, 0.0), direction=(0.0, -1.0, -0.3),
                                attenuation=Attenuation.ogre(13), inner_cone_deg=30.0, outer_cone_deg=50.0)], None),
    "Ogre 50 point, 1.5 above (three_lights)": ([PointLight(color=(1, 0.6, 0.2), position=(2.0, 1.5, 1.0))], None),
}


def test_conventions():
    assert interop.to_gltf_intensity(1.0) == pytest.approx(math.pi)
    assert interop.from_gltf_intensity(math.pi) == pytest.approx(1.0)
    f = fit_light(PointLight(intensity=2.0, attenuation=INV_SQ, range=5.0))
    assert f.exact and f.intensity == pytest.approx(2 * math.pi) and f.range == 5.0
    f = fit_light(PointLight(intensity=2.0, attenuation=Attenuation(0.0, 0.0, 0.5)))
    assert f.exact and f.intensity == pytest.approx(4 * math.pi) and f.range is None and f.max_steps == 0
    f = fit_light(PointLight(intensity=2.0, attenuation=Attenuation.ogre(32)))
    assert not f.exact and f.method == "fit" and f.rms_steps < 12
    # the example: Ogre 32, intensity 2, a floor 7 units below was 28 times too dark;
    # the fit puts a KHR viewer within 10 % of our brightness there
    ours = 2.0 * Attenuation.ogre(32).at(7.0)
    theirs = interop.from_gltf_intensity(f.intensity) * interop.khr_falloff(7.0, f.range)
    assert theirs == pytest.approx(ours, rel=0.1)
    assert interop.cone_difference(20, 40) == pytest.approx(0.25, abs=1e-3)
    assert interop.cone_difference(40, 40) <= 1.0     # a hard edge: glTF's is 0.001 wide in cos


def test_import_then_export_is_the_file_again(tmp_path):
    doc = {"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_lights_punctual"], "scene": 0,
           "scenes": [{"nodes": [0, 1]}],
           "nodes": [{"name": "a", "translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
                     {"name": "b", "translation": [0, 4, 0], "rotation": [-math.sqrt(0.5), 0, 0, math.sqrt(0.5)],
                      "extensions": {"KHR_lights_punctual": {"light": 1}}}],
           "extensions": {"KHR_lights_punctual": {"lights": [
               {"type": "point", "intensity": 40.0, "range": 9.0, "color": [1, 0.5, 0.2]},
               {"type": "spot", "intensity": 100.0, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.5}}]}}}
    f = tmp_path / "in.gltf"
    f.write_text(json.dumps(doc))
    lights, _ = import_lights(f)
    again = json.loads(to_gltf(lights).gltf_to_json())["extensions"]["KHR_lights_punctual"]["lights"]
    for a, b in zip(doc["extensions"]["KHR_lights_punctual"]["lights"], again):
        assert b["intensity"] == pytest.approx(a["intensity"], rel=1e-12)
        assert b.get("range") == a.get("range")
        if "spot" in a:
            assert b["spot"]["outerConeAngle"] == pytest.approx(a["spot"]["outerConeAngle"])
            assert b["spot"]["innerConeAngle"] == pytest.approx(a["spot"]["innerConeAngle"])


@pytest.mark.parametrize("name", list(SCENES))
def test_khr_viewer_against_our_picture(renderer, name):
    """Our GPU image of the plane (diffuse only) against the KHR viewer's of the exported file:
    exact (1 step) for inverse-square lights without a range, the squared cone edge (a quarter
    of the light) for such a spot; for fitted Ogre lights the figures are measured and kept
    in docs/interop.md (the inverse square cannot show Kc's plateau near the light), and here
    the fit's report must be honest: its rms no smaller than a tenth of the image's mean."""
    from lighteditor.scene.lights import Camera, Material, Preset

    lights, bound = SCENES[name]
    preset = Preset(scene="plane", camera=Camera(position=(0.0, 6.0, 12.0)),
                    material=Material(diffuse=(0.8, 0.8, 0.8), specular=(0.0, 0.0, 0.0)),
                    background=(0.0, 0.0, 0.0), lights=list(lights))
    image = renderer.render_image(preset, SIZE)
    worst, p99, mean, _ = plane_comparison(lights, SIZE, image=image)
    fits = [fit_light(x) for x in lights]
    print(f"{name}: max {worst:.0f}, 99th percentile {p99:.0f}, mean {mean:.2f} steps; "
          + "; ".join(f.describe() for f in fits))
    if bound is not None:
        assert worst <= bound
    elif all(f.exact for f in fits):
        assert worst <= 0.25 * 255 + 1 if any(isinstance(x, SpotLight) for x in lights) else worst <= 40
    else:
        assert mean <= 40 and max(f.rms_steps for f in fits) >= 0.1 * mean


def test_export_writes_the_fit(tmp_path):
    light = PointLight(name="lamp", intensity=2.0, position=(0, 7, 0), attenuation=Attenuation.ogre(32))
    doc = json.loads(export_lights([light], tmp_path / "l.gltf").read_text())
    d = doc["extensions"]["KHR_lights_punctual"]["lights"][0]
    f = fit_light(light)
    assert d["intensity"] == pytest.approx(f.intensity) and d.get("range") == f.range
    assert d["extras"]["lighteditor"]["attenuation"]["quadratic"] == 0.07     # our exact light travels too
    assert import_lights(tmp_path / "l.gltf")[0] == [light]
