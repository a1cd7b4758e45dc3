"""The user's own model as the scene: loading, drawing, paths, errors."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from lighteditor.cli import main
from lighteditor.io.preset_files import load, save
from lighteditor.scene.presets import PresetError, loads

ROOT = Path(__file__).resolve().parent.parent
CUBE_OBJ = """v -1 0 -1\nv 1 0 -1\nv 1 2 -1\nv -1 2 -1\nv -1 0 1\nv 1 0 1\nv 1 2 1\nv -1 2 1
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 7 3\nf 4 8 7\nf 2 3 7\nf 2 7 6\nf 1 5 8\nf 1 8 4
"""


@pytest.fixture
def model_preset(tmp_path, example_doc):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "cube.obj").write_text(CUBE_OBJ)
    example_doc["scene"] = {"model": "models/cube.obj"}
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(example_doc))
    return f


def test_model_scene_renders(renderer, model_preset):
    p = load(model_preset)
    assert p.scene == "model" and p.model_path() == model_preset.parent / "models" / "cube.obj"
    p.camera.position = (3.0, 4.0, 6.0)
    p.camera.target = (0.0, 1.0, 0.0)
    img = renderer.render_image(p, (96, 54)).astype(int)
    lit = np.abs(img - img[0, 0]).max(axis=2) > 10
    assert 0.05 < lit.mean() < 0.9                     # the cube, lit, on the background
    faces = {tuple(img[y, x]) for y, x in np.argwhere(lit)}
    assert len(faces) > 20                             # shaded, not flat
    assert np.all(np.isfinite(renderer.render_float(p, (96, 54))))


def test_glb_model(renderer, tmp_path, example_doc):
    import trimesh

    trimesh.creation.icosphere(subdivisions=2, radius=1.5).export(tmp_path / "ball.glb")
    example_doc["scene"] = {"model": "ball.glb"}
    (tmp_path / "s.json").write_text(json.dumps(example_doc))
    img = renderer.render_image(load(tmp_path / "s.json"), (64, 64)).astype(int)
    assert (np.abs(img - img[0, 0]).max(axis=2) > 10).mean() > 0.05


def test_saving_elsewhere_rewrites_the_relative_path(model_preset, tmp_path):
    p = load(model_preset)
    (tmp_path / "elsewhere" / "deeper").mkdir(parents=True)
    save(p, tmp_path / "elsewhere" / "deeper" / "copy.json")
    doc = json.loads((tmp_path / "elsewhere" / "deeper" / "copy.json").read_text())
    assert doc["scene"] == {"model": "../../models/cube.obj"}
    q = load(tmp_path / "elsewhere" / "deeper" / "copy.json")
    assert q.model_path().resolve() == (tmp_path / "models" / "cube.obj").resolve()


def test_model_validation(example_doc):
    example_doc["scene"] = {"model": ""}
    with pytest.raises(PresetError, match="scene.model: must name a model file"):
        loads(json.dumps(example_doc))
    example_doc["scene"] = {"modle": "x.glb"}
    with pytest.raises(PresetError, match=r"scene.modle: unknown key \(did you mean 'model'\?\)"):
        loads(json.dumps(example_doc))


def test_missing_or_broken_model_is_a_clear_error(model_preset, tmp_path, capsys):
    assert main(["check", str(model_preset)]) == 0
    assert "model models/cube.obj: 12 triangles" in capsys.readouterr().out
    (model_preset.parent / "models" / "cube.obj").unlink()
    assert main(["check", str(model_preset)]) == 1
    assert "scene.json: scene.model:" in capsys.readouterr().err
    out = tmp_path / "x.png"
    assert main(["render", str(model_preset), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "scene.json: scene.model:" in err and "no such file" in err and not out.exists()
    (model_preset.parent / "models" / "cube.obj").write_text("this is not an obj file")
    assert main(["render", str(model_preset), "-o", str(out)]) == 1
    assert "scene.model:" in capsys.readouterr().err and not out.exists()
