"""A stage is read in a worker process (io/usd/worker.py, issue 44): usd-core's native code
reads untrusted bytes, and a 4 KB crate file with one byte changed (found by sweeping every
byte of the fuzzer's stage: tests/fuzz_corpus/usd-crate-byte-crashes-usd-core) ends
``Usd.Stage.Open`` in a segmentation fault. Through the worker every door the editor and
the command line have (the scene opened, the model loaded, the lights imported, lights
written into it) says one line naming the file, and the editor keeps its scene; a sound
stage comes back exactly as it reads in this process. And what pxr raises rather than
crashes: a corrupt value is a note naming its prim, a message pxr cannot decode one line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pxr")

from lighteditor.io.models import _CACHE, ModelError, load_mesh  # noqa: E402
from lighteditor.io.usd.scene import open_usd_scene  # noqa: E402
from lighteditor.io.usd.stage import UsdError  # noqa: E402

CRASH = Path(__file__).parent / "fuzz_corpus" / "usd-crate-byte-crashes-usd-core" / "model.usdc"


@pytest.fixture
def isolated(monkeypatch):
    monkeypatch.delenv("LIGHTEDITOR_USD_IN_PROCESS", raising=False)
    _CACHE.clear()
    yield
    _CACHE.clear()


def _one_line(e, path):
    text = str(e)
    assert "\n" not in text and str(path) in text, text
    return text


def test_the_stage_does_crash_usd_core_in_process():
    """What the isolation is for: in a process of its own, this file ends usd-core (if a
    later usd-core reads it without crashing, the worker is still one line: the tests below)."""
    code = f"from pxr import Usd\nUsd.Stage.Open({str(CRASH)!r})\nprint('read')"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120, check=False)
    if r.returncode == 0:
        pytest.skip("this usd-core reads the file without crashing")
    assert r.returncode < 0, r.returncode           # a signal (SIGSEGV), not an exception


def test_every_door_is_one_line_through_the_worker(isolated, tmp_path):
    import lighteditor as le

    with pytest.raises(UsdError) as e:
        open_usd_scene(CRASH)
    assert "usd-core crashed reading it" in _one_line(e.value, CRASH.resolve())
    with pytest.raises(ModelError) as e:
        load_mesh(CRASH)
    _one_line(e.value, CRASH)
    with pytest.raises(UsdError) as e:
        le.import_usd(CRASH)
    _one_line(e.value, CRASH)
    with pytest.raises(UsdError) as e:
        le.export_usd(le.Preset(lights=[le.PointLight()]), tmp_path / "lit.usda", into=CRASH)
    _one_line(e.value, CRASH)
    assert not (tmp_path / "lit.usda").exists()


def test_a_sound_stage_through_the_worker_is_what_it_reads_here(isolated, tmp_path, monkeypatch):
    """The fuzzer's seed stage (meshes, implicit surfaces, an instancer, a reference, a
    payload, a texture, lights, a camera): preset, notes and mesh the same either way."""
    sys.path.insert(0, str(Path(__file__).parent))
    from usd_mutants import PART, STAGE

    (tmp_path / "model.usda").write_text(STAGE)
    (tmp_path / "part.usda").write_text(PART)
    from PIL import Image

    Image.new("RGBA", (2, 2), (200, 100, 50, 255)).save(tmp_path / "tex.png")
    preset, notes = open_usd_scene(tmp_path / "model.usda")
    mesh = load_mesh(tmp_path / "model.usda")                  # (the worker's: no second reading)
    monkeypatch.setenv("LIGHTEDITOR_USD_IN_PROCESS", "1")
    _CACHE.clear()
    here, here_notes = open_usd_scene(tmp_path / "model.usda")
    there = load_mesh(tmp_path / "model.usda")
    assert preset == here and notes == here_notes
    assert len(preset.lights) == 3 and any("camera '/view'" in n for n in notes)
    for name in ("positions", "normals", "indices", "colors", "texels"):
        assert np.array_equal(getattr(mesh, name), getattr(there, name)), name


def test_the_editor_keeps_its_scene(ed, isolated):
    before = ed.state.preset
    assert not ed.state.open(CRASH)
    assert ed.state.preset is before
    assert "usd-core crashed reading it" in ed.state.last_error and "\n" not in ed.state.last_error


CORPUS = Path(__file__).parent / "fuzz_corpus"


def test_a_corrupt_value_is_a_note_naming_the_prim_and_the_rest_is_drawn():
    """One byte of the floor's points in the crate file (usd-core: "exception thrown
    unpacking a value" out of the walk, a traceback before): the floor is a note."""
    path = CORPUS / "usd-crate-value-corrupt" / "model.usdc"
    preset, notes = open_usd_scene(path)
    said = [n for n in notes if "cannot be read" in n]
    assert len(said) == 1 and said[0].startswith("/World/floor: ") and "not drawn" in said[0], notes
    assert len(load_mesh(Path(preset.model)).indices) > 0 and len(preset.lights) == 3


def test_a_message_pxr_cannot_decode_is_one_line():
    """A prim's name with a byte that is not UTF-8: pxr's own str() of its error raised
    UnicodeDecodeError (a traceback before)."""
    path = CORPUS / "usd-name-not-utf8" / "model.usda"
    with pytest.raises(UsdError) as e:
        open_usd_scene(path)
    assert "not UTF-8" in _one_line(e.value, path.resolve())


def test_a_stage_that_claims_gigabytes_is_bounded_by_the_worker(isolated):
    """One byte of the crate file (offset 624 of the fuzzer's stage): read in one process
    without a limit, usd-core took 16.4 GB until the kernel killed it. In the worker (its
    address space at most io/usd/worker.MEMORY) the allocation fails and the floor is a note."""
    path = CORPUS / "usd-crate-byte-claims-gigabytes" / "model.usdc"
    try:
        preset, notes = open_usd_scene(path)
    except UsdError as e:
        _one_line(e, path.resolve())
        return
    assert any(n.startswith("/World/floor: cannot be read") for n in notes), notes
