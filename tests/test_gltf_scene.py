"""A glTF scene opened whole (issue 21): its model, camera and lights as a preset, a sensible
exposure for physical units, and the lights written back into a copy of the file with
everything else kept. Files are written here with struct (tests/test_normals.py) and read
back with struct and json, not through the code under test."""

from __future__ import annotations

import json
import math
import struct
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

import lighteditor as le
from lighteditor.cli import main
from lighteditor.io.gltf.lights import GltfError
from lighteditor.io.gltf.scene import open_scene
from lighteditor.scene.presets import dumps
from test_normals import cube_authored, quat, write_glb

SCRIPT = Path(__file__).resolve().parent / "blender" / "scene_roundtrip.py"


def glb_parts(path: Path) -> tuple[dict, bytes]:
    data = path.read_bytes()
    n, kind = struct.unpack_from("<II", data, 12)
    assert kind == 0x4E4F534A
    doc = json.loads(data[20:20 + n])
    rest = data[20 + n:]
    return doc, rest


def add_to_glb(path: Path, extra: dict) -> Path:
    """Merge ``extra`` into a GLB's JSON (cameras, lights), keeping its binary chunk."""
    doc, rest = glb_parts(path)
    for k, v in extra.items():
        if k == "nodes":
            doc["nodes"] += v
            doc["scenes"][0]["nodes"] += list(range(len(doc["nodes"]) - len(v), len(doc["nodes"])))
        else:
            doc[k] = v
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return path


def trs(node) -> np.ndarray:
    from test_normals import _trs

    class N:
        matrix = node.get("matrix")
        rotation, scale, translation = node.get("rotation"), node.get("scale"), node.get("translation")

    return _trs(N)


@pytest.fixture
def scene(tmp_path):
    f = write_glb(tmp_path / "scene.glb", [cube_authored()], [{"mesh": 0, "translation": [0, 0.5, 0]}], [0])
    rig = {"translation": [1.0, 2.0, 3.0], "rotation": quat((0, 1, 0), 25), "scale": [2.0, 2.0, 2.0],
           "children": [2, 3]}
    cam_a = {"name": "wide", "camera": 0, "translation": [0.5, 0.4, 2.0], "rotation": quat((1, 0, 0), -12)}
    cam_b = {"name": "tele", "camera": 1, "translation": [-1.0, 0.0, 3.0]}
    lamp = {"name": "lamp", "translation": [1.0, 3.0, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}
    add_to_glb(f, {"nodes": [rig, lamp],
                   "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.05}},
                               {"type": "perspective", "name": "long lens",
                                "perspective": {"yfov": 0.3, "znear": 0.1, "zfar": 50.0}}],
                   "extensionsUsed": ["KHR_lights_punctual"],
                   "extensions": {"KHR_lights_punctual": {"lights": [
                       {"type": "point", "name": "lamp", "color": [1.0, 0.9, 0.8], "intensity": 5000.0}]}}})
    doc, _ = glb_parts(f)
    # the rig and its cameras are parented: fix the children indices
    doc_nodes = doc["nodes"]
    rig_i = len(doc_nodes) - 2
    doc_nodes[rig_i]["children"] = []
    doc["nodes"] += [cam_a, cam_b]
    doc_nodes[rig_i]["children"] = [len(doc["nodes"]) - 2, len(doc["nodes"]) - 1]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    _, rest = glb_parts(f)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    f.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return f


def world_of(doc, name):
    nodes = doc["nodes"]
    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}
    i = next(k for k, n in enumerate(nodes) if n.get("name") == name)
    m = np.eye(4)
    while i is not None:
        m = trs(nodes[i]) @ m
        i = parent.get(i)
    return m


def test_the_files_camera_through_its_world_transform(scene):
    doc, _ = glb_parts(scene)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        p = le.open_gltf(scene)
    m = world_of(doc, "wide")
    fwd = -m[:3, 2] / np.linalg.norm(m[:3, 2])
    up = m[:3, 1] / np.linalg.norm(m[:3, 1])
    c = p.camera
    assert np.allclose(c.position, m[:3, 3], atol=1e-9)
    got_fwd = np.subtract(c.target, c.position)
    assert np.allclose(got_fwd / np.linalg.norm(got_fwd), fwd, atol=1e-9)
    assert np.allclose(c.up, up, atol=1e-9)
    assert c.fov_y_deg == pytest.approx(math.degrees(0.8)) and c.near == 0.05
    assert c.far > 10 * 5                       # infinite far: far beyond the model, and said
    said = [str(x.message) for x in w]
    assert any("infinite far plane" in s for s in said)
    assert p.scene == "model" and Path(p.model) == scene.resolve() and [x.name for x in p.lights] == ["lamp"]
    assert p.lights[0].intensity == pytest.approx(5000.0 / math.pi)      # as import-gltf converts it
    # physical units: an exposure, the lights unchanged
    assert p.exposure_ev < -5 and any("exposure" in s for s in said)
    tele = le.open_gltf(scene, camera="tele").camera
    assert tele.fov_y_deg == pytest.approx(math.degrees(0.3)) and tele.far == 50.0
    assert le.open_gltf(scene, camera="long lens").camera == tele         # a camera's own name too
    with pytest.raises(GltfError, match=r"no camera named 'x' \(the file has tele, wide\)"):
        open_scene(scene, "x")


def test_a_scene_without_camera_or_lights_is_framed_and_lit(tmp_path):
    f = write_glb(tmp_path / "bare.glb", [cube_authored()], [{"mesh": 0}], [0])
    p, notes = open_scene(f)
    assert "the file has no camera: the model is framed" in notes
    assert [x.name for x in p.lights] == ["fill (added)", "sun (added)"] and p.exposure_ev == 0.0
    img = le.render(p, (64, 36), samples=1)
    assert img.std() > 5


def test_import_gltf_scene_and_the_editor_open_it(scene, tmp_path, capsys, ed):
    out = tmp_path / "scene.json"
    assert main(["import-gltf", str(scene), "-o", str(out), "--scene", "--camera", "tele"]) == 0
    p = le.load(out)
    assert p.scene == "model" and p.camera.fov_y_deg == pytest.approx(math.degrees(0.3)) and p.exposure_ev < 0
    assert main(["import-gltf", str(scene), "-o", str(out), "--camera", "tele"]) == 1
    assert "--camera goes with --scene" in capsys.readouterr().err
    assert ed.state.open(scene)
    st = ed.state
    assert st.path is None and st.dirty and st.preset.model == str(scene.resolve())
    assert "exposure" in st.message and st.preset.camera.fov_y_deg == pytest.approx(math.degrees(0.8))


def _write_preset(tmp_path, preset) -> Path:
    f = tmp_path / "lit.json"
    f.write_text(dumps(preset))
    return f


def test_lights_written_back_keep_everything_else(scene, tmp_path, capsys):
    p = le.open_gltf(scene)
    p.lights[0].position = (0.0, 4.0, 0.0)
    p.lights.append(le.SpotLight(name="new spot", position=(2, 3, 2), direction=(-1, -1, -1)))
    p.lights.append(le.AmbientLight(name="fill", color=(0.1, 0.1, 0.1)))
    f = _write_preset(tmp_path, p)
    out = tmp_path / "out.glb"
    assert main(["export-gltf", str(f), "--into", str(scene), "-o", str(out)]) == 0
    before, bin_before = glb_parts(scene)
    after, bin_after = glb_parts(out)
    assert bin_after == bin_before                                   # buffers byte for byte

    def without_lights(doc):
        d = json.loads(json.dumps(doc))
        lights = {i for i, n in enumerate(d["nodes"]) if "KHR_lights_punctual" in n.get("extensions", {})}
        keep = [i for i in range(len(d["nodes"])) if i not in lights]
        index = {old: new for new, old in enumerate(keep)}
        d["nodes"] = [d["nodes"][i] for i in keep]
        for n in d["nodes"]:
            if "children" in n:
                n["children"] = [index[c] for c in n["children"]]
        d["scenes"][0]["nodes"] = [index[i] for i in d["scenes"][0]["nodes"] if i in index]
        d.pop("extensions", None)
        d.pop("extensionsUsed", None)
        return d

    assert without_lights(after) == without_lights(before)
    back = le.import_gltf(out)
    assert sorted(x.name for x in back.lights) == ["fill", "lamp", "new spot"]
    lamp = next(x for x in back.lights if x.name == "lamp")
    assert np.allclose(lamp.position, (0.0, 4.0, 0.0))
    # refusals: the input itself without --in-place, another extension; nothing written
    stamp = scene.stat().st_mtime_ns
    assert main(["export-gltf", str(f), "--into", str(scene), "-o", str(scene)]) == 1
    assert "is the input file itself: give --in-place" in capsys.readouterr().err
    assert scene.stat().st_mtime_ns == stamp
    assert main(["export-gltf", str(f), "--into", str(scene), "-o", str(tmp_path / "x.gltf")]) == 1
    assert "must end in .glb" in capsys.readouterr().err and not (tmp_path / "x.gltf").exists()
    assert main(["export-gltf", str(f), "--into", str(scene), "-o", str(scene), "--in-place"]) == 0
    assert glb_parts(scene)[1] == bin_before and len(le.import_gltf(scene).lights) == 3


def test_a_gltf_with_relative_buffers_is_copied_only_beside_it(tmp_path, capsys):
    src = tmp_path / "a"
    src.mkdir()
    (src / "data.bin").write_bytes(b"\0" * 12)
    doc = {"asset": {"version": "2.0"}, "buffers": [{"uri": "data.bin", "byteLength": 12}], "scenes": [{"nodes": []}],
           "scene": 0, "extras": {"mine": 1}}
    (src / "s.gltf").write_text(json.dumps(doc))
    f = _write_preset(tmp_path, le.Preset(lights=[le.PointLight(name="p")]))
    other = tmp_path / "b"
    other.mkdir()
    assert main(["export-gltf", str(f), "--into", str(src / "s.gltf"), "-o", str(other / "s.gltf")]) == 1
    assert "refers to 'data.bin' by a relative path" in capsys.readouterr().err
    assert main(["export-gltf", str(f), "--into", str(src / "s.gltf"), "-o", str(src / "lit.gltf")]) == 0
    out = json.loads((src / "lit.gltf").read_text())
    assert out["extras"] == {"mine": 1} and out["buffers"] == doc["buffers"]
    assert out["scenes"][0]["nodes"] == [0] and out["nodes"][0]["name"] == "p"


def test_blender_scene_round_trip(tmp_path):
    from test_blender import _bpy_python

    exe = _bpy_python()

    def blender(mode, path):
        r = subprocess.run([exe, str(SCRIPT), mode, str(path)], capture_output=True, text=True, timeout=600)
        lines = r.stdout.splitlines()
        assert "DONE" in lines, f"Blender did not finish (exit {r.returncode}): {r.stderr[-2000:]}"
        return json.loads(next(x for x in lines if x.startswith("RESULT "))[7:])

    src = tmp_path / "blender.glb"
    built = blender("build", src)
    p = le.open_gltf(src)
    shot = np.array(built["Shot"]["matrix"])
    assert np.allclose(p.camera.position, shot[:3, 3], atol=1e-6)
    fwd = np.subtract(p.camera.target, p.camera.position)
    assert np.allclose(fwd / np.linalg.norm(fwd), -shot[:3, 2] / np.linalg.norm(shot[:3, 2]), atol=1e-6)
    assert np.allclose(p.camera.up, shot[:3, 1] / np.linalg.norm(shot[:3, 1]), atol=1e-6)
    assert p.camera.fov_y_deg == pytest.approx(math.degrees(built["Shot"]["yfov"]), abs=1e-6)
    assert p.camera.near == pytest.approx(built["Shot"]["near"], abs=1e-6)
    assert p.camera.far == pytest.approx(built["Shot"]["far"], abs=1e-6)
    assert sorted(x.type for x in p.lights) == ["point", "spot"]
    point = next(x for x in p.lights if x.type == "point")
    assert np.allclose(point.position, np.array(built["Bulb"]["matrix"])[:3, 3], atol=1e-5)
    point.position = (-0.5, 2.0, 0.5)                 # the edit
    point.color = (1.0, 0.5, 0.25)
    f = _write_preset(tmp_path, p)
    out = tmp_path / "lit.glb"
    assert main(["export-gltf", str(f), "--into", str(src), "-o", str(out)]) == 0
    seen, before = blender("inspect", out), blender("inspect", src)
    for name in ("Box", "Floor", "Shot"):             # every original object, in place
        assert name in seen and np.allclose(seen[name]["matrix"], built[name]["matrix"], atol=1e-5), name
    for name, rec in before.items():                  # as Blender imports the original file
        if rec["type"] != "LIGHT":
            assert seen[name] == rec, name
    lights = {k: v for k, v in seen.items() if v["type"] == "LIGHT"}
    assert sorted(v["light"] for v in lights.values()) == ["POINT", "SPOT"]
    bulb = next(v for v in lights.values() if v["light"] == "POINT")
    assert np.allclose(np.array(bulb["matrix"])[:3, 3], (-0.5, 2.0, 0.5), atol=1e-5)
    assert np.allclose(bulb["color"], (1.0, 0.5, 0.25), atol=1e-6)


def test_the_editor_writes_the_lights_back_into_a_copy(ed, scene, tmp_path):
    st = ed.state
    assert ed.state.open(scene)
    st.edit("move lamp", "light0.position").lights[0].position = (0.0, 5.0, 0.0)
    out = tmp_path / "lit.glb"
    assert ed.export_into(scene.resolve(), out), st.last_error
    assert "wrote the lights into" in st.message
    assert glb_parts(out)[1] == glb_parts(scene)[1]
    assert np.allclose(le.import_gltf(out).lights[0].position, (0.0, 5.0, 0.0))
    st.preset.scene = "plane"                          # not a glTF model: said, nothing written
    ed.export_into_dialog()
    assert "must be a glTF model" in st.last_error
