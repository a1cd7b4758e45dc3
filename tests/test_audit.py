"""Which lights matter (issue 33): every light's visible footprint against the float64
reference (removing each light alone, counted in the reference's own images), a light that
changes nothing for each reason (out of view with a short reach, zero intensity, disabled,
aimed at the sky, an ambient light too faint, under the plane) at zero exactly where the
reference says zero, the bounds skipping lights without drawing them, the command line, the
Python API and the editor."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.footprints import audit
from lighteditor.gpu.culling import encode_output
from lighteditor.scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    PointLight,
    Preset,
    SpotLight,
)

SIZE = (96, 64)


def rig() -> Preset:
    return Preset(scene="plane", camera=Camera(position=(0.0, 7.0, 9.0), target=(0.0, 0.0, 0.0)),
                  background=(0.02, 0.02, 0.03), lights=[
        AmbientLight(name="fill", color=(0.03, 0.03, 0.03)),
        PointLight(name="key", position=(-1.0, 2.0, 0.5), attenuation=Attenuation.ogre(20)),
        SpotLight(name="spot", position=(2.0, 3.0, -1.0), direction=(0.0, -1.0, 0.2), inner_cone_deg=20,
                  outer_cone_deg=30, intensity=2.0),
        DirectionalLight(name="sun", color=(0.2, 0.2, 0.25), direction=(0.3, -1.0, -0.2)),
        PointLight(name="far", position=(40.0, 1.0, 0.0), attenuation=Attenuation.ogre(7)),   # out of view, short reach
        PointLight(name="zero", position=(0.0, 2.0, 0.0), intensity=0.0),
        PointLight(name="off", position=(1.0, 2.0, 1.0), enabled=False),
        SpotLight(name="sky", position=(0.0, 1.0, 0.0), direction=(0.1, 1.0, 0.0), inner_cone_deg=20,
                  outer_cone_deg=40),                                                          # aimed away
        AmbientLight(name="faint", color=(0.0004, 0.0004, 0.0004)),
        PointLight(name="under", position=(0.5, -1.0, 0.0)),                                   # below the plane
    ])


def reference_footprints(p: Preset) -> list[tuple[int, float]]:
    """(pixels, max steps) per light from the reference's own images: all lights, then each removed."""
    k = 2.0 ** p.exposure_ev
    full = encode_output(ref.render_scene(p, *SIZE).linear, p.encoding, k)
    out = []
    for i, x in enumerate(p.lights):
        if not x.enabled:
            out.append((0, 0.0))
            continue
        q = p.copy()
        del q.lights[i]
        change = ((full - encode_output(ref.render_scene(q, *SIZE).linear, p.encoding, k)) * 255.0).max(axis=-1)
        out.append((int((change >= 0.5).sum()), float(change.max())))
    return out


def test_footprints_agree_with_the_reference_and_say_why_a_light_changes_nothing(renderer):
    p = rig()
    a = audit(renderer, p, SIZE)
    want = reference_footprints(p)
    by = {x.name: x for x in a.lights}
    for fp, (pixels, steps) in zip(a.lights, want):
        if pixels == 0:
            assert fp.pixels == 0, (fp.name, fp.pixels)              # zero exactly where the reference says so
        else:
            assert abs(fp.pixels - pixels) <= max(3, 0.01 * pixels), (fp.name, fp.pixels, pixels)
            assert fp.max_steps == pytest.approx(steps, abs=0.6), fp.name
    assert all(by[n].visible for n in ("fill", "key", "spot", "sun"))
    reasons = {n: by[n].reason for n in ("far", "zero", "off", "sky", "faint", "under")}
    assert reasons["far"] == "out of view" and reasons["zero"].startswith("zero intensity")
    assert reasons["off"] == "disabled" and reasons["sky"].startswith("facing away")
    assert reasons["under"].startswith("facing away") and reasons["faint"] == "below half a step"
    # the bounds settled the far, sky and under lights without drawing them
    assert not by["far"].drawn and not by["sky"].drawn and not by["under"].drawn and by["key"].drawn
    assert a.visible_per_pixel.shape == (SIZE[1], SIZE[0]) and a.visible_per_pixel.max() >= 3


def test_exposure_and_linear_encoding_count_in_the_output_steps(renderer):
    p = rig()
    p.lights = p.lights[:3]
    p.exposure_ev, p.encoding = -2.0, "linear"
    a = audit(renderer, p, SIZE)
    for fp, (pixels, _) in zip(a.lights, reference_footprints(p)):
        assert abs(fp.pixels - pixels) <= max(3, 0.01 * pixels), fp.name


def test_the_command_line_and_the_api(tmp_path):
    import lighteditor as le

    p = rig()
    f = tmp_path / "rig.json"
    le.save(p, f)
    out = subprocess.run([sys.executable, "-m", "lighteditor", "audit", str(f), "--size", "96x64", "--json"],
                         capture_output=True, text=True, check=True).stdout
    doc = json.loads(out)
    assert doc["size"] == [96, 64] and len(doc["lights"]) == len(p.lights)
    assert set(doc["lights"][0]) == {"index", "name", "type", "pixels", "max_steps", "enabled", "reason"}
    assert doc["lights"][6]["enabled"] is False and doc["lights"][6]["pixels"] == 0
    table = subprocess.run([sys.executable, "-m", "lighteditor", "audit", str(f), "--size", "96x64"],
                           capture_output=True, text=True, check=True).stdout
    assert "no visible effect: out of view" in table and "6 with no visible effect" in table
    got = le.audit(p, (96, 64))
    assert [x.pixels for x in got.lights] == [x["pixels"] for x in doc["lights"]]
    bad = subprocess.run([sys.executable, "-m", "lighteditor", "audit", str(tmp_path / "none.json")],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "none.json" in bad.stderr


# ---- the editor: the light list's footprints, Edit > Select lights with no visible effect ----
def _at_rest(ed, limit=200):
    """Frames at rest until the footprints are measured for the preset as it is."""
    from tests.test_editor import frames

    for _ in range(limit):
        ed._last_input = -1e9
        frames(ed)
        if ed.footprints.current(ed.state):
            return ed.footprints.audit
    raise AssertionError(f"no audit after {limit} frames: {ed.footprints.error or ed.footprints.progress}")


def test_editor_greys_lights_with_no_visible_effect_and_deletes_them_in_one_step(ed, tmp_path):
    import lighteditor as le
    from lighteditor.editor import footprint_view
    from lighteditor.editor.panel import RECTS
    from tests.test_editor import click, frames, key

    f = tmp_path / "rig.json"
    le.save(rig(), f)
    assert ed.state.open(f)
    a = _at_rest(ed)
    names = [x.name for x in ed.state.preset.lights]
    silent = [x.name for x in a.lights if not x.visible]
    assert set(silent) == {"far", "zero", "off", "sky", "faint", "under"}
    # the audit is of the viewport's view: the same counts as lighteditor.audit at its size
    p = ed.state.preset.copy()
    direct = audit(ed.footprints._renderer, p, a.size)
    assert [x.pixels for x in direct.lights] == [x.pixels for x in a.lights]
    # greyed, the figure says "none", the tooltip says why
    frames(ed, 2)
    far = names.index("far")
    assert footprint_view.row_begin(ed.state, far) is True
    from imgui_bundle import imgui

    imgui.pop_style_color()
    x0, y0, x1, y1 = RECTS[f"row{far}"]
    ed.on_mouse_move((x0 + x1) / 2, (y0 + y1) / 2, 0, 0)
    frames(ed, 3)
    # Edit > Select lights with no visible effect, then Delete: one undo step
    label, ready = footprint_view.select_label(ed.state)
    assert ready and label.endswith("(6)")
    footprint_view.select_silent(ed.state)
    assert {names[i] for i in ed.state.marked} == set(silent)
    frames(ed, 2)
    key(ed, "DELETE")
    assert [x.name for x in ed.state.preset.lights] == [n for n in names if n not in silent]
    assert not ed.state.marked and ed.state.history.undo_label.startswith("delete 6 lights")
    key(ed, "Z", ctrl=True)
    assert [x.name for x in ed.state.preset.lights] == names
    # a click on a row selects that light alone again
    footprint_view.select_silent(ed.state) if ed.footprints.current(ed.state) else _at_rest(ed)
    click(ed, f"row{names.index('key')}")
    assert not ed.state.marked and ed.state.selected == names.index("key")


def test_light_complexity_view_counts_lights_shaded_and_visible(ed, tmp_path):
    import shutil

    from lighteditor.gpu.complexity import lights_shaded
    from tests.test_editor import ROOT, frames, screen

    many = tmp_path / "many.json"
    shutil.copy(ROOT / "presets" / "hundred_short.json", many)
    assert ed.state.open(many)
    s = ed.state.settings
    s.complexity = "shaded"
    ed.state.changed_view()
    frames(ed, 3)
    view = ed.complexity
    assert view.showing == "shaded" and ed.renderer.heatmap
    gw, gh = ed.gl_viewport()[2:]
    counts = lights_shaded(ed.footprints._renderer or ed.renderer, ed.state.preset, (gw, gh))
    assert view.shaded[0] == pytest.approx(float(counts.mean()), rel=0.02)
    assert 0 < view.shaded[0] < len(ed.state.preset.lights)          # culled: far fewer than all
    vx, vy, w, h = ed.viewport()
    img = screen(ed)[vy:vy + h, vx:vx + w]
    assert img.reshape(-1, 3).std(axis=0).max() > 10                  # false colour, not flat
    s.complexity = "visible"
    ed.state.changed_view()
    a = _at_rest(ed, 400)
    frames(ed, 2)
    assert view.showing == "visible" and view.visible[0] == pytest.approx(float(a.visible_per_pixel.mean()))
    assert view.visible[0] < view.shaded[0]         # what culling could still skip
    assert "Light complexity" in ed.layout.rects
    s.complexity = "off"
    ed.state.changed_view()
    frames(ed, 2)
    assert view.showing == "off" and not ed.renderer.heatmap


def test_each_light_is_drawn_alone_over_only_its_rectangle_and_finds_what_the_whole_frame_finds(gl_ctx):
    """Issue 43 item 8: a light drawn alone over only the rectangle its bounds leave it gives the
    footprint a whole frame of it alone gives (the oracle here: render_float of each light alone,
    the whole frame, one pixel at a time), on the rig, hundred_short and a model on its ground
    (the shadow cache's passes, scissored too); and the rectangles are smaller than the frame."""
    from lighteditor.footprints.footprint import audit_steps
    from lighteditor.gpu.renderer import Renderer
    from lighteditor.io.preset_files import load
    from lighteditor.io.resources import data_dir
    from tests.test_bench_scenes import model_scenes

    model = model_scenes(600)[0]
    model.ground = True
    size = (120, 80)
    for name, p in [("rig", rig()), ("hundred_short", load(data_dir("presets") / "hundred_short.json")),
                    ("model", model)]:
        r = Renderer(gl_ctx)
        steps = audit_steps(r, p, size)
        while True:
            try:
                next(steps)
            except StopIteration as done:
                a = done.value
                break
        k = 2.0 ** p.exposure_ev
        r.strategy = "exact"
        full = r.render_float(p, size).astype(np.float64)
        dark = p.copy()
        dark.lights, dark.background = [], (0.0, 0.0, 0.0)
        emission = r.render_float(dark, size).astype(np.float64)
        enc_full = encode_output(full, p.encoding, k)
        drawn = [f for f in a.lights if f.drawn]
        assert drawn, name
        for f in drawn:
            alone = dark.copy()
            alone.lights = [p.lights[f.index]]
            c = r.render_float(alone, size).astype(np.float64) - emission
            change = (np.abs(enc_full - encode_output(np.maximum(full - c, 0.0), p.encoding, k)) * 255.0).max(-1)
            assert (f.pixels, f.max_steps) == (int((change >= 0.5).sum()), round(float(change.max()), 4)), \
                (name, f.name)
        shaded = sum(f.shaded for f in drawn) / (len(drawn) * size[0] * size[1])
        # each light's own part (the model's one lamp reaches all of the view)
        assert 0.0 < shaded <= {"rig": 0.9, "hundred_short": 0.6, "model": 1.0}[name], (name, shaded)
        print(name, len(drawn), round(shaded, 3))
