import json
import os

import pytest

from lighteditor.io import preset_files
from lighteditor.io.preset_files import load, save
from lighteditor.io.resources import shipped_presets
from lighteditor.scene.lights import Attenuation, PointLight, SpotLight
from lighteditor.scene.presets import PresetError, dumps, loads


def _set(doc, path, value):
    """Set doc[path] where path is like 'lights[2].attenuation.linear'; None deletes."""
    import re

    parts = [int(p) if p.isdigit() else p for p in re.findall(r"[^.\[\]]+", path)]
    obj = doc
    for p in parts[:-1]:
        obj = obj[p]
    if value is _DELETE:
        del obj[parts[-1]]
    else:
        obj[parts[-1]] = value
    return doc


_DELETE = object()

BAD = [
    ("format", "other", "format: must be 'lighteditor-preset'"),
    ("format", _DELETE, "format: missing"),
    ("version", 7, "version: unsupported version 7 (this build reads 1, 2, 3, 4, 5 and 6)"),
    ("version", _DELETE, "version: missing"),
    ("version", True, "version: unsupported"),
    ("colour", 1, "colour: unknown key"),
    ("lights[1].colr", [1, 1, 1], "lights[1].colr: unknown key (did you mean 'color'?)"),
    ("lights[2].attenuation.linear", -0.1, "lights[2].attenuation.linear: must be >= 0"),
    ("lights[2].attenuation.quadratic", -1, "lights[2].attenuation.quadratic: must be >= 0"),
    ("lights[2].attenuation.constant", 0, "lights[2].attenuation.constant: must be > 0"),
    ("lights[2].attenuation.lin", 0, "lights[2].attenuation.lin: unknown key"),
    ("lights[1].intensity", True, "lights[1].intensity: must be a number, got a boolean"),
    ("lights[1].intensity", "1", "lights[1].intensity: must be a number, got a string"),
    ("lights[1].intensity", -1, "lights[1].intensity: must be >= 0"),
    ("lights[1].color", [1, 1], "lights[1].color: must have 3 components, got 2"),
    ("lights[1].color", [1, 1, 1, 1], "lights[1].color: must have 3 components, got 4"),
    ("lights[1].color", [1, -0.1, 1], "lights[1].color[1]: must be >= 0"),
    ("lights[1].color", [1, False, 1], "lights[1].color[1]: must be a number, got a boolean"),
    ("lights[1].color", "white", "lights[1].color: must be a list of 3 numbers"),
    ("lights[1].direction", [0, 0, 0], "lights[1].direction: must not be a zero-length vector"),
    ("lights[3].direction", [0, 0, 0], "lights[3].direction: must not be a zero-length vector"),
    ("lights[1].type", "area", "lights[1].type: must be one of"),
    ("lights[1].type", _DELETE, "lights[1].type: missing"),
    ("lights[1].enabled", 1, "lights[1].enabled: must be true or false"),
    ("lights[2].position", _DELETE, "lights[2].position: missing"),
    ("lights[3].inner_cone_deg", 40, "lights[3].inner_cone_deg: must be <= outer_cone_deg (35)"),
    ("lights[3].inner_cone_deg", -1, "lights[3].inner_cone_deg: must be >= 0"),
    ("lights[3].outer_cone_deg", 181, "lights[3].outer_cone_deg: must be <= 180"),
    ("lights[3].outer_cone_deg", 0, "lights[3].outer_cone_deg: must be > 0"),
    ("lights[3].outer_cone_deg", _DELETE, "lights[3].outer_cone_deg: missing"),
    ("lights[0].direction", [0, 1, 0], "lights[0].direction: unknown key"),
    ("material.shininess", 0, "material.shininess: must be > 0"),
    ("material.shininess", -3, "material.shininess: must be > 0"),
    ("material.diffuse", [0.5, 0.5], "material.diffuse: must have 3 components"),
    ("camera.target", [0, 6, 12], "camera.target: must differ from camera.position"),
    ("camera.fov_y_deg", 0, "camera.fov_y_deg: must be > 0"),
    ("camera.fov_y_deg", 180, "camera.fov_y_deg: must be < 180"),
    ("camera.near", 0, "camera.near: must be > 0"),
    ("camera.far", 0.05, "camera.far: must be > near"),
    ("camera.up", [0, 0, 0], "camera.up: must not be a zero-length vector"),
    ("camera.up", [0, 6, 12], "camera.up: must not be parallel"),
    ("scene", "garden", "scene: must be one of 'showcase', 'plane'"),
    ("output.encoding", "gamma", "output.encoding: must be one of"),
    ("lights", {}, "lights: must be a list"),
    ("lights[1]", 3, "lights[1]: must be an object"),
    ("background", [0, 0, -1], "background[2]: must be >= 0"),
    ("name", 5, "name: must be a string"),
    ("lights[1].intensity", 1e30, "lights[1].intensity: must be at most 1e+15 in size"),
    ("lights[2].position", [0, 1e16, 0], "lights[2].position[1]: must be at most 1e+15 in size"),
    ("camera", 5, "camera: must be an object, got a number"),
    ("lights[2].attenuation", [], "lights[2].attenuation: must be an object, got a list"),
]


@pytest.mark.parametrize("path,value,message", BAD, ids=[f"{p}={v!r}" for p, v, _ in BAD])
def test_validation_names_file_and_field(example_doc, write_json, path, value, message):
    f = write_json(_set(example_doc, path, value), "bad.json")
    with pytest.raises(PresetError) as e:
        load(f)
    assert str(e.value).startswith(f"{f}: ")
    assert message in str(e.value)


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_nan_and_infinity_refused(example_doc, write_json, token):
    text = json.dumps(example_doc).replace('"intensity": 1.0', f'"intensity": {token}')
    assert token in text
    with pytest.raises(PresetError, match=f"bad.json: {token} is not valid JSON"):
        load(write_json(text, "bad.json"))


def test_huge_number_overflowing_to_infinity_refused(example_doc, write_json):
    text = json.dumps(example_doc).replace('"intensity": 1.0', '"intensity": 1e999')
    with pytest.raises(PresetError, match=r"lights\[1\].intensity: must be a finite number"):
        load(write_json(text, "bad.json"))


@pytest.mark.parametrize("text,message", [
    ("", "not valid JSON"), ("{", "not valid JSON"), ("[1, 2]", "must be a JSON object"),
    ('{"format": "lighteditor-preset", "version": 1,}', "not valid JSON"),
])
def test_not_json(write_json, text, message):
    with pytest.raises(PresetError, match=message):
        load(write_json(text, "bad.json"))


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(PresetError, match="no such file"):
        load(tmp_path / "nope.json")
    with pytest.raises(PresetError, match="is a folder"):
        load(tmp_path)
    (tmp_path / "bin.json").write_bytes(b"\xff\xfe\x00bad")
    with pytest.raises(PresetError, match="not UTF-8"):
        load(tmp_path / "bin.json")


def test_defaults(example_doc):
    del example_doc["lights"][2]["attenuation"]
    for key in ("camera", "material", "output", "background", "scene", "name"):
        del example_doc[key]
    del example_doc["lights"][1]["intensity"]
    p = loads(json.dumps(example_doc))
    assert p.scene == "showcase" and p.encoding == "srgb"
    assert p.lights[1].intensity == 1.0 and p.lights[1].enabled
    assert isinstance(p.lights[2], PointLight)
    assert p.lights[2].attenuation == Attenuation(1.0, 0.09, 0.032)   # Ogre 50


def test_round_trip(example_doc, tmp_path):
    p = loads(json.dumps(example_doc))
    p.lights[3].enabled = False
    save(p, tmp_path / "a.json")
    q = load(tmp_path / "a.json")
    assert q == p
    save(q, tmp_path / "b.json")
    assert (tmp_path / "a.json").read_text() == (tmp_path / "b.json").read_text()
    assert isinstance(q.lights[3], SpotLight) and q.lights[3].enabled is False


def test_shipped_presets_round_trip(tmp_path):
    files = shipped_presets()
    assert len(files) >= 4
    for f in files:
        p = load(f)
        save(p, tmp_path / f.name)
        assert load(tmp_path / f.name) == p


def test_atomic_save_keeps_old_file_on_failure(example_doc, tmp_path, monkeypatch):
    target = tmp_path / "scene.json"
    p = loads(json.dumps(example_doc))
    save(p, target)
    before = target.read_bytes()
    p.name = "changed"

    real_fsync = os.fsync

    def boom(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(preset_files.os, "fsync", boom)
    with pytest.raises(PresetError, match="scene.json: cannot save: No space left on device"):
        save(p, target)
    monkeypatch.setattr(preset_files.os, "fsync", real_fsync)
    assert target.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["scene.json"]   # no temp file left


def test_save_refuses_invalid_preset_and_missing_folder(example_doc, tmp_path):
    p = loads(json.dumps(example_doc))
    p.lights[3].inner_cone_deg = 90     # > outer
    with pytest.raises(PresetError, match=r"refusing to save.*lights\[3\].inner_cone_deg"):
        save(p, tmp_path / "x.json")
    assert not (tmp_path / "x.json").exists()
    p.lights[3].inner_cone_deg = 10
    with pytest.raises(PresetError, match="does not exist"):
        save(p, tmp_path / "missing" / "x.json")


def test_dumps_is_json_with_format_and_version(example_doc):
    d = json.loads(dumps(loads(json.dumps(example_doc))))
    assert d["format"] == "lighteditor-preset" and d["version"] == 1
    assert len(d["lights"]) == 4


def test_temperature_is_kept_and_checked(example_doc, tmp_path):
    example_doc["lights"][2]["temperature_k"] = 2700
    p = loads(json.dumps(example_doc))
    assert p.lights[2].temperature_k == 2700.0
    save(p, tmp_path / "t.json")
    assert load(tmp_path / "t.json").lights[2].temperature_k == 2700.0
    example_doc["lights"][2]["temperature_k"] = 500
    with pytest.raises(PresetError, match=r"lights\[2\].temperature_k: must be >= 1000"):
        loads(json.dumps(example_doc))


def test_a_smooth_cone_is_format_5_and_read_back(example_doc, tmp_path):
    """A spot's cone_falloff (format v5): "smooth" saved as version 5 and read back, "linear"
    left out (the file stays at its lower version); refused before v5, on other lights, and
    for any other value, each naming the field."""
    spot = next(i for i, x in enumerate(example_doc["lights"]) if x["type"] == "spot")
    p = loads(json.dumps(example_doc))
    low = json.loads(dumps(p))["version"]
    assert low < 5 and "cone_falloff" not in json.dumps(json.loads(dumps(p))["lights"])
    p.lights[spot].cone_falloff = "smooth"
    doc = json.loads(dumps(p))
    assert doc["version"] == 5 and doc["lights"][spot]["cone_falloff"] == "smooth"
    save(p, tmp_path / "smooth.json")
    assert load(tmp_path / "smooth.json").lights[spot].cone_falloff == "smooth"
    doc["version"] = 4
    with pytest.raises(PresetError, match=rf'lights\[{spot}\]\.cone_falloff: needs "version": 5'):
        loads(json.dumps(doc), "old.json")
    doc["version"] = 5
    doc["lights"][spot]["cone_falloff"] = "cosine"
    with pytest.raises(PresetError, match=rf"x.json: lights\[{spot}\]\.cone_falloff: must be one of 'linear', 'smooth'"):
        loads(json.dumps(doc), "x.json")
    other = next(i for i, x in enumerate(doc["lights"]) if x["type"] == "point")
    doc["lights"][spot]["cone_falloff"] = "linear"
    doc["lights"][other]["cone_falloff"] = "smooth"
    with pytest.raises(PresetError, match=rf"lights\[{other}\]\.cone_falloff: unknown key"):
        loads(json.dumps(doc))


def test_numbers_from_the_panel_are_saved_as_set(example_doc):
    """The panel's widgets work in float32: 48.48 comes back as 48.47999954223633, and is written
    as 48.48 (the same float32 when read back); a float64 the user typed stays as it is."""
    import numpy as np

    preset = loads(json.dumps(example_doc))
    preset.lights[1].intensity = float(np.float32(48.48))
    preset.camera.fov_y_deg = 0.1 + 0.2                # not a float32: kept exactly
    text = dumps(preset)
    assert "48.48," in text or "48.48\n" in text
    assert "4799999" not in text
    back = loads(text)
    assert np.float32(back.lights[1].intensity) == np.float32(48.48)
    assert back.camera.fov_y_deg == 0.1 + 0.2
