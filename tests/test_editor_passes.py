"""The editor's side of issue 19: the exposure slider (one drag, one undo step), a light's
group, View > Clipping drawn by the shader, and EXR screenshots with passes."""

from __future__ import annotations

import numpy as np
import pytest

from test_editor import drag, frames, key, screen

OpenEXR = pytest.importorskip("OpenEXR")


def _material_open(ed):
    from lighteditor.editor.panel import RECTS

    frames(ed, 2)                           # "Material, output and scene" is open by default
    return RECTS


def test_exposure_slider_is_one_undo_step_and_changes_the_view(ed):
    rects = _material_open(ed)
    assert "output.exposure_ev" in rects
    vx, vy, w, h = ed.viewport()
    before = screen(ed)[vy:vy + h, vx:vx + w].astype(int)
    drag(ed, "output.exposure_ev", 60)
    ev = ed.state.preset.exposure_ev
    assert ev > 0.5
    frames(ed, 3)
    after = screen(ed)[vy:vy + h, vx:vx + w].astype(int)
    assert after.mean() > before.mean() + 5                    # brighter
    key(ed, "Z", ctrl=True)
    assert ed.state.preset.exposure_ev == 0.0


def test_group_field_takes_valid_names_and_says_why_not(ed):
    from lighteditor.editor.panel import _set_group

    st = ed.state
    _set_group(st, 1, "light1", "key ")
    assert st.preset.lights[1].group == "key"
    _set_group(st, 2, "light2", "a.b")
    assert st.preset.lights[2].group == "" and "must not contain '.'" in st.last_error
    _set_group(st, 2, "light2", "key")
    assert st.preset.lights[2].group == "key"
    key(ed, "Z", ctrl=True)
    assert st.preset.lights[2].group == "" and st.preset.lights[1].group == "key"


def test_clipping_overlay_in_the_view(ed):
    s = ed.state.settings
    ed.state.edit("exposure").exposure_ev = 3.0          # much of the floor clips
    vx, vy, w, h = ed.viewport()

    def magenta():
        frames(ed, 3)
        v = screen(ed)[vy:vy + h, vx:vx + w]
        return ((v[..., 0] > 250) & (v[..., 1] < 5) & (v[..., 2] > 250)).mean()

    assert magenta() < 0.001
    s.clipping = True
    try:
        assert magenta() > 0.02
    finally:
        s.clipping = False


def test_exr_screenshot_with_passes(ed, tmp_path):
    from lighteditor.gpu.renderer import Renderer

    s = ed.state.settings
    s.screenshot_format, s.screenshot_passes, s.screenshot_samples = "exr", True, 2
    ed.state.preset.lights[1].group = "key"
    ed.state.preset.lights[2].group = "key"
    try:
        path = ed.screenshot()
    finally:
        s.screenshot_format, s.screenshot_passes, s.screenshot_samples = "png", False, 4
    assert path is not None and path.suffix == ".exr" and path.parent == tmp_path, ed.state.last_error
    ch = OpenEXR.File(str(path), separate_channels=True).channels()
    groups = {n.split(".")[0] for n in ch if "." in n}
    assert "key" in groups and "background" in groups
    vx, vy, w, h = ed.viewport()
    beauty = np.stack([ch[c].pixels for c in "RGB"], axis=-1)
    assert beauty.shape == (h, w, 3)
    whole = Renderer(ed.ctx).render_float(ed.view_preset(), (w, h), 2, clamp=False)
    assert np.abs(beauty - whole).max() < 0.02               # the same scene, culled by groups
