"""The restructure into subpackages (issue 15) changed nothing for users: every shipped
preset renders byte-identical to the last commit before the move, through the command
line, single-sample and anti-aliased; glTF export and import and ``check`` write the same
bytes and print the same lines. (At the move's own commit, fc7e9db, a model scene with
shadows was compared too; since issue 16 models are drawn with the normals their files
hold, which the old loader threw away, so models are no longer the same, on purpose.)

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

def _old_tree(tmp: Path, commit: str = BEFORE_MOVE) -> Path:
    """The package, shaders and presets of ``commit``, extracted into ``tmp/old``."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("no git checkout: cannot recompute the outputs from before the move")
    ok = subprocess.run(["git", "cat-file", "-e", f"{commit}^{{commit}}"], cwd=ROOT,
                        capture_output=True).returncode == 0
    if not ok:
        pytest.skip(f"commit {commit} is not in this clone (shallow?)")
    old = tmp / "old"
    old.mkdir()
    archive = subprocess.run(["git", "archive", commit, "lighteditor", "shaders", "presets"],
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
    # the presets the old code reads (format 1 and 2; a later one uses what it did not have)
    presets = [p for p in sorted((ROOT / "presets").glob("*.json")) if json.loads(p.read_text())["version"] <= 2]
    before = _outputs(old, tmp_path / "before", presets)
    after = _outputs(ROOT, tmp_path / "after", presets)
    assert sorted(before) == sorted(after)
    assert len([k for k in before if k.startswith("render")]) == 2 * len(presets)
    differ = {k: (before[k][:300], after[k][:300]) for k in before if before[k] != after[k]}
    assert differ == {}, f"changed by the move: {differ}"
