"""The restructure into subpackages (issue 15) changed nothing for users: every shipped
preset, and a model scene with shadows, renders byte-identical to the last commit before
the move, through the command line, single-sample and anti-aliased; glTF export, preset
saving and ``check`` write the same bytes and print the same lines.

The old code is recomputed here, not stored: ``git archive`` of BEFORE_MOVE into a
temporary folder, run in its own process beside the current tree's, on the same machine
and GL. Where the clone has no git or not that commit (a shallow clone), the test skips.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BEFORE_MOVE = "31141f9"      # main before issue 15: 27 modules side by side in lighteditor/

MODEL_OBJ = """# two boxes, one on top of the other's corner (written by hand for this test)
v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
v -1 1 -1
v 1 1 -1
v 1 1 1
v -1 1 1
v 0.5 1 0.5
v 1.5 1 0.5
v 1.5 1 1.5
v 0.5 1 1.5
v 0.5 2 0.5
v 1.5 2 0.5
v 1.5 2 1.5
v 0.5 2 1.5
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
f 9 11 10
f 9 12 11
f 13 14 15
f 13 15 16
f 9 10 14
f 9 14 13
f 10 11 15
f 10 15 14
f 11 12 16
f 11 16 15
f 12 9 13
f 12 13 16
"""


def _old_tree(tmp: Path) -> Path:
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("no git checkout: cannot recompute the images from before the move")
    ok = subprocess.run(["git", "cat-file", "-e", f"{BEFORE_MOVE}^{{commit}}"], cwd=ROOT,
                        capture_output=True).returncode == 0
    if not ok:
        pytest.skip(f"commit {BEFORE_MOVE} is not in this clone (shallow?)")
    old = tmp / "old"
    old.mkdir()
    archive = subprocess.run(["git", "archive", BEFORE_MOVE, "lighteditor", "shaders", "presets"],
                             cwd=ROOT, capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(old)], input=archive, check=True)
    return old


def _cli(tree: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(tree), LIGHTEDITOR_CONFIG_DIR=str(cwd / "config"))
    return subprocess.run([sys.executable, "-m", "lighteditor", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)


def _outputs(tree: Path, work: Path, presets: list[Path]) -> dict[str, bytes]:
    """Every file the commands write, by name, and what they print."""
    work.mkdir()
    out: dict[str, bytes] = {}
    args = [str(p) for p in presets]
    for samples in ("1", "4"):
        folder = work / f"s{samples}"
        folder.mkdir()
        r = _cli(tree, "render", *args, "-o", str(folder), "--size", "320x180", "--samples", samples, cwd=work)
        assert r.returncode == 0, r.stderr
        for f in sorted(folder.iterdir()):
            out[f"render s{samples}/{f.name}"] = f.read_bytes()
    r = _cli(tree, "export-gltf", str(ROOT / "presets" / "spot_stage.json"), "-o", str(work / "lights.gltf"),
             cwd=work)
    assert r.returncode == 0, r.stderr
    out["export-gltf"] = (work / "lights.gltf").read_bytes()
    out["export-gltf stdout"] = r.stdout.replace(str(work), "<work>").encode()
    r = _cli(tree, "import-gltf", str(work / "lights.gltf"), "-o", str(work / "imported.json"), cwd=work)
    assert r.returncode == 0, r.stderr
    out["import-gltf"] = (work / "imported.json").read_bytes()
    r = _cli(tree, "check", *args, cwd=work)
    out["check"] = (str(r.returncode) + r.stdout + r.stderr).replace(str(work), "<work>").encode()
    return out


def test_every_image_and_file_is_as_before_the_move(tmp_path):
    old = _old_tree(tmp_path)
    model_dir = tmp_path / "model"
    model_dir.mkdir()
    (model_dir / "boxes.obj").write_text(MODEL_OBJ, encoding="utf-8")
    doc = json.loads((ROOT / "presets" / "spot_stage.json").read_text(encoding="utf-8"))
    doc.update(version=2, scene={"model": "boxes.obj"}, name="boxes")
    doc["camera"].update(position=[4.0, 5.0, 7.0], target=[0.3, 0.8, 0.3])
    for light in doc["lights"]:
        if light["type"] != "ambient":
            light["cast_shadows"] = True
    (model_dir / "boxes.json").write_text(json.dumps(doc), encoding="utf-8")
    presets = sorted((ROOT / "presets").glob("*.json")) + [model_dir / "boxes.json"]

    before = _outputs(old, tmp_path / "before", presets)
    after = _outputs(ROOT, tmp_path / "after", presets)
    assert sorted(before) == sorted(after)
    assert len([k for k in before if k.startswith("render")]) == 2 * len(presets)
    differ = {k: (before[k][:300], after[k][:300]) for k in before if before[k] != after[k]}
    assert differ == {}, f"changed by the move: {differ}"
