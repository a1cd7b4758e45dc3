"""The mutation fuzzer (tests/mutants.py): seeded mutants of small glTF, GLB and OBJ
model files, loaded in a worker process of bounded memory and time, must each be drawn
(a sound mesh) or refused with one line naming the file; never a traceback, a hang or a
mesh that is not sound. A few go through ``lighteditor check`` as a process too.

The corpus (tests/fuzz_corpus/, a folder per case) is replayed first, every run: the
mutants found breaking a loader once, and hand-made hostile cases. When a run finds a new
one, its folder is copied there (``found-...``) and the test fails naming it: mend the
loader, keep the folder (commit it) and the corpus grows.

``LIGHTEDITOR_FUZZ=N`` multiplies the mutants per seed and draws other seeds (a longer
search, away from CI)."""

from __future__ import annotations

import json
import os
import random
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from mutants import model_name, mutate, seeds, write

HERE = Path(__file__).resolve().parent
CORPUS = HERE / "fuzz_corpus"
SCALE = int(os.environ.get("LIGHTEDITOR_FUZZ", "0") or 0)
PER_SEED = 90 * max(1, SCALE)
BASE = 28_000 if SCALE == 0 else random.randrange(10**9)


def _run(folders: list[Path], isolate: bool = False) -> dict[str, dict]:
    """Each folder's outcome from the worker; a worker that dies (a crash of C code, the
    memory limit) marks the folder it was on broken and starts again after it. ``isolate``:
    stages read in usd-core's own worker, as the editor reads them (io/usd/worker.py; the
    corpus holds stages that crash usd-core), else in this worker (faster, and a crash is
    a finding)."""
    out: dict[str, dict] = {}
    todo = [str(f) for f in folders]
    env = {k: v for k, v in os.environ.items() if not (isolate and k == "LIGHTEDITOR_USD_IN_PROCESS")}
    while todo:
        proc = subprocess.run([sys.executable, str(HERE / "mutants.py"), *todo], check=False, capture_output=True, text=True,
                              errors="replace",               # (pxr warns quoting the mutant's bytes)
                              timeout=600, cwd=HERE.parent, env=env)
        for line in proc.stdout.splitlines():
            rec = json.loads(line)
            out[rec.pop("folder")] = rec
        left = [f for f in todo if f not in out]
        if left and proc.returncode != 0:
            out[left[0]] = {"outcome": "broken", "why": f"the worker died (exit {proc.returncode}): "
                                                        f"{proc.stderr.strip()[-500:]}"}
            left = left[1:]
        elif left:
            raise AssertionError(f"the worker stopped early: {proc.stderr[-2000:]}")
        todo = left
    return out


@pytest.fixture(scope="module")
def seed_files(tmp_path_factory) -> dict[str, dict[str, bytes]]:
    return seeds(tmp_path_factory.mktemp("seeds"))


def test_the_seeds_are_drawn(tmp_path, seed_files):
    """Unmutated, every seed loads whole (so what a mutant breaks is the mutation's)."""
    folders = [write(tmp_path / name, files) for name, files in seed_files.items()]
    got = _run(folders)
    assert all(r["outcome"] == "drawn" for r in got.values()), got


def test_mutants_are_drawn_or_refused_in_one_line(tmp_path, seed_files):
    folders = sorted(p for p in CORPUS.iterdir() if p.is_dir()) if CORPUS.is_dir() else []
    corpus = len(folders)
    got = _run(folders, isolate=True)
    folders = []
    for name, files in seed_files.items():
        for k in range(PER_SEED):
            rng = random.Random(f"{BASE}-{name}-{k}")
            folders.append(write(tmp_path / f"{name}-{BASE}-{k}", mutate(rng, files)))
    got.update(_run(folders))
    broken = {f: r for f, r in got.items() if r["outcome"] == "broken"}
    found = []
    for f in broken:
        if Path(f).parent != CORPUS:                  # a new finding: into the corpus
            dest = CORPUS / f"found-{Path(f).name}"
            shutil.copytree(f, dest, dirs_exist_ok=True)
            found.append(dest)
    assert not broken, "\n\n".join(f"{f}: {r['why']}" for f, r in broken.items()) + \
        f"\n\nnew findings copied to: {[str(p) for p in found]}"
    outcomes = [r["outcome"] for r in got.values()]
    # the mutants reach past the first checks: many still draw, many are refused
    assert outcomes.count("drawn") > 0.15 * (len(outcomes) - corpus), outcomes.count("drawn")
    assert outcomes.count("refused") > 0.15 * (len(outcomes) - corpus), outcomes.count("refused")


def test_check_as_a_process_says_one_line(tmp_path, seed_files):
    """``lighteditor check`` on presets whose model is a mutant: exit 0 (and its ok line)
    or 1 with one line naming the preset, the model and what is wrong."""
    cases = []
    for k in range(40):
        name = sorted(seed_files)[k % len(seed_files)]
        folder = write(tmp_path / f"m{k}", mutate(random.Random(f"check-{k}"), seed_files[name]))
        preset = folder / "preset.json"
        preset.write_text(json.dumps({"format": "lighteditor-preset", "version": 1, "name": "m",
                                      "scene": {"model": model_name({p.name: b"" for p in folder.iterdir()})},
                                      "lights": [{"type": "directional", "color": [1, 1, 1], "intensity": 1.0,
                                                  "direction": [0, -1, 0]}]}))
        cases.append(preset)
    proc = subprocess.run([sys.executable, "-m", "lighteditor", "check", *map(str, cases)], check=False, capture_output=True,
                          text=True, errors="replace", timeout=300, cwd=tmp_path)
    assert "Traceback" not in proc.stderr, proc.stderr
    errors = [ln for ln in proc.stderr.splitlines() if ln.startswith("lighteditor: ")]   # (not usd-core's warnings)
    oks = [ln for ln in proc.stdout.splitlines() if ": ok (" in ln]
    assert len(errors) + len(oks) == len(cases), (proc.stdout, proc.stderr)
    assert proc.returncode == (1 if errors else 0)
    for line in errors:
        assert line.startswith("lighteditor: ") and "preset.json: scene.model: " in line and "model." in line, line
    assert errors and oks                             # both kinds among forty
