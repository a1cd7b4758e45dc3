import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from lighteditor.cli import main
from lighteditor.io.resources import shipped_presets

ROOT = Path(__file__).resolve().parent.parent


def test_render_writes_png(tmp_path, capsys):
    out = tmp_path / "x.png"
    preset = ROOT / "presets" / "three_lights.json"
    assert main(["render", str(preset), "-o", str(out), "--size", "64x40"]) == 0
    img = np.asarray(Image.open(out))
    assert img.shape == (40, 64, 3) and img.std() > 1


@pytest.mark.parametrize("preset", shipped_presets(), ids=lambda p: p.name)
def test_render_every_shipped_preset(tmp_path, preset):
    assert main(["render", str(preset), "-o", str(tmp_path / "o.png"), "--size", "96x54"]) == 0


def test_render_bad_preset_no_output(tmp_path, capsys, example_doc):
    example_doc["lights"][2]["attenuation"]["linear"] = -1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(example_doc))
    out = tmp_path / "x.png"
    assert main(["render", str(bad), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.strip() == f"lighteditor: {bad}: lights[2].attenuation.linear: must be >= 0"
    assert not out.exists()


def test_render_missing_output_folder(tmp_path, capsys):
    out = tmp_path / "nope" / "x.png"
    assert main(["render", str(ROOT / "presets" / "three_lights.json"), "-o", str(out)]) == 1
    assert "output folder" in capsys.readouterr().err and not out.exists()


def test_render_bad_size(capsys):
    with pytest.raises(SystemExit) as e:
        main(["render", "x.json", "-o", "x.png", "--size", "big"])
    assert e.value.code == 2
    assert "size must look like 640x360" in capsys.readouterr().err


def test_check(tmp_path, capsys):
    good = str(ROOT / "presets" / "three_lights.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{nope")
    assert main(["check", good]) == 0
    assert main(["check", good, str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}: not valid JSON" in err and "Traceback" not in err


def test_bench_prints_one_json_line(tmp_path, capsys):
    out = tmp_path / "b.png"
    assert main(["bench", str(ROOT / "presets" / "many_lights.json"), "--size", "64x36",
                 "--frames", "3", "--out", str(out)]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    d = json.loads(line)
    assert d["frames"] == 3 and d["size"] == [64, 36] and d["ms_per_frame"] > 0
    assert Image.open(out).size == (64, 36)


def test_subprocess_errors_have_no_traceback(tmp_path):
    r = subprocess.run([sys.executable, "-m", "lighteditor", "render", str(tmp_path / "none.json"),
                        "-o", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert r.returncode == 1
    assert "no such file" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([sys.executable, "-m", "lighteditor", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("lighteditor ")
    r = subprocess.run([sys.executable, "-m", "lighteditor", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "examples:" in r.stdout


def test_non_editable_install_finds_shaders_and_presets(tmp_path):
    """pip install (not editable) into a folder, then render from elsewhere."""
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-build-isolation",
                        "--quiet", "--target", str(target), str(ROOT)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    pkg = target / "lighteditor"
    assert (pkg / "shaders" / "phong.glsl").is_file()
    assert (pkg / "shaders" / "include" / "light_terms.glsl").is_file()
    assert (pkg / "presets" / "three_lights.json").is_file()
    assert (pkg / "py.typed").is_file()                      # PEP 561: the API's type hints
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = dict(os.environ, PYTHONPATH=str(target))
    code = ("import lighteditor.io.resources as r, lighteditor.cli as c, sys; "
            "assert str(r.data_dir('shaders')).startswith(sys.argv[1]), r.data_dir('shaders'); "
            "sys.exit(c.main(['render', str(r.default_preset()), '-o', 'o.png', '--size', '32x18']))")
    r = subprocess.run([sys.executable, "-c", code, str(target)], cwd=elsewhere, env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (elsewhere / "o.png").is_file()


def test_batch_render_into_a_folder(tmp_path, capsys):
    files = [str(p) for p in shipped_presets()][:3]
    assert main(["render", *files, "-o", str(tmp_path), "--size", "48x27"]) == 0
    assert sorted(p.name for p in tmp_path.glob("*.png")) == sorted(Path(f).stem + ".png" for f in files)
    assert main(["render", *files, "-o", str(tmp_path / "x.png")]) == 1
    assert "must be a folder" in capsys.readouterr().err and not (tmp_path / "x.png").exists()


def test_batch_render_makes_its_folder_once_every_preset_loads(tmp_path, capsys, example_doc):
    """The README's `render presets/*.json -o renders/` where renders/ does not exist yet; a bad
    preset among them leaves no folder behind."""
    files = [str(p) for p in shipped_presets()][:2]
    example_doc["lights"][2]["attenuation"]["linear"] = -1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(example_doc))
    out = tmp_path / "renders" / "today"
    assert main(["render", *files, str(bad), "-o", str(out), "--size", "48x27"]) == 1
    assert "lights[2].attenuation.linear" in capsys.readouterr().err and not (tmp_path / "renders").exists()
    assert main(["render", *files, "-o", str(out) + "/", "--size", "48x27"]) == 0
    assert sorted(p.name for p in out.glob("*.png")) == sorted(Path(f).stem + ".png" for f in files)


def test_turntable(tmp_path):
    preset = ROOT / "presets" / "three_lights.json"
    assert main(["render", str(preset), "-o", str(tmp_path), "--turntable", "4", "--size", "64x36"]) == 0
    shots = sorted(tmp_path.glob("three_lights_*.png"))
    assert [p.name for p in shots] == [f"three_lights_{k:03d}.png" for k in range(4)]
    assert main(["render", str(preset), "-o", str(tmp_path / "one.png"), "--size", "64x36"]) == 0
    first = np.asarray(Image.open(shots[0]))
    assert np.array_equal(first, np.asarray(Image.open(tmp_path / "one.png")))   # view 0: the camera as is
    assert not np.array_equal(first, np.asarray(Image.open(shots[1])))


def test_batch_validates_every_preset_first(tmp_path, capsys, example_doc):
    bad = tmp_path / "bad.json"
    example_doc["lights"][0]["color"] = [1, 1]
    bad.write_text(json.dumps(example_doc))
    good = str(ROOT / "presets" / "three_lights.json")
    out = tmp_path / "out"
    out.mkdir()
    assert main(["render", good, str(bad), "-o", str(out)]) == 1
    assert "bad.json: lights[0].color: must have 3 components" in capsys.readouterr().err
    assert list(out.iterdir()) == []                   # nothing written


def test_editor_options_may_come_before_the_file(monkeypatch, capsys):
    """`lighteditor --camera X scene.glb` and `--ui-scale` open the editor (issue 30); a bad
    scale is one line naming the option, and the editor does not open."""
    import lighteditor.editor.app as app

    opened = []
    monkeypatch.setattr(app, "run_editor", lambda *a, **k: opened.append((a, k)) or 0)
    assert main(["--camera", "Cam", "scene.glb"]) == 0
    assert main(["--ui-scale", "150%", "scene.glb"]) == 0
    assert main(["scene.glb", "--ui-scale", "2"]) == 0
    assert [(a[0], k["camera"], k["ui_scale"]) for a, k in opened] == [
        ("scene.glb", "Cam", None), ("scene.glb", None, "150%"), ("scene.glb", None, "2")]
    with pytest.raises(SystemExit) as e:
        main(["--ui-scale", "huge", "scene.glb"])
    assert e.value.code == 2 and "--ui-scale: 'huge' is not a scale" in capsys.readouterr().err
    assert len(opened) == 3


def test_bench_out_dir_is_made_and_a_file_in_its_way_is_named(tmp_path, capsys):
    in_way = tmp_path / "table"
    in_way.write_text("not a folder")
    assert main(["bench", "--suite", "--quick", "--out-dir", str(in_way)]) == 1
    err = capsys.readouterr().err
    assert str(in_way) in err and "output folder" in err
    assert main(["bench", "--suite", "--quick", "--frames", "1", "--repeats", "1",
                 "--out-dir", str(tmp_path / "new" / "folder")]) == 0
    assert any((tmp_path / "new" / "folder").iterdir())
