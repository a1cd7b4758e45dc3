"""Blender as the peer: our glTF lights into Blender, out again with export_lights=True, and
back into ours. Blender runs in its own process and venv (the ``bpy`` package, 4.5 for
Python 3.11): ``$LIGHTEDITOR_BPY_PYTHON``, else ``.ci/bpy-venv/bin/python`` (.ci/run
installs it). Skips, saying why, where neither has bpy."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lighteditor.io.gltf.lights import export_fits, export_lights, import_lights
from lighteditor.io.photometry import IMPORT_KC, from_gltf_intensity
from lighteditor.scene.lighting import blend_of_cone
from lighteditor.scene.lights import Attenuation, DirectionalLight, PointLight, SpotLight

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = Path(__file__).resolve().parent / "blender" / "roundtrip.py"
WATTS_TO_LUMENS = 683.0          # Blender's io_scene_gltf2 (PBR_WATTS_TO_LUMENS)


def _bpy_python() -> str:
    exe = os.environ.get("LIGHTEDITOR_BPY_PYTHON") or str(ROOT / ".ci" / "bpy-venv" / "bin" / "python")
    if exe == "none":
        pytest.skip("Blender tests off for this run (LIGHTEDITOR_BPY_PYTHON=none: .ci/run runs them once, "
                    "under the first Python)")
    if not Path(exe).exists():
        pytest.skip(f"no Blender Python: {exe} is missing (.ci/run installs bpy 4.5 into .ci/bpy-venv)")
    r = subprocess.run([exe, "-c", "import bpy; print(bpy.app.version_string)"], capture_output=True, text=True,
                       timeout=300)
    if "4." not in r.stdout:
        pytest.skip(f"{exe} cannot import bpy: {(r.stderr or r.stdout).strip()[-300:]}")
    return exe


LIGHTS = [
    DirectionalLight(name="sun", color=(1.0, 0.9, 0.8), intensity=0.7, direction=(-0.3, -1.0, -0.2)),
    PointLight(name="bulb", color=(1.0, 0.6, 0.2), intensity=2.0, position=(2.0, 1.5, 1.0),
               attenuation=Attenuation(IMPORT_KC, 0.0, 1.0)),
    SpotLight(name="spot", color=(0.3, 0.6, 1.0), intensity=5.0, position=(-2.0, 5.0, -1.0),
              direction=(0.3, -1.0, 0.1), attenuation=Attenuation(IMPORT_KC, 0.0, 1.0), range=12.0,
              inner_cone_deg=25.0, outer_cone_deg=40.0),
    SpotLight(name="ogre", intensity=2.0, position=(1.0, 7.0, 3.0), direction=(0.0, -1.0, 0.2),
              attenuation=Attenuation(1.0, 0.14, 0.07), inner_cone_deg=10.0, outer_cone_deg=60.0),
    SpotLight(name="blended", intensity=3.0, position=(0.0, 4.0, 2.0), direction=(0.1, -1.0, 0.0),
              attenuation=Attenuation(IMPORT_KC, 0.0, 1.0), inner_cone_deg=50.0, outer_cone_deg=70.0,
              cone_falloff="smooth"),
]


def blender_blend(light) -> float:
    """The spot blend Blender should hold for our spot: a smooth edge's own (cosines), a linear
    one's 1 - inner / outer (Blender's glTF importer)."""
    if light.cone_falloff == "smooth":
        co, ci = (math.cos(math.radians(a) / 2) for a in (light.outer_cone_deg, light.inner_cone_deg))
        return (ci - co) / (1 - co)
    return 1 - light.inner_cone_deg / light.outer_cone_deg


def _z_up(v) -> np.ndarray:
    """glTF's Y-up (x, y, z) as Blender's Z-up: (x, -z, y)."""
    return np.array([v[0], -v[2], v[1]], dtype=np.float64)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


@pytest.fixture(scope="module")
def blender(tmp_path_factory):
    exe = _bpy_python()
    folder = tmp_path_factory.mktemp("blender")
    ours, theirs = folder / "ours.gltf", folder / "blender.gltf"
    export_lights(LIGHTS, ours)
    r = subprocess.run([exe, str(SCRIPT), str(ours), str(theirs)], capture_output=True, text=True, timeout=600)
    lines = r.stdout.splitlines()
    # Blender's Python may crash on exit after finishing: judge by what it printed
    assert "DONE" in lines, f"Blender did not finish (exit {r.returncode}): {r.stderr[-2000:]}"
    seen = json.loads(next(x for x in lines if x.startswith("LIGHTS "))[7:])
    return seen, theirs


def test_lights_stand_and_point_in_blender_as_here(blender):
    seen, _ = blender
    fits = dict(zip([x.name for x in LIGHTS], export_fits(LIGHTS)))
    assert sorted(seen) == sorted(x.name for x in LIGHTS)
    for light in LIGHTS:
        b = seen[light.name]
        assert b["type"] == {"directional": "SUN", "point": "POINT", "spot": "SPOT"}[light.type]
        assert np.allclose(b["color"], light.color, atol=1e-6)
        if light.type != "directional":
            assert np.allclose(b["location"], _z_up(light.position), atol=1e-5), light.name
            # Blender's point and spot power in W over the whole sphere: cd * 4 pi / 683
            assert b["energy"] == pytest.approx(fits[light.name].intensity * 4 * math.pi / WATTS_TO_LUMENS, rel=1e-5)
        else:
            assert b["energy"] == pytest.approx(fits[light.name].intensity / WATTS_TO_LUMENS, rel=1e-5)   # lux
        if light.type != "point":
            assert np.allclose(b["direction"], _z_up(_unit(light.direction)), atol=1e-5), light.name
        if light.type == "spot":
            assert b["spot_size"] == pytest.approx(math.radians(light.outer_cone_deg), rel=1e-6)
            assert b["spot_blend"] == pytest.approx(blender_blend(light), rel=1e-5)


def test_round_trip_through_blender(blender):
    _, theirs = blender
    doc = json.loads(theirs.read_text())
    assert all("extras" not in d for d in doc["extensions"]["KHR_lights_punctual"]["lights"])
    back, messages = import_lights(theirs)           # from the glTF fields alone
    by_name = {x.name: x for x in back}
    fits = dict(zip([x.name for x in LIGHTS], export_fits(LIGHTS)))
    for light in LIGHTS:
        got = by_name[light.name]
        assert got.type == light.type
        assert np.allclose(got.color, light.color, atol=1e-6)
        # what we wrote, through Blender's watts and back: our intensity for inverse-square
        # lights; for the Ogre light the glTF intensity of its fit, over pi
        want = light.intensity if fits[light.name].exact else from_gltf_intensity(fits[light.name].intensity)
        assert got.intensity == pytest.approx(want, rel=1e-5), light.name
        if light.type != "directional":
            assert np.allclose(got.position, light.position, atol=1e-5)
            assert got.attenuation == Attenuation(IMPORT_KC, 0.0, 1.0)
        if light.type != "point":
            assert np.allclose(got.direction, _unit(light.direction), atol=1e-5)
        if light.type == "spot":
            # Blender's file: its smooth edge with the blend it held (a smooth spot of ours exactly)
            assert got.cone_falloff == "smooth"
            assert got.outer_cone_deg == pytest.approx(light.outer_cone_deg, rel=1e-5)
            assert blend_of_cone(got.inner_cone_deg, got.outer_cone_deg) == pytest.approx(blender_blend(light), rel=1e-5)
            if light.cone_falloff == "smooth":
                assert got.inner_cone_deg == pytest.approx(light.inner_cone_deg, rel=1e-5)
            assert got.range is None           # Blender has no range: it does not come back
    assert sum("skipped" in m for m in messages) == 0


if __name__ == "__main__":      # pragma: no cover
    sys.exit(pytest.main([__file__, "-v"]))
