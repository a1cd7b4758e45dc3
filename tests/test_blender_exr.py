"""Blender reads our passes EXR (issue 19): it finds the beauty as its Combined pass and
each light group as a pass of its own, and compositing the Combined pass at the image's
size gives back the beauty's pixel values (written by Blender, read with OpenEXR)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from lighteditor.cli import main
from lighteditor.scene.presets import dumps
from test_blender import _bpy_python
from test_passes import grouped_scene

OpenEXR = pytest.importorskip("OpenEXR")
SCRIPT = Path(__file__).resolve().parent / "blender" / "exr_load.py"


def test_blender_loads_the_passes_exr_with_its_beauty(tmp_path):
    exe = _bpy_python()
    f = tmp_path / "scene.json"
    f.write_text(dumps(grouped_scene()))
    ours = tmp_path / "passes.exr"
    assert main(["render", str(f), "-o", str(ours), "--size", "200x120", "--samples", "1", "--passes"]) == 0
    back = tmp_path / "blender.exr"
    r = subprocess.run([exe, str(SCRIPT), "--", str(ours), str(back), "200", "120"], capture_output=True,
                       text=True, timeout=600)
    line = next((x for x in r.stdout.splitlines() if x.startswith("RESULT ")), None)
    assert line, (r.stdout + r.stderr)[-2000:]
    got = json.loads(line[len("RESULT "):])
    assert got["type"] == "MULTILAYER"
    assert {"Combined", "env", "key", "rim", "background"} <= set(got["outputs"])
    theirs = OpenEXR.File(str(back), separate_channels=True).channels()
    mine = OpenEXR.File(str(ours), separate_channels=True).channels()
    for c in "RGB":
        assert theirs[c].pixels.shape == (120, 200)
        np.testing.assert_allclose(theirs[c].pixels, mine[c].pixels, rtol=1e-6, atol=1e-7)
