"""glTF KHR_lights_punctual: exact round trip, and lights made elsewhere."""

import json
import math

import numpy as np
import pytest

from lighteditor.cli import main
from lighteditor.io.gltf.lights import (
    GltfError,
    export_lights,
    import_lights,
    nearest_ogre,
    quaternion_from_minus_z,
)
from lighteditor.io.preset_files import load
from lighteditor.io.resources import shipped_presets


@pytest.mark.parametrize("suffix", [".gltf", ".glb"])
@pytest.mark.parametrize("preset", shipped_presets(), ids=lambda p: p.stem)
def test_round_trip_is_exact(tmp_path, preset, suffix):
    p = load(preset)
    p.lights[-1].enabled = False
    p.lights[0].temperature_k = 3200.0
    out = export_lights(p.lights, tmp_path / f"lights{suffix}")
    lights, messages = import_lights(out)
    for x in p.lights:                # an IES file comes back named absolutely (relative to the glTF in it)
        if getattr(x, "ies", None):
            x.ies = str((preset.parent / x.ies).resolve())
    assert lights == p.lights and messages == []


def test_export_follows_the_extension(tmp_path):
    p = load([f for f in shipped_presets() if f.stem == "three_lights"][0])
    doc = json.loads(export_lights(p.lights, tmp_path / "l.gltf").read_text())
    assert doc["extensionsUsed"] == ["KHR_lights_punctual"]
    defs = doc["extensions"]["KHR_lights_punctual"]["lights"]
    assert [d["type"] for d in defs] == ["directional", "point", "spot"]      # ambient is not glTF
    spot = defs[2]
    assert spot["spot"]["outerConeAngle"] == pytest.approx(math.radians(35) / 2)
    assert spot["spot"]["innerConeAngle"] == pytest.approx(math.radians(25) / 2)
    # intensity: the directional light's exactly pi times ours (lux); the Ogre 50 point light's
    # fitted (candela, about pi / Kq times ours for the far field, less for the near field)
    assert defs[0]["intensity"] == pytest.approx(math.pi * p.lights[1].intensity)
    assert 0.3 * math.pi / 0.032 < defs[1]["intensity"] < math.pi / 0.032
    nodes = doc["nodes"]
    assert nodes[1]["translation"] == [2.0, 1.5, 1.0]
    # the spot node's rotation takes -Z to the spot's direction
    q = nodes[2]["rotation"]
    from lighteditor.io.gltf.lights import _quat_matrix

    d = _quat_matrix(q) @ np.array([0, 0, -1.0])
    want = np.array([0.3, -1, 0.1]) / np.linalg.norm([0.3, -1, 0.1])
    assert np.allclose(d, want)
    assert doc["extras"]["lighteditor"]["ambient"][0]["color"] == [0.05, 0.05, 0.05]


def _write(tmp_path, doc, name="scene.gltf"):
    f = tmp_path / name
    f.write_text(json.dumps(doc))
    return f


def test_hand_written_rotated_spot(tmp_path):
    s = math.sqrt(0.5)
    doc = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 3, "range": 12,
             "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
            {"type": "point"},
            {"type": "area"}]}},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "rig", "translation": [10, 0, 0], "children": [1, 2, 3]},
            # rotated +90 degrees about X: -Z turns to +Y; then 2 units up the parent
            {"name": "uplight", "translation": [0, 2, 0], "rotation": [s, 0, 0, s],
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "bulb", "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1],
             "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "panel", "extensions": {"KHR_lights_punctual": {"light": 2}}},
        ],
    }
    lights, messages = import_lights(_write(tmp_path, doc))
    spot, bulb = lights
    assert spot.type == "spot" and spot.name == "uplight"
    assert np.allclose(spot.position, (10, 2, 0))
    assert np.allclose(spot.direction, (0, 1, 0), atol=1e-12)
    assert spot.inner_cone_deg == pytest.approx(math.degrees(0.4))
    assert spot.outer_cone_deg == pytest.approx(math.degrees(1.2))
    assert spot.color == (1.0, 0.5, 0.25) and spot.intensity == pytest.approx(3.0 / math.pi)    # cd / pi
    # inverse square, as every glTF viewer shows it, and the file's own range
    assert (spot.attenuation.constant, spot.attenuation.linear, spot.attenuation.quadratic) == (1e-4, 0.0, 1.0)
    assert spot.range == 12.0
    assert np.allclose(bulb.position, (11, 2, 3)) and bulb.intensity == pytest.approx(1 / math.pi)
    assert bulb.color == (1, 1, 1) and bulb.range is None
    assert any("spot 3 cd -> intensity 0.95493 (cd / pi), inverse square (Kc 0.0001, Kl 0, Kq 1), range 12" in m
               for m in messages)
    assert any("squared in glTF" in m for m in messages)
    assert any("bulb: point 1 cd" in m and "no range" in m for m in messages)
    assert any("lights[2].type: unknown light type 'area': skipped" in m for m in messages)


def test_spot_defaults_and_bad_content(tmp_path):
    doc = {"asset": {"version": "2.0"}, "nodes": [{"extensions": {"KHR_lights_punctual": {"light": 0}}},
                                                  {"extensions": {"KHR_lights_punctual": {"light": 9}}}],
           "extensions": {"KHR_lights_punctual": {"lights": [{"type": "spot"}]}}}
    lights, messages = import_lights(_write(tmp_path, doc))
    assert lights[0].outer_cone_deg == pytest.approx(90.0) and lights[0].inner_cone_deg == 0.0
    assert np.allclose(lights[0].direction, (0, 0, -1))
    assert any("nodes[1].extensions.KHR_lights_punctual.light: no light 9 (an unresolved reference): node skipped" in m
               for m in messages)
    assert any("a spot light without its spot object" in m for m in messages)
    doc["extensions"]["KHR_lights_punctual"]["lights"][0]["color"] = [1, -1, 0]
    with pytest.raises(GltfError, match=r"scene.gltf: no light could be imported: extensions.KHR_lights_punctual.lights\[0\].color"):
        import_lights(_write(tmp_path, doc))
    (tmp_path / "bad.glb").write_bytes(b"not a glb")
    with pytest.raises(GltfError, match="bad.glb: not a readable glTF file"):
        import_lights(tmp_path / "bad.glb")
    with pytest.raises(GltfError, match="no such file"):
        import_lights(tmp_path / "none.gltf")


def test_nearest_ogre_row():
    assert nearest_ogre(7).distance == 7 and nearest_ogre(40).distance == 32
    assert nearest_ogre(1e6).distance == 3250 and nearest_ogre(None).distance == 3250


def test_quaternion_maps_minus_z():
    from lighteditor.io.gltf.lights import _quat_matrix

    for d in ([0, 0, -1], [0, 0, 1], [1, 2, 3], [0, -1, 0]):
        m = _quat_matrix(quaternion_from_minus_z(d))
        assert np.allclose(m @ [0, 0, -1.0], np.asarray(d) / np.linalg.norm(d))


def test_cli_export_and_import(tmp_path, capsys):
    preset = [f for f in shipped_presets() if f.stem == "spot_stage"][0]
    out = tmp_path / "l.glb"
    assert main(["export-gltf", str(preset), "-o", str(out)]) == 0
    assert main(["import-gltf", str(out), "-o", str(tmp_path / "p.json")]) == 0
    assert load(tmp_path / "p.json").lights == load(preset).lights
    assert main(["export-gltf", str(preset), "-o", str(tmp_path / "l.txt")]) == 1
    assert "must end in .gltf or .glb" in capsys.readouterr().err
