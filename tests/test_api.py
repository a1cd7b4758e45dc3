"""The public Python API (lighteditor/__init__.py, lighteditor/api.py) and docs/api.md."""

from __future__ import annotations

import inspect
import io
import json
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import lighteditor as le
from lighteditor import api
from lighteditor.api import rendering

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "api.md"
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))


def _blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", DOC.read_text(encoding="utf-8"), re.M | re.S)


@pytest.fixture(scope="module")
def gl():
    try:
        rendering._context()
    except le.NoContextError as e:
        pytest.skip(f"no OpenGL context: {e}")


# ---- the package surface -------------------------------------------------------------------
def test_import_is_cheap_and_lazy():
    code = ("import sys, lighteditor; heavy = [m for m in ('numpy', 'moderngl', 'PIL', 'pygltflib') "
            "if m in sys.modules]; assert not heavy, heavy; lighteditor.PointLight; "
            "assert 'moderngl' not in sys.modules")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=ENV, cwd=ROOT)
    assert r.returncode == 0, r.stderr


def test_every_public_name_resolves_and_is_documented():
    doc = DOC.read_text(encoding="utf-8")
    assert set(le.__all__) == set(api.__all__) | {"__version__", "GltfError", "UsdError"}
    for name in le.__all__:
        assert getattr(le, name) is not None
        assert name in dir(le)
        assert f"`{name}" in doc, f"docs/api.md does not list {name}"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        le.nope  # noqa: B018
    assert le.Preset is le.scene.lights.Preset and le.PresetError is le.scene.presets.PresetError


@pytest.mark.parametrize("command", ["import lighteditor; help(lighteditor)", "pydoc"])
def test_help_reads_as_documentation(command):
    """help(lighteditor) and ``pydoc lighteditor`` document every public name (the lazy
    exports included) on every supported Python: 3.13's pydoc writes a long signature over
    several lines, so the signatures are read with the line breaks inside parentheses undone."""
    args = ["-m", "pydoc", "lighteditor"] if command == "pydoc" else ["-c", command]
    r = subprocess.run([sys.executable, *args], capture_output=True, text=True,
                       env=dict(ENV, PAGER="cat", TERM="dumb"), cwd=ROOT)
    assert r.returncode == 0, r.stderr
    out = re.sub(r"\(\s+", "(", r.stdout)
    for text in ("Units and spaces", "FULL opening angles in degrees", "render(preset",
                 "render_linear(preset", "class SpotLight", "class PresetError", "ogre_match(",
                 "kelvin_to_rgb(", "import_gltf(", "audit(preset", "class Audit", "docs/api.md"):
        assert text in out, text
    functions = out.split("\nFUNCTIONS\n", 1)[1].split("\nDATA\n", 1)[0]
    classes = out.split("\nCLASSES\n", 1)[1].split("\nFUNCTIONS\n", 1)[0]
    for name in le.__all__:
        if name in ("__version__", "Light"):
            continue
        value = getattr(le, name)
        if inspect.isclass(value):
            assert f"class {name}" in classes, name
        elif callable(value):
            assert re.search(rf"^    {name}\(", functions, re.M), name
        else:
            assert name in out, name


def test_the_supported_pythons_agree():
    """pyproject's classifiers and requires-python, .ci/run's interpreters and the README say
    the same versions, and this one is among them."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    classified = sorted(c.rsplit(" :: ", 1)[1] for c in project["classifiers"]
                        if re.fullmatch(r"Programming Language :: Python :: 3\.\d+", c))
    ci = re.search(r'^SUPPORTED="([^"]+)"', (ROOT / ".ci" / "run").read_text(encoding="utf-8"), re.M).group(1).split()
    assert classified == ci == ["3.11", "3.12", "3.13"]
    assert project["requires-python"] == f">=3.11,<3.{int(ci[-1].split('.')[1]) + 1}"
    assert "Python **3.11, 3.12 and 3.13**" in (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"{sys.version_info[0]}.{sys.version_info[1]}" in ci


def test_py_typed_marker_is_packaged():
    assert (ROOT / "lighteditor" / "py.typed").is_file()
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert re.search(r'^"?lighteditor"? = \[[^\]]*"py\.typed"', text, re.M)


# ---- docs/api.md runs ----------------------------------------------------------------------
def test_docs_examples_run(gl, tmp_path, monkeypatch, capsys):
    """Every python block of docs/api.md, in order, in one namespace, in an empty folder."""
    monkeypatch.chdir(tmp_path)
    blocks = _blocks()
    assert len(blocks) >= 8
    namespace: dict = {"__name__": "__docs__"}
    for i, code in enumerate(blocks):
        try:
            exec(compile(code, f"docs/api.md block {i + 1}", "exec"), namespace)
        except Exception as e:  # noqa: BLE001 - say which block failed
            raise AssertionError(f"docs/api.md python block {i + 1} failed: {e!r}\n{code}") from e
    assert "lights[0].attenuation.linear: must be >= 0" in capsys.readouterr().out


def test_script_loads_moves_renders_and_saves(gl, tmp_path):
    """The issue's check: the first example of docs/api.md as a script of its own."""
    script = tmp_path / "relight.py"
    script.write_text(_blocks()[0], encoding="utf-8")
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=ENV,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stderr
    moved = le.load(tmp_path / "lamp.json")
    original = le.load(le.shipped_preset("three_lights"))
    assert moved.lights[2].position == (1.0, 2.5, 0.5) != original.lights[2].position
    saved = np.asarray(Image.open(tmp_path / "lamp.png"))
    assert saved.shape == (180, 320, 3)
    assert np.array_equal(saved, le.render(moved, (320, 180)))
    assert not np.array_equal(saved, le.render(original, (320, 180)))


def test_readme_example_runs(gl, tmp_path):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    (code,) = re.findall(r"^```python\n(.*?)^```", readme, re.M | re.S)
    assert len(code.strip().splitlines()) == 3
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=ENV,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stderr
    assert Image.open(tmp_path / "lamp.png").size == (640, 360)


# ---- rendering -----------------------------------------------------------------------------
def test_render_is_the_cli_image(gl, tmp_path):
    from lighteditor.cli import main

    for name in ("three_lights", "ogre_rows"):
        path = le.shipped_preset(name)
        out = tmp_path / f"{name}.png"
        assert main(["render", str(path), "-o", str(out), "--size", "96x54"]) == 0
        image = le.render(le.load(path), (96, 54))
        assert image.shape == (54, 96, 3) and image.dtype == np.uint8
        assert np.array_equal(np.asarray(Image.open(out)), image)
    out = tmp_path / "default.png"                   # the defaults agree too (1280 x 720)
    assert main(["render", str(le.shipped_preset("three_lights")), "-o", str(out)]) == 0
    assert np.array_equal(np.asarray(Image.open(out)), le.render(le.load(le.shipped_preset("three_lights"))))


def test_render_matches_a_fresh_renderer(gl):
    import inspect

    from lighteditor.gpu import renderer as rmod

    preset = le.load(le.shipped_preset("spot_stage"))
    fresh = rmod.Renderer(rmod.create_headless_context())
    kwargs = {}
    if "samples" in inspect.signature(fresh.render_image).parameters:
        kwargs["samples"] = getattr(rmod, "DEFAULT_SAMPLES", 1)
    assert np.array_equal(le.render(preset, (80, 45)), fresh.render_image(preset, (80, 45), **kwargs))


def test_render_linear_is_the_radiance_of_render(gl):
    from lighteditor.reference import encode, to_8bit

    preset = le.load(le.shipped_preset("three_lights"))
    lin = le.render_linear(preset, (64, 36), samples=1)
    assert lin.dtype == np.float32 and lin.shape == (36, 64, 3)
    img = le.render(preset, (64, 36), samples=1)
    assert np.abs(to_8bit(encode(lin.astype(np.float64), "srgb")).astype(int) - img).max() <= 1


def test_edits_in_place_are_rendered(gl):
    preset = le.load(le.shipped_preset("three_lights"))
    a = le.render(preset, (64, 36), samples=1)
    preset.lights[2].position = (-3.0, 1.0, 2.0)
    b = le.render(preset, (64, 36), samples=1)
    preset.lights[2].position = le.load(le.shipped_preset("three_lights")).lights[2].position
    assert not np.array_equal(a, b)
    assert np.array_equal(le.render(preset, (64, 36), samples=1), a)


def test_one_context_reused(gl):
    ctx, renderer = rendering._context(), rendering._renderer()
    le.render(le.Preset(), (8, 8))
    assert rendering._context() is ctx and rendering._renderer() is renderer


def test_render_checks_its_arguments(gl):
    preset = le.load(le.shipped_preset("three_lights"))
    preset.lights[1].intensity = -1.0
    with pytest.raises(le.PresetError, match=r"^lights\[1\]\.intensity: must be >= 0$"):
        le.render(preset, (8, 8))
    for size in ((0, 8), (8,), "8x8", (8.0, 8), (20000, 8)):
        with pytest.raises(ValueError, match="size"):
            le.render(le.Preset(), size)
    for samples in (0, 1.5, True):
        with pytest.raises(ValueError, match="samples"):
            le.render(le.Preset(), (8, 8), samples=samples)
    with pytest.raises(ValueError, match="budget"):
        le.render(le.Preset(), (8, 8), budget=0)
    assert le.render(le.Preset(), (np.int64(8), 4)).shape == (4, 8, 3)


def test_gpu_errors_are_render_errors(gl, tmp_path):
    preset = le.Preset(scene="model", model=str(tmp_path / "missing.glb"))
    with pytest.raises(le.RenderError, match="missing.glb"):
        le.render(preset, (8, 8))
    assert preset._repr_png_() is None


def test_no_gl_is_a_clear_error(monkeypatch):
    from lighteditor.gpu import renderer as rmod

    def fail():
        raise rmod.RenderError("no OpenGL 3.3 context available (EGL: none)")

    monkeypatch.setattr(rendering, "_ctx", None)
    monkeypatch.setattr(rendering, "_shared", None)
    monkeypatch.setattr(rmod, "create_headless_context", fail)
    with pytest.raises(le.NoContextError, match="no OpenGL 3.3 context.*install EGL"):
        le.render(le.Preset(), (8, 8))
    assert issubclass(le.NoContextError, le.RenderError)
    assert le.Preset()._repr_png_() is None          # Jupyter falls back to the text repr


def test_thumbnail_for_jupyter(gl):
    png = le.load(le.shipped_preset("spot_stage"))._repr_png_()
    assert Image.open(io.BytesIO(png)).size == rendering.THUMBNAIL_SIZE


def test_save_png(gl, tmp_path):
    image = le.render(le.Preset(), (16, 9))
    path = le.save_png(image, tmp_path / "x.png")
    assert np.array_equal(np.asarray(Image.open(path)), image)
    with pytest.raises(ValueError, match="uint8"):
        le.save_png(image.astype(np.float32), tmp_path / "y.png")
    with pytest.raises(OSError):
        le.save_png(image, tmp_path / "nope" / "x.png")


# ---- reference and compare -------------------------------------------------------------------
def test_reference_and_compare(gl):
    preset = le.load(le.shipped_preset("ogre_rows"))
    ref = le.render_reference(preset, (160, 90))
    assert ref.linear.dtype == np.float64 and ref.linear.shape == (90, 160, 3)
    assert ref.image.dtype == np.uint8 and ref.reliable.shape == (90, 160) and ref.reliable.mean() > 0.5
    c = le.compare(le.render(preset, (160, 90)), ref)
    assert c.max_error <= 1 and c.psnr > 40 and c.pixels == int(ref.reliable.sum())
    one = le.compare(le.render(preset, (160, 90), samples=1),
                     le.render_reference(preset, (160, 90), samples=1))
    assert one.max_error <= 1
    assert le.compare(ref, ref.image) == le.Comparison(0, float("inf"), c.pixels)
    assert "PSNR" in str(c)


def test_compare_plain_images():
    a = np.zeros((4, 5, 3), np.uint8)
    b = a.copy()
    b[1, 2, 0] = 3
    c = le.compare(a, b)
    assert c.max_error == 3 and c.pixels == 20
    assert c.psnr == pytest.approx(10 * np.log10(255 ** 2 / (9 / 60)))
    with pytest.raises(ValueError, match="differ in size"):
        le.compare(a, np.zeros((5, 4, 3), np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        le.compare(a.astype(float), a)


def test_reference_of_other_scenes(gl):
    preset = le.load(le.shipped_preset("three_lights"))       # the showcase
    from lighteditor import reference

    if hasattr(reference, "render_scene"):
        ref = le.render_reference(preset, (96, 54))
        assert ref.image.shape == (54, 96, 3)
        assert le.compare(le.render(preset, (96, 54)), ref).max_error <= 1
    else:
        with pytest.raises(NotImplementedError, match="'plane' scene"):
            le.render_reference(preset, (16, 9))


# ---- presets, tables, colours, glTF -------------------------------------------------------------
def test_presets_round_trip(tmp_path, example_doc):
    p = le.loads(json.dumps(example_doc))
    assert isinstance(p.lights[3], le.SpotLight) and p.lights[3].outer_cone_deg == 35
    le.save(p, tmp_path / "p.json")
    assert le.load(tmp_path / "p.json") == p == le.loads(le.dumps(p))
    with pytest.raises(le.PresetError, match="no such file"):
        le.load(tmp_path / "none.json")
    p.lights[0].color = (1.0, 1.0)
    with pytest.raises(le.PresetError, match=r"lights\[0\]\.color: must have 3 components"):
        le.dumps(p)
    with pytest.raises(le.PresetError, match="refusing to save"):
        le.save(p, tmp_path / "bad.json")
    assert not (tmp_path / "bad.json").exists()


def test_shipped_presets():
    names = [p.name for p in le.shipped_presets()]
    assert "three_lights.json" in names
    assert le.shipped_preset("three_lights") == le.shipped_preset("three_lights.json")
    with pytest.raises(KeyError, match="there are: .*three_lights"):
        le.shipped_preset("nope")


def test_ogre_lookups_both_ways():
    assert [r.distance for r in le.OGRE_TABLE][:3] == [7, 13, 20]
    for row in le.OGRE_TABLE:
        assert le.ogre_row(row.distance) is row
        assert le.ogre_match(le.Attenuation.ogre(row.distance)) is row
        assert le.ogre_match(row.coefficients) is row
    assert le.ogre_match(le.Attenuation(1.0, 0.1, 0.01)) is None
    with pytest.raises(KeyError, match="valid: 7, 13"):
        le.ogre_row(51)


def test_colours():
    assert le.kelvin_to_rgb(1000)[0] == 1.0 and le.kelvin_to_rgb(40000)[2] == 1.0
    with pytest.raises(ValueError, match="1000 K"):
        le.kelvin_to_rgb(500)
    for c in (0.0, 0.002, 0.2, 0.5, 1.0):
        assert le.srgb_to_linear(le.linear_to_srgb((c, c, c)))[0] == pytest.approx(c, abs=1e-12)
    assert le.linear_to_srgb((0.5, 0.5, 0.5))[0] == pytest.approx(0.7353569830524495)


def test_gltf_round_trip_and_warnings(tmp_path, example_doc):
    p = le.loads(json.dumps(example_doc))
    for name in ("l.gltf", "l.glb"):
        path = le.export_gltf(p, tmp_path / name)
        with warnings.catch_warnings():
            warnings.simplefilter("error")            # our own files map nothing
            assert le.import_gltf(path).lights == p.lights
    assert le.export_gltf(p.lights[1:2], tmp_path / "one.gltf").is_file()
    foreign = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
               "extensionsUsed": ["KHR_lights_punctual"],
               "extensions": {"KHR_lights_punctual": {"lights": [
                   {"type": "point", "range": 12.0}, {"type": "area"}]}},
               "nodes": [{"name": "bulb", "translation": [1, 2, 3],
                          "extensions": {"KHR_lights_punctual": {"light": 0}}},
                         {"extensions": {"KHR_lights_punctual": {"light": 1}}}]}
    f = tmp_path / "foreign.gltf"
    f.write_text(json.dumps(foreign))
    with pytest.warns(le.GltfImportWarning) as record:
        got = le.import_gltf(f, into=p)
    messages = [str(w.message) for w in record]
    assert any("inverse square" in m and "range 12" in m for m in messages)
    assert any("'area'" in m and "skipped" in m for m in messages)
    assert len(got.lights) == len(p.lights) + 1 and got.lights[-1].position == (1.0, 2.0, 3.0)
    assert len(p.lights) == 4                      # ``into`` itself is not changed
    bad = tmp_path / "bad.gltf"
    bad.write_text("{nope")
    with pytest.raises(le.GltfError):
        le.import_gltf(bad)
