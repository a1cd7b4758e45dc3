"""Production files (issue 28): transforms a file cannot mean end in one line naming the
node; instances at scale; models far from the origin. Files are written here
(tests/sheet_files.py)."""

from __future__ import annotations

import pytest

from lighteditor.io.models import load_mesh

from sheet_files import write_sheet
from test_surfaces import _preset


@pytest.mark.parametrize("nodes", [[{"mesh": 0, "matrix": [float("nan")] * 16}],
                                   [{"mesh": 0, "rotation": [0, float("inf"), 0, 1]}],
                                   [{"scale": [1e300] * 3, "children": [1]}, {"mesh": 0, "scale": [1e300] * 3}]],
                         ids=["NaN matrix", "infinite rotation", "overflowing product"])
def test_a_non_finite_transform_is_one_line_naming_the_node(tmp_path, nodes):
    import subprocess
    import sys

    from lighteditor.scene.presets import dumps

    f = write_sheet(tmp_path / "bad.glb", None, nodes=nodes)
    preset = tmp_path / "p.json"
    preset.write_text(dumps(_preset(f)))
    for args in (["check", str(preset)], ["render", str(preset), "-o", str(tmp_path / "x.png"), "--size", "16x12"],
                 ["import-gltf", str(f), "-o", str(tmp_path / "y.json"), "--scene"]):
        r = subprocess.run([sys.executable, "-c", "import sys; from lighteditor.cli import main; "
                            "sys.argv = ['lighteditor'] + sys.argv[1:]; sys.exit(main())", *args],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 1 and "Traceback" not in r.stderr, (args, r.stderr[-500:])
        assert "bad.glb" in r.stderr and "nodes[" in r.stderr and "not finite" in r.stderr, (args, r.stderr)


def test_a_node_scaled_to_nothing_is_skipped_with_a_note(tmp_path):
    f = write_sheet(tmp_path / "zero.glb", None, node={"scale": [0.0, 1.0, 1.0]}, floor=-0.6)
    mesh = load_mesh(f)
    assert len(mesh.indices) // 3 == 2                  # the floor alone
    assert "1 node with a singular transform (a scale of 0) is not drawn" in mesh.notes
