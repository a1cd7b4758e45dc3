"""A Blender scene opens as Blender shows it (issue 42): Blender builds a floor and a box under
a 500 W spot and a sun (tests/blender/view_agx.py), Cycles renders it (direct light, shadows
off) and Blender saves the render through its AgX view as an 8-bit PNG and as scene-linear
EXR, and writes the scene as USD. Our AgX (Blender's config through OCIO, lighteditor/color/)
of Cycles' own EXR is Blender's PNG within 1 code at every pixel: the view is Blender's,
whatever the lighting. The stage opened whole (import-usd --scene) comes up in AgX and our
render of it is Blender's PNG within a few codes where the lighting agrees (off the outlines,
where Cycles' pixel filter and our pixel centres see different surfaces); Standard clips
almost a third of it, AgX nothing."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from test_blender import _bpy_python

pytest.importorskip("pxr", reason="usd-core is a test extra (pip install '.[test]')")
pytest.importorskip("PyOpenColorIO")
OpenEXR = pytest.importorskip("OpenEXR")
SCRIPT = Path(__file__).resolve().parent / "blender" / "view_agx.py"
W, H, SAMPLES = 160, 90, 128


@pytest.fixture(scope="module")
def blender_render(tmp_path_factory):
    out = tmp_path_factory.mktemp("view_agx")
    r = subprocess.run([_bpy_python(), str(SCRIPT), str(out), str(W), str(H), str(SAMPLES)],
                       capture_output=True, text=True, timeout=900, cwd=SCRIPT.parent)
    assert "DONE" in r.stdout, (r.stdout[-2000:], r.stderr[-2000:])
    return out


def _png(path: Path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_our_agx_of_cycles_radiance_is_blenders_png(blender_render):
    from lighteditor.color import ViewSpec, resolve
    from lighteditor.reference import to_8bit

    f = OpenEXR.File(str(blender_render / "linear.exr"), separate_channels=True).channels()
    linear = np.stack([np.asarray(f[c].pixels, np.float64) for c in "RGB"], axis=-1)
    png = _png(blender_render / "agx.png")
    ours = to_8bit(resolve(ViewSpec("AgX", config="blender")).apply(np.maximum(linear, 0.0))).astype(int)
    assert np.abs(ours - png).max() <= 1
    assert (linear.max(axis=-1) > 1.0).mean() > 0.2        # the scene is bright: a clip would show


def test_the_stage_opens_in_agx_and_looks_as_blender_shows_it(blender_render):
    from lighteditor.api import render
    from lighteditor.io.usd.scene import open_usd_scene

    preset, msgs = open_usd_scene(blender_render / "scene.usda")
    assert (preset.view, preset.color_config) == ("AgX", "blender")
    assert any("view AgX" in m and "Blender" in m for m in msgs)
    preset.material.specular = (0.0, 0.0, 0.0)            # Lambert only, as the Diffuse BSDF
    png = _png(blender_render / "agx.png")
    ours = render(preset, (W, H), samples=1).astype(int)
    grey = png[..., 0].astype(float)
    jump = np.zeros(grey.shape, bool)
    dx, dy = np.abs(np.diff(grey, axis=1)) > 6, np.abs(np.diff(grey, axis=0)) > 6
    jump[:, 1:] |= dx
    jump[:, :-1] |= dx
    jump[1:] |= dy
    jump[:-1] |= dy
    d = np.abs(ours - png).max(axis=-1)[~jump]
    assert np.median(d) <= 1 and np.percentile(d, 99) <= 3, (np.median(d), np.percentile(d, 99))
    assert (ours >= 255).any(axis=-1).mean() < 0.001
    standard = preset.copy()
    standard.view = "standard"
    assert (render(standard, (W, H), samples=1) >= 255).any(axis=-1).mean() > 0.25
