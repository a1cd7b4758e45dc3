"""Renders a compositor can use (issue 19): light groups and their passes, OpenEXR files,
exposure and the clipping overlay. Each pass is checked against the float64 reference
of a preset built here by hand with only that group's lights (not through
gpu/light_groups.py's own split), and the EXR files are read back with the OpenEXR
bindings, not with our writer's code."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.cli import main
from lighteditor.gpu.renderer import Renderer
from lighteditor.scene.groups import group_problem, light_groups
from lighteditor.scene.lights import (AmbientLight, Attenuation, Camera, DirectionalLight, PointLight, Preset,
                                      SpotLight)
from lighteditor.scene.presets import PresetError, dumps, loads

SIZE = (160, 90)
OpenEXR = pytest.importorskip("OpenEXR")


def grouped_scene() -> Preset:
    return Preset(name="groups", scene="showcase", camera=Camera(position=(0, 6, 12), target=(0, 0.5, 0)),
                  background=(0.02, 0.03, 0.04),
                  lights=[AmbientLight(color=(0.04, 0.04, 0.05), name="fill", group="env"),
                          DirectionalLight(color=(0.5, 0.5, 0.45), direction=(-0.3, -1, -0.2), name="sun",
                                           group="env", cast_shadows=True),
                          PointLight(color=(1, 0.6, 0.3), position=(2, 1.5, 1), name="lamp", group="key",
                                     attenuation=Attenuation.ogre(13), cast_shadows=True),
                          SpotLight(color=(0.3, 0.6, 1), position=(-2, 5, -1), direction=(0.3, -1, 0.1),
                                    name="rim", inner_cone_deg=20, outer_cone_deg=40),
                          PointLight(color=(2.0, 1.9, 1.8), position=(0, 2.5, 2), name="hot", group="key",
                                     attenuation=Attenuation.ogre(20))])


def only(preset: Preset, names: set[str], background=(0.0, 0.0, 0.0)) -> Preset:
    p = preset.copy()
    p.lights = [x for x in p.lights if x.name in names]
    p.background = background
    return p


# ---- groups and the format -----------------------------------------------------------------
def test_groups_are_named_as_documented():
    lights = [PointLight(name="lamp"), PointLight(name="lamp"), PointLight(name="a", group="lamp"),
              PointLight(), AmbientLight(name="background"), SpotLight(name="x.y")]
    assert list(light_groups(lights).items()) == [
        ("lamp_2", [0]), ("lamp_3", [1]), ("lamp", [2]), ("point 3", [3]), ("ambient 4", [4]), ("x_y", [5])]
    assert group_problem("key") is None
    for bad in ("", " key", "a.b", "beauty", "Background", "x" * 65, "tab\there"):
        assert group_problem(bad)


def test_version_3_holds_groups_and_exposure_and_older_versions_refuse_them(example_doc):
    p = grouped_scene()
    p.exposure_ev = -1.5
    text = dumps(p)
    doc = json.loads(text)
    assert doc["version"] == 3 and doc["output"]["exposure_ev"] == -1.5
    assert [x.get("group") for x in doc["lights"]] == ["env", "env", "key", None, "key"]
    back = loads(text)
    assert [x.group for x in back.lights] == [x.group for x in p.lights] and back.exposure_ev == -1.5
    example_doc["lights"][0]["group"] = "key"
    with pytest.raises(PresetError, match=r'lights\[0\]\.group: needs "version": 3'):
        loads(json.dumps(example_doc), "scene.json")
    example_doc["version"] = 3
    for bad, why in ((7, "must be a string"), ("a.b", "must not contain '.'"), ("", "must not be empty")):
        example_doc["lights"][0]["group"] = bad
        with pytest.raises(PresetError, match=rf"scene\.json: lights\[0\]\.group: {why}"):
            loads(json.dumps(example_doc), "scene.json")
    assert json.loads(dumps(Preset()))["version"] == 1              # saved as the lowest that holds it


# ---- passes ------------------------------------------------------------------------------------
def test_passes_sum_to_the_beauty_and_each_matches_its_own_reference(gl_ctx):
    from lighteditor.gpu.light_groups import render_passes

    p = grouped_scene()
    r = Renderer(gl_ctx)
    out = render_passes(r, p, SIZE)
    assert list(out) == ["beauty", "env", "key", "rim", "background"]
    total = sum(v.astype(np.float64) for k, v in out.items() if k != "beauty")
    assert np.abs(total - out["beauty"]).max() <= 1e-6 * max(1.0, float(total.max()))
    cases = {"env": only(p, {"fill", "sun"}), "key": only(p, {"lamp", "hot"}), "rim": only(p, {"rim"}),
             "background": only(p, set(), p.background)}
    for name, scene in cases.items():
        expected = ref.render_scene(scene, *SIZE)
        got = ref.to_8bit(ref.encode(out[name].astype(np.float64), scene.encoding))
        diff = np.abs(got.astype(int) - expected.image8.astype(int)).max(axis=-1)
        assert expected.reliable.mean() > 0.4
        assert diff[expected.reliable].max() <= 1, name
    # the beauty is the whole scene, within the budget
    whole = ref.render_scene(p, *SIZE)
    got = ref.to_8bit(ref.encode(out["beauty"].astype(np.float64), p.encoding))
    assert np.abs(got.astype(int) - whole.image8.astype(int)).max(axis=-1)[whole.reliable].max() <= 1
    assert (out["key"] > 1.0).any()                     # unclamped: the hot light is over 1


def test_passes_of_many_culled_lights_add_up_within_the_budget(gl_ctx):
    from lighteditor.bench import generated_scene
    from lighteditor.gpu.light_groups import render_passes

    p = generated_scene(40, (7, 13, 20), area=12.0, seed=5)
    for i, x in enumerate(p.lights):
        x.group = f"g{i % 4}"
    out = render_passes(Renderer(gl_ctx), p, SIZE)
    assert list(out)[1:] == ["g0", "g1", "g2", "g3", "background"]
    whole = ref.render_scene(p, *SIZE)
    got = ref.to_8bit(ref.encode(out["beauty"].astype(np.float64), p.encoding))
    assert np.abs(got.astype(int) - whole.image8.astype(int)).max(axis=-1)[whole.reliable].max() <= 1
    g1 = only(p, {x.name for x in p.lights if x.group == "g1"})
    expected = ref.render_scene(g1, *SIZE)
    got = ref.to_8bit(ref.encode(out["g1"].astype(np.float64), p.encoding))
    assert np.abs(got.astype(int) - expected.image8.astype(int)).max(axis=-1)[expected.reliable].max() <= 1


def test_api_render_passes(gl_ctx):
    import lighteditor as le

    out = le.render_passes(grouped_scene(), SIZE, samples=1)
    assert set(out) == {"beauty", "env", "key", "rim", "background"}
    assert all(v.dtype == np.float32 and v.shape == (90, 160, 3) for v in out.values())


# ---- EXR files -----------------------------------------------------------------------------------
def _write(tmp_path, preset: Preset, name="scene.json") -> str:
    f = tmp_path / name
    f.write_text(dumps(preset))
    return str(f)


def test_render_writes_linear_exr_read_back_by_the_bindings(tmp_path, capsys):
    p = grouped_scene()
    f = _write(tmp_path, p)
    out = tmp_path / "out.exr"
    assert main(["render", f, "-o", str(out), "--size", "160x90", "--samples", "1"]) == 0
    exr = OpenEXR.File(str(out), separate_channels=True)
    ch = exr.channels()
    assert sorted(ch) == ["B", "G", "R"] and ch["R"].pixels.dtype == np.float32
    rgb = np.stack([ch[c].pixels for c in "RGB"], axis=-1)
    assert rgb.shape == (90, 160, 3) and rgb.max() > 1.0          # linear, unclamped
    h = exr.header()
    assert h["lighteditorPreset"] == "groups" and h["lighteditorSamples"] == 1
    assert "position [0.0, 6.0, 12.0]" in h["lighteditorCamera"] and "not applied" in h["comments"]
    expected = ref.render_scene(p, *SIZE)
    got = ref.to_8bit(ref.encode(rgb.astype(np.float64), "srgb"))
    assert np.abs(got.astype(int) - expected.image8.astype(int)).max(axis=-1)[expected.reliable].max() <= 1


def test_render_passes_exr_layers_add_up_to_the_beauty(tmp_path):
    f = _write(tmp_path, grouped_scene())
    out = tmp_path / "passes.exr"
    assert main(["render", f, "-o", str(out), "--size", "160x90", "--samples", "2", "--passes"]) == 0
    ch = OpenEXR.File(str(out), separate_channels=True).channels()
    layers = {"env", "key", "rim", "background"}
    assert set(ch) == {"R", "G", "B"} | {f"{g}.{c}" for g in layers for c in "RGB"}
    for c in "RGB":
        total = sum(ch[f"{g}.{c}"].pixels.astype(np.float64) for g in layers)
        assert np.abs(total - ch[c].pixels).max() <= 1e-6 * max(1.0, float(total.max()))
    half = tmp_path / "half.exr"
    assert main(["render", f, "-o", str(half), "--size", "160x90", "--samples", "1", "--half"]) == 0
    assert OpenEXR.File(str(half), separate_channels=True).channels()["R"].pixels.dtype == np.float16


def test_exposure_is_recorded_not_applied_in_exr(tmp_path):
    p = grouped_scene()
    files = []
    for ev in (0.0, 2.0):
        p.exposure_ev = ev
        f = _write(tmp_path, p, f"ev{ev}.json")
        files.append(tmp_path / f"ev{ev}.exr")
        assert main(["render", f, "-o", str(files[-1]), "--size", "160x90", "--samples", "1"]) == 0
    a, b = (OpenEXR.File(str(x), separate_channels=True) for x in files)
    assert np.array_equal(a.channels()["R"].pixels, b.channels()["R"].pixels)
    assert b.header()["lighteditorExposureEV"] == 2.0


@pytest.mark.parametrize("args, message", [
    (["-o", "{tmp}/out.tif"], "unknown image type '.tif': use .png or .exr"),
    (["-o", "{tmp}/out"], "unknown image type '(no extension)'"),
    (["-o", "{tmp}/out.png", "--passes"], "--passes writes OpenEXR: give an .exr name"),
    (["-o", "{tmp}/out.png", "--half"], "--half writes OpenEXR"),
])
def test_bad_outputs_are_one_line_and_write_nothing(tmp_path, capsys, args, message):
    f = _write(tmp_path, grouped_scene())
    before = set(tmp_path.iterdir())
    assert main(["render", f, *[a.format(tmp=tmp_path) for a in args], "--size", "32x18"]) == 1
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert set(tmp_path.iterdir()) == before


def test_a_group_that_is_not_a_string_is_one_line_naming_file_and_field(tmp_path, capsys):
    doc = json.loads(dumps(grouped_scene()))
    doc["lights"][2]["group"] = ["key"]
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(doc))
    assert main(["render", str(f), "-o", str(tmp_path / "x.exr"), "--passes", "--size", "32x18"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.endswith("bad.json: lights[2].group: must be a string, got a list") and "\n" not in err
    assert not (tmp_path / "x.exr").exists()


# ---- exposure and clipping ---------------------------------------------------------------------
@pytest.mark.parametrize("ev", [-1.0, 1.5])
def test_exposure_matches_the_reference(renderer, ev):
    p = grouped_scene()
    p.exposure_ev = ev
    img = renderer.render_image(p, SIZE)
    expected = ref.render_scene(p, *SIZE)
    assert np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)[expected.reliable].max() <= 1
    p.exposure_ev = 0.0
    assert np.abs(renderer.render_image(p, SIZE).astype(int) - img.astype(int)).max() > 20


def test_exposure_with_anti_aliasing_clamps_the_exposed_samples(renderer):
    p = grouped_scene()
    p.exposure_ev = -2.0
    img = renderer.render_image(p, SIZE, samples=4)
    expected = ref.render_scene(p, *SIZE, samples=4)
    assert np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)[expected.reliable].max() <= 1


def test_clipping_overlay_marks_exactly_the_pixels_at_255(renderer):
    p = grouped_scene()
    plain = renderer.render_image(p, SIZE)
    renderer.clipping = True
    try:
        marked = renderer.render_image(p, SIZE)
    finally:
        renderer.clipping = False
    clips = (plain == 255).any(axis=-1)
    assert 0.001 < clips.mean() < 0.5
    stripes = ((marked == (255, 0, 255)).all(axis=-1)) | ((marked == 0).all(axis=-1))
    assert stripes[clips].all() and ((marked == (255, 0, 255)).all(axis=-1))[clips].any()
    assert np.array_equal(marked[~clips], plain[~clips])
