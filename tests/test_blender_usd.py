"""Blender as the USD peer (issue 31): Blender writes a stage (its default scene plus a spot
and a sun, Z up); we open it (camera and lights where Blender put them), edit a light and
write a layer over the stage; Blender imports the layer and finds every mesh and the camera
as in the original, the edited light changed exactly as edited and the others as they
were. And ours -> USD -> Blender -> USD -> ours for every shipped preset. Blender runs in its
own process and venv (tests/test_blender.py's ``_bpy_python``); skips where it has none."""

from __future__ import annotations

import json
import math
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pxr", reason="usd-core is a test extra (pip install '.[test]')")
from test_blender import _bpy_python, blender_blend

from lighteditor.io.usd.layer import write_usd_lights
from lighteditor.io.usd.scene import open_usd_scene
from lighteditor.scene.lights import AmbientLight, DirectionalLight, PointLight, SpotLight

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = Path(__file__).resolve().parent / "blender" / "usd_roundtrip.py"


def blender(*args) -> dict:
    r = subprocess.run([_bpy_python(), str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=600,
                       check=False)
    lines = [x for x in r.stdout.splitlines() if x.startswith("SCENE ")]
    assert lines and "DONE" in r.stdout, (r.stdout[-2000:], r.stderr[-2000:])
    return json.loads(lines[-1][6:])


def flat(record: dict) -> list:
    """A report's numbers in key order (strings as they are), for approx."""
    out = []
    for k in sorted(record):
        v = record[k]
        out += [x for x in v] if isinstance(v, list) else [v]
    return [x for x in out if not isinstance(x, str)] + [x for x in out if isinstance(x, str)]


def ours(v) -> np.ndarray:
    """Blender's Z-up (x, y, z) in ours: (x, z, -y)."""
    return np.array([v[0], v[2], -v[1]], dtype=np.float64)


@pytest.fixture(scope="module")
def stage(tmp_path_factory):
    folder = tmp_path_factory.mktemp("blender_usd")
    path = folder / "scene.usda"
    return path, blender("write", path)


def test_a_blender_stage_opens_where_blender_put_everything(stage):
    path, made = stage
    preset, msgs = open_usd_scene(path)
    cam = made["cameras"]["Camera"]
    assert np.allclose(preset.camera.position, ours(cam["location"]), atol=1e-6)
    fwd = np.subtract(preset.camera.target, preset.camera.position)
    assert np.allclose(fwd / np.linalg.norm(fwd), ours(cam["forward"]), atol=1e-6)
    assert np.allclose(preset.camera.up, ours(cam["up"]), atol=1e-6)
    # Blender's sensor fit AUTO on a landscape frame: its width is the lens's 36 mm
    by = {x.name: x for x in preset.lights}
    assert set(by) == set(made["lights"])
    for name, b in made["lights"].items():
        light = by[name]
        if b["type"] in ("POINT", "SPOT"):
            assert np.allclose(light.position, ours(b["location"]), atol=1e-6)
            # Blender writes P / pi and we read 683 L / (4 pi): 683 P / (4 pi^2), as its glTF
            assert light.intensity == pytest.approx(683.0 * b["energy"] / (4 * math.pi ** 2), rel=1e-6)
        if b["type"] in ("SUN", "SPOT"):
            assert np.allclose(light.direction, ours(b["direction"]), atol=1e-6)
        if b["type"] == "SUN":
            assert light.intensity == pytest.approx(683.0 * b["energy"] / math.pi, rel=1e-6)
        if b["type"] == "SPOT":
            assert light.outer_cone_deg == pytest.approx(math.degrees(b["spot_size"]), rel=1e-6)
            # Blender's blend as Cycles draws it: smoothstep up to cos = co + (1 - co) blend
            co = math.cos(b["spot_size"] / 2)
            full = 2 * math.degrees(math.acos(co + (1 - co) * b["spot_blend"]))
            assert light.cone_falloff == "smooth" and light.inner_cone_deg == pytest.approx(full, rel=1e-6)
    assert any("Z up (turned to Y up)" in m for m in msgs)
    assert preset.exposure_ev == pytest.approx(-math.log2(683.0))      # Blender's picture of it


def test_an_edited_light_goes_back_to_blender_as_a_layer(stage, tmp_path):
    path, _ = stage
    preset, _ = open_usd_scene(path)
    by = {x.name: x for x in preset.lights}
    spot = by["Spot"]
    spot.intensity *= 2.0
    spot.position = (1.0, 3.0, -2.0)                       # Blender: (1, 2, 3)
    out = tmp_path / "lights.usda"
    write_usd_lights(preset, out, into=path)
    orig = blender("read", path)
    back = blender("read", out)
    assert back["meshes"].keys() == orig["meshes"].keys()
    for name, m in orig["meshes"].items():
        assert flat(back["meshes"][name]) == pytest.approx(flat(m))
    for name, c in orig["cameras"].items():
        assert flat(back["cameras"][name]) == pytest.approx(flat(c))
    assert back["lights"].keys() == orig["lights"].keys()
    for name, b in orig["lights"].items():
        got = back["lights"][name]
        if name == "Spot":
            assert got["energy"] == pytest.approx(2.0 * b["energy"], rel=1e-6)
            assert np.allclose(got["location"], (1.0, 2.0, 3.0), atol=1e-6)
            assert np.allclose(got["direction"], b["direction"], atol=1e-6)
            for k in ("color", "spot_size", "spot_blend"):
                assert got[k] == pytest.approx(b[k], rel=1e-6)
        else:
            assert flat(got) == pytest.approx(flat(b)), name


def _usd_terms(light) -> dict:
    """What UsdLux (and so Blender) carries of a light: intensity, colour, place, direction, cone."""
    out = {"intensity": [light.intensity], "color": list(light.color)}
    if isinstance(light, (PointLight, SpotLight)):
        out["position"] = list(light.position)
    if isinstance(light, (DirectionalLight, SpotLight)):
        d = np.asarray(light.direction, dtype=np.float64)
        out["direction"] = list(d / np.linalg.norm(d))
    if isinstance(light, SpotLight):         # shaping:cone:angle and softness (Blender's blend)
        out["cone"] = [light.outer_cone_deg / 2, blender_blend(light)]
    return out


# Blender keeps a light's transform as float32 location and Euler angles: its import and
# export move a direction by up to ~1.5e-4 (measured: many_lights.json's spot 44, pointing
# almost straight down), a position by float32 rounding; energies and colours are exact
# to float32.
TOLERANCE = {"intensity": (1e-6, 0.0), "color": (1e-6, 1e-7), "position": (1e-6, 1e-5),
             "direction": (0.0, 5e-4), "cone": (1e-6, 1e-5)}


def test_every_shipped_preset_through_blender_and_back(tmp_path):
    from lighteditor.api import import_usd, load

    for path in sorted((ROOT / "presets").glob("*.json")):
        preset = load(path)
        mine = tmp_path / f"{path.stem}.usda"
        write_usd_lights(preset, mine)
        again = tmp_path / f"{path.stem}_blender.usda"
        blender("again", mine, again)
        with pytest.warns(UserWarning):
            back = import_usd(again)
        want = [x for x in preset.lights if not isinstance(x, AmbientLight)]   # Blender's world: a textured dome
        got = {x.name: x for x in back.lights if not isinstance(x, AmbientLight)}
        assert len(got) == len(want), (path.name, sorted(got))
        for light in want:
            prim = re.sub(r"[^A-Za-z0-9_]", "_", light.name)       # its prim's name (io/usd/layer.py)
            match = [g for g in got.values() if g.name in (prim, light.name)]
            assert match, (path.name, light.name, sorted(got))
            assert match[0].type == light.type, (path.name, light.name)
            a, b = _usd_terms(light), _usd_terms(match[0])
            assert a.keys() == b.keys()
            for k, (rtol, atol) in TOLERANCE.items():
                if k in a:
                    assert np.allclose(a[k], b[k], rtol=rtol, atol=atol), (path.name, light.name, k, a[k], b[k])
