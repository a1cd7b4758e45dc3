"""Hostile and broken inputs: one clear line naming the file, exit 1, nothing written;
in the editor the message goes to the Status section and the scene stays."""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

import numpy as np
import pytest

from lighteditor.cli import main
from lighteditor.io.gltf.lights import GltfError, export_lights, import_lights
from lighteditor.io.models import MAX_BYTES as MODEL_LIMIT
from lighteditor.io.models import ModelError, load_mesh
from lighteditor.io.preset_files import load
from lighteditor.scene.presets import MAX_BYTES, PresetError, loads

ROOT = Path(__file__).resolve().parent.parent
TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


def one_line_naming(message: str, path: Path) -> None:
    assert str(path) in message and "\n" not in message.strip() and "Traceback" not in message


# ---- presets ---------------------------------------------------------------------------
PRESET_CASES = {
    "huge_integer.json": ('{"format": "lighteditor-preset", "version": 1, "background": [1' + "0" * 400 + ', 0, 0]}',
                          "background[0]: must be at most 1e+15 in size (the GPU computes in float32), "
                          "got an integer of 401 digits"),
    "longer_integer.json": ('{"format": "lighteditor-preset", "version": 1, "name": 1' + "0" * 5000 + "}",
                            "Exceeds the limit"),
    "deep.json": ("[" * 200_000, "nested deeper than 32 levels"),
    "deep_object.json": ('{"a":' * 100_000 + "1" + "}" * 100_000, "nested deeper than 32 levels"),
    "deep_in_light.json": (None, "nested deeper than 32 levels"),
    "nul.json": ("\0" * 4096, "NUL bytes"),
    "trailing.json": (None, "data after the end of the JSON document"),
    "binary.json": (bytes(range(256)) * 8, "not UTF-8"),
    "empty.json": ("", "not valid JSON"),
    "huge_string.json": (None, "lighteditor-preset"),
}


def _write_preset(tmp_path: Path, name: str, content, example_doc) -> Path:
    f = tmp_path / name
    if name == "deep_in_light.json":
        deep: list = []
        for _ in range(50):
            deep = [deep]
        example_doc["lights"][0]["x"] = deep
        content = json.dumps(example_doc)
    elif name == "trailing.json":
        content = json.dumps(example_doc) + "\n{}"
    elif name == "huge_string.json":
        example_doc["format"] = "x\n" * 100_000
        content = json.dumps(example_doc)
    if isinstance(content, str):
        f.write_text(content, encoding="utf-8")
    else:
        f.write_bytes(content)
    return f


@pytest.mark.parametrize("name", sorted(PRESET_CASES))
def test_hostile_presets_give_one_line(tmp_path, example_doc, capsys, name):
    content, expected = PRESET_CASES[name]
    f = _write_preset(tmp_path, name, content, example_doc)
    with pytest.raises(PresetError) as e:
        load(f)
    msg = str(e.value)
    one_line_naming(msg, f)
    assert expected in msg and len(msg) < 400
    assert main(["check", str(f)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err
    out = tmp_path / "out.png"
    assert main(["render", str(f), "-o", str(out)]) == 1           # before any GL: no context needed
    assert not out.exists()
    assert main(["export-gltf", str(f), "-o", str(tmp_path / "l.gltf")]) == 1
    assert not (tmp_path / "l.gltf").exists()


def test_oversized_preset_is_refused_without_reading_it(tmp_path):
    f = tmp_path / "big.json"
    with open(f, "wb") as fh:                 # sparse: no disk used, nothing read
        fh.truncate(MAX_BYTES + 1)
    with pytest.raises(PresetError, match=r"big.json: too large for a preset \(16.0 MiB; the limit is 16 MiB\)"):
        load(f)
    with pytest.raises(PresetError, match="too large"):
        loads(" " * (MAX_BYTES + 1), "text.json")


def test_special_files_are_not_read(tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)                           # opening it would block forever
    with pytest.raises(PresetError, match="pipe.json: cannot read: not a regular file"):
        load(fifo)
    if Path("/dev/zero").exists():
        with pytest.raises(PresetError, match="not a regular file"):
            load("/dev/zero")
    with pytest.raises(PresetError, match="is a folder"):
        load(tmp_path)


def test_control_characters_in_keys_stay_on_one_line(example_doc):
    example_doc["lights"][0]["bad\nkey\u0000"] = 1
    with pytest.raises(PresetError) as e:
        loads(json.dumps(example_doc), "s.json")
    assert "\n" not in str(e.value) and r"bad\nkey\x00" in str(e.value)


def test_saved_presets_put_short_arrays_on_one_line(example_doc, tmp_path):
    from lighteditor.io.preset_files import save
    from lighteditor.scene.presets import dumps

    p = loads(json.dumps(example_doc))
    p.lights[0].name = "[\n 1,\n 2\n]"           # looks like an array; is a string
    text = dumps(p)
    assert '"position": [0.0, 6.0, 12.0],' in text and '"color": [0.05, 0.05, 0.05],' in text
    assert '"background": [0.05, 0.05, 0.07],' in text
    assert not any(line.strip() in ("[", "],") for line in text.splitlines())
    assert loads(text) == p and loads(text).lights[0].name == "[\n 1,\n 2\n]"
    # the loader reads every formatting: minified, indented, one number per line
    for indent in (None, 0, 4, "\t"):
        assert loads(json.dumps(example_doc, indent=indent)) == loads(json.dumps(example_doc))
    save(p, tmp_path / "s.json")
    assert load(tmp_path / "s.json") == p


# ---- models ----------------------------------------------------------------------------
def _glb(tmp_path) -> bytes:
    import trimesh

    trimesh.creation.box().export(tmp_path / "box.glb")
    return (tmp_path / "box.glb").read_bytes()


def _model_cases(tmp_path) -> dict[str, tuple[bytes | None, str]]:
    good = _glb(tmp_path)
    cyc = _cycle_gltf(tmp_path)
    return {
        "nan.obj": (b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite"),
        "inf.obj": (b"v 0 inf 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "not finite"),
        "far.obj": (b"v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "beyond 1e+15"),
        "index.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "cannot load the model"),
        "nul.obj": (b"\0" * 512, "NUL bytes"),
        "empty.obj": (b"", "empty"),
        "words.obj": (b"hello world\n", "no triangles"),
        "empty.glb": (b"", "empty file"),
        "short.glb": (good[:15], "truncated GLB"),
        "truncated.glb": (good[: len(good) // 2], "truncated GLB: the header says"),
        "nul.glb": (b"\0" * 512, "not a GLB file"),
        "cycle.gltf": (cyc, "the children form a cycle"),
        "folder.glb": (None, "is a folder"),
    }


def _cycle_gltf(tmp_path) -> bytes:
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": [{"children": [1]}, {"children": [2]}, {"children": [0]}]}
    return json.dumps(doc).encode()


@pytest.mark.parametrize("name", ["nan.obj", "inf.obj", "far.obj", "index.obj", "nul.obj", "empty.obj", "words.obj",
                                  "empty.glb", "short.glb", "truncated.glb", "nul.glb", "cycle.gltf", "folder.glb"])
def test_hostile_models(tmp_path, example_doc, capsys, name):
    content, expected = _model_cases(tmp_path)[name]
    model = tmp_path / name
    if content is None:
        model.mkdir()
    else:
        model.write_bytes(content)
    with pytest.raises(ModelError) as e:
        load_mesh(model)
    one_line_naming(str(e.value), model)
    assert expected in str(e.value)
    example_doc["scene"] = {"model": name}
    (tmp_path / "scene.json").write_text(json.dumps(example_doc))
    assert main(["check", str(tmp_path / "scene.json")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err and "scene.json: scene.model:" in err
    # several presets, the broken one last: nothing is written, not even the good one's image
    (tmp_path / "renders").mkdir()
    good = tmp_path / "good.json"
    good.write_text((ROOT / "presets" / "three_lights.json").read_text())
    assert main(["render", str(good), str(tmp_path / "scene.json"), "-o", str(tmp_path / "renders")]) == 1
    assert list((tmp_path / "renders").iterdir()) == []


def test_oversized_model_is_refused_without_reading_it(tmp_path):
    f = tmp_path / "big.obj"
    with open(f, "wb") as fh:
        fh.truncate(MODEL_LIMIT + 1)
    with pytest.raises(ModelError, match=r"big.obj: too large for a model \(256.0 MiB; the limit is 256 MiB\)"):
        load_mesh(f)


def test_gltf_buffers_outside_the_folder_or_special_are_refused(tmp_path):
    import trimesh

    files = trimesh.exchange.gltf.export_gltf(trimesh.Scene(trimesh.creation.box()))
    for k, v in files.items():
        (tmp_path / k).write_bytes(v)
    assert len(load_mesh(tmp_path / "model.gltf").indices) == 36
    doc = json.loads(files["model.gltf"])
    os.mkfifo(tmp_path / "pipe.bin")
    doc["buffers"][0]["uri"] = "pipe.bin"
    (tmp_path / "pipe.gltf").write_text(json.dumps(doc))
    with pytest.raises(ModelError, match="not a regular file"):
        load_mesh(tmp_path / "pipe.gltf")
    doc["buffers"][0]["byteLength"] = 1 << 40
    (tmp_path / "claims.gltf").write_text(json.dumps(doc))
    with pytest.raises(ModelError, match="declared, over the limit"):
        load_mesh(tmp_path / "claims.gltf")


# ---- glTF lights -----------------------------------------------------------------------
def _lights_doc(**light) -> dict:
    return {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 2, 0]}],
            "extensionsUsed": ["KHR_lights_punctual"],
            "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", **light}]}}}


GLTF_LIGHT_CASES = {
    "nan_colour": (_lights_doc(color=[float("nan"), 1, 1]), "color: must be 3 finite numbers"),
    "inf_colour": (_lights_doc(color=[float("inf"), 1, 1]), "color: must be 3 finite numbers"),
    "negative_intensity": (_lights_doc(intensity=-2), "intensity: must be >= 0"),
    "nan_intensity": (_lights_doc(intensity=float("nan")), "intensity: must be a finite number"),
    "huge_intensity": (_lights_doc(intensity=1e300), "must be at most 1e+15"),
    "nan_translation": ({**_lights_doc(), "nodes": [{"extensions": {"KHR_lights_punctual": {"light": 0}},
                                                      "translation": [float("nan"), 0, 0]}]}, "must be a finite"),
    "cycle": ({**_lights_doc(), "nodes": [{"children": [1]}, {"children": [0]}]}, "the children form a cycle"),
    "self_child": ({**_lights_doc(), "nodes": [{"children": [0]}]}, "its own child"),
    "two_parents": ({**_lights_doc(), "scenes": [{"nodes": [0, 1]}],
                     "nodes": [{"children": [2]}, {"children": [2]}, {}]}, "two parents"),
    "bad_scene": ({**_lights_doc(), "scene": 7}, "scene: no scene 7"),
    "bad_child": ({**_lights_doc(), "nodes": [{"children": [5]}]}, "no node 5"),
    "huge_integer": (_lights_doc(intensity=10**400), "integer beyond 2^63"),
}


@pytest.mark.parametrize("case", sorted(GLTF_LIGHT_CASES))
def test_hostile_gltf_lights(tmp_path, capsys, case):
    doc, expected = GLTF_LIGHT_CASES[case]
    f = tmp_path / "lights.gltf"
    f.write_text(json.dumps(doc))           # NaN and Infinity as Python's json writes them
    with pytest.raises(GltfError) as e:
        import_lights(f)
    one_line_naming(str(e.value), f)
    assert expected in str(e.value)
    out = tmp_path / "out.json"
    assert main(["import-gltf", str(f), "-o", str(out)]) == 1
    assert not out.exists() and capsys.readouterr().err.count("\n") == 1


def test_broken_glb_lights(tmp_path, example_doc):
    lights = loads(json.dumps(example_doc)).lights
    good = export_lights(lights, tmp_path / "l.glb").read_bytes()
    for name, data, expected in [("empty.glb", b"", "empty file"), ("cut.glb", good[:-7], "truncated GLB"),
                                 ("head.glb", good[:12], "truncated GLB"),
                                 ("magic.glb", b"glTX" + good[4:], "not a GLB file"),
                                 ("json.glb", good[:20] + b"\0" * (len(good) - 20), "JSON chunk is empty"),
                                 ("nuljson.glb", good[:20] + b"{\0}" + good[23:], "NUL bytes")]:
        (tmp_path / name).write_bytes(data)
        with pytest.raises(GltfError, match=expected):
            import_lights(tmp_path / name)
    (tmp_path / "dir.gltf").mkdir()
    with pytest.raises(GltfError, match="is a folder"):
        import_lights(tmp_path / "dir.gltf")
    length = struct.unpack_from("<I", good, 8)[0]
    assert length == len(good)


# ---- the editor: the message in the Status section, the scene as it was -------------------
def test_editor_state_keeps_the_scene(renderer, tmp_path, example_doc):
    from lighteditor.editor.state import EditorState

    src = tmp_path / "scene.json"
    src.write_text(json.dumps(example_doc))
    st = EditorState(preset=None, check_scene=renderer.scene_parts)     # type: ignore[arg-type]
    assert st.open(src)
    before, version = st.preset.copy(), st.version
    (tmp_path / "nan.obj").write_text("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "folder.glb").mkdir()
    bad = {"deep.json": "[" * 200_000, "nul.json": "\0" * 64, "trailing.json": json.dumps(example_doc) + "]"}
    for name, model in (("nanmodel.json", "nan.obj"), ("foldermodel.json", "folder.glb")):
        bad[name] = json.dumps({**example_doc, "scene": {"model": model}})
    for name, text in bad.items():
        (tmp_path / name).write_text(text)
        assert not st.open(tmp_path / name)
        assert name in st.last_error and "\n" not in st.last_error
        assert st.preset == before and st.version == version and st.path == src
