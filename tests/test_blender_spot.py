"""Blender's spot blend against Cycles (issue 41, item 3): Blender builds a floor under one spot
(tests/blender/spot_cycles.py), Cycles renders it (direct light only, a Diffuse BSDF, shadows
and soft falloff off, a narrow pixel filter) and Blender writes it as USD; we open that stage
and draw its spot, Lambert only, at pixel centres. Where the spot lights the floor, ours is
Cycles' picture times 1/683 (our photometry is its radiometry: the one scale fitted equals it),
the smooth edge within 2 % at every pixel; the seed's linear edge in its place is 10-30 % off."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from test_blender import _bpy_python

pytest.importorskip("pxr", reason="usd-core is a test extra (pip install '.[test]')")
OpenEXR = pytest.importorskip("OpenEXR")
SCRIPT = Path(__file__).resolve().parent / "blender" / "spot_cycles.py"
W, H = 160, 90


@pytest.mark.parametrize("size, blend", [(60.0, 0.15), (90.0, 0.6)])
def test_a_blender_spot_matches_cycles(tmp_path, size, blend):
    from lighteditor.api import render_linear
    from lighteditor.io.usd.scene import open_usd_scene

    r = subprocess.run([_bpy_python(), str(SCRIPT), str(tmp_path), str(W), str(H), str(size), str(blend)],
                       capture_output=True, text=True, timeout=600)
    assert "DONE" in r.stdout, (r.stdout[-2000:], r.stderr[-2000:])
    cycles = np.asarray(OpenEXR.File(str(tmp_path / "cycles.exr"), separate_channels=True).channels()["R"].pixels,
                        dtype=np.float64)
    preset, _ = open_usd_scene(tmp_path / "scene.usda")
    preset.material.specular = (0.0, 0.0, 0.0)              # Lambert only, as the Diffuse BSDF
    preset.lights = [x for x in preset.lights if x.type == "spot"]
    assert len(preset.lights) == 1 and preset.lights[0].cone_falloff == "smooth"
    lit = cycles > 0.02 * cycles.max()
    assert lit.sum() > 1000

    def off(falloff: str):
        preset.lights[0].cone_falloff = falloff
        ours = render_linear(preset, (W, H), samples=1).astype(np.float64)[..., 0]
        scale = float(np.median(cycles[lit] / ours[lit]))
        return scale, np.abs(scale * ours - cycles)[lit] / cycles[lit]

    scale, rel = off("smooth")
    assert scale * 683.0 == pytest.approx(1.0, abs=1e-3)
    assert np.percentile(rel, 95) < 0.005 and rel.max() < 0.02, (np.percentile(rel, 95), rel.max())
    _, linear = off("linear")
    assert np.percentile(linear, 95) > 0.1                 # the edge matters
