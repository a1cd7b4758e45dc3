"""Crash recovery: the debounced autosave, its files, and offering them back."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from lighteditor.editor.recovery import Recovery, RecoveryPrompt, read_found
from lighteditor.editor.state import EditorState
from lighteditor.io import preset_files

ROOT = Path(__file__).resolve().parent.parent


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def doc(tmp_path, example_doc) -> Path:
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(example_doc))
    return f


def opened(path: Path) -> EditorState:
    st = EditorState(preset=None)     # type: ignore[arg-type]
    assert st.open(path)
    return st


def edit(st: EditorState, value: float) -> None:
    st.edit("light intensity", "light0.intensity").lights[0].intensity = value


def test_debounced_never_per_frame(tmp_path, doc):
    st, clock = opened(doc), Clock()
    r = Recovery(st, folder=tmp_path / "rec", clock=clock, delay=2.0, max_wait=30.0)
    assert not r.tick() and r.file is None                 # nothing unsaved: nothing written
    edit(st, 2.0)
    for dt in (0.0, 1.0, 1.9):                             # frames while the edit is fresh
        clock.t = 100 + dt
        assert not r.tick()
    clock.t = 101.5
    edit(st, 3.0)                                          # another edit restarts the wait
    assert not r.tick()
    clock.t = 103.4
    assert not r.tick()
    clock.t = 103.6
    assert r.tick() and r.writes == 1 and r.file.is_file()
    for _ in range(1000):                                  # idle frames: no more writes
        clock.t += 0.016
        assert not r.tick()
    assert r.writes == 1
    # a drag that never pauses still gets written every max_wait seconds
    start = clock.t
    while clock.t - start < 65:
        clock.t += 0.5
        edit(st, 1.0 + (clock.t % 7))
        r.tick()
    assert r.writes == 3


def test_recovery_file_is_a_valid_preset_naming_its_source(tmp_path, doc):
    st, clock = opened(doc), Clock()
    r = Recovery(st, folder=tmp_path / "rec", clock=clock)
    edit(st, 4.5)
    r.write()
    data = json.loads(r.file.read_text())
    assert data["recovery"]["source"] == str(doc.resolve()) and data["recovery"]["saved_at"]
    assert preset_files.load(r.file) == st.preset               # loads as a preset, the edit in it
    assert r.file.parent == tmp_path / "rec" and r.file.name.endswith(".scene.json")
    assert r.file.name.startswith(f"{os.getpid()}-")
    found = read_found(r.file)
    assert found.source == doc.resolve() and "scene.json, last edited" in found.describe()


def test_save_undo_and_open_remove_it(tmp_path, doc, example_doc):
    st, clock = opened(doc), Clock()
    r = Recovery(st, folder=tmp_path / "rec", clock=clock)
    edit(st, 2.0)
    r.write()
    assert r.file.exists()
    f = r.file
    st.save()
    r.tick()
    assert not f.exists() and r.file is None
    edit(st, 3.0)
    r.write()
    st.undo()                                              # back at the saved state
    r.tick()
    assert r.file is None
    edit(st, 5.0)
    r.write()
    other = tmp_path / "other.json"
    other.write_text(json.dumps(example_doc))
    assert st.open(other)
    r.tick()
    assert r.file is None and list((tmp_path / "rec").glob("*.json")) == []
    edit(st, 6.0)
    r.write()
    r.close()                                              # a clean quit
    assert list((tmp_path / "rec").iterdir()) == []


def test_windows_and_files_do_not_overwrite_each_other(tmp_path, doc, example_doc):
    second = tmp_path / "second.json"
    second.write_text(json.dumps(example_doc))
    a, b, c = opened(doc), opened(doc), opened(second)       # two windows on one file, one on another
    ra, rb, rc = (Recovery(s, folder=tmp_path / "rec") for s in (a, b, c))
    for value, (s, r) in enumerate(((a, ra), (b, rb), (c, rc))):
        edit(s, 10.0 + value)
        r.write()
    assert len({ra.file, rb.file, rc.file}) == 3
    assert [preset_files.load(r.file).lights[0].intensity for r in (ra, rb, rc)] == [10.0, 11.0, 12.0]
    # running editors' files are not offered to a new one
    assert Recovery(opened(doc), folder=tmp_path / "rec").find() == []


CRASH = textwrap.dedent("""
    import os, sys, time
    from lighteditor.editor.state import EditorState
    from lighteditor.editor.recovery import Recovery
    st = EditorState(preset=None)
    assert st.open(sys.argv[1])
    st.edit("light intensity", "k").lights[0].intensity = float(sys.argv[3])
    r = Recovery(st, folder=sys.argv[2])
    r.write()
    print(r.file, flush=True)
    time.sleep(60)
""")


def crash_leaving(doc: Path, folder: Path, intensity: float) -> Path:
    """A separate editor state that writes its recovery copy and is SIGKILLed."""
    p = subprocess.Popen([sys.executable, "-c", CRASH, str(doc), str(folder), str(intensity)],
                         stdout=subprocess.PIPE, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    file = Path(p.stdout.readline().strip())
    assert file.is_file()
    others = Recovery(opened(doc), folder=folder).find()
    assert file not in [f.file for f in others]                       # alive: not offered
    for f in others:
        Recovery.release(f)
    p.send_signal(signal.SIGKILL)
    p.wait(10)
    p.stdout.close()
    return file


def test_killed_editor_is_offered_back_and_restored_unsaved(tmp_path, doc):
    folder = tmp_path / "rec"
    left = crash_leaving(doc, folder, 7.25)
    st = opened(doc)
    r = Recovery(st, folder=folder)
    found = r.find()
    assert [f.file for f in found] == [left] and found[0].source == doc.resolve()
    assert Recovery(opened(doc), folder=folder).find() == []           # claimed while offered
    assert r.restore(found[0])
    assert st.preset.lights[0].intensity == 7.25 and st.dirty and st.path == doc.resolve()
    assert "restored unsaved work" in st.message
    assert not left.exists() and r.file.is_file()                      # ours replaces it
    assert preset_files.load(r.file).lights[0].intensity == 7.25
    assert st.save() and not st.dirty
    assert preset_files.load(doc).lights[0].intensity == 7.25


def test_open_saved_or_discard(tmp_path, doc):
    folder = tmp_path / "rec"
    crash_leaving(doc, folder, 3.5)
    crash_leaving(doc, folder, 4.5)
    st = opened(doc)
    edit(st, 9.0)
    r = Recovery(st, folder=folder)
    prompt = RecoveryPrompt(r)
    assert prompt.open and len(prompt.pending) == 2
    prompt.choose("open")                                  # the saved file, the copy dropped
    assert st.preset == preset_files.load(doc) and not st.dirty and len(prompt.pending) == 1
    prompt.choose("discard")
    assert not prompt.open and list(folder.glob("*.json")) == []
    assert list(folder.glob("*.lock")) == []


def test_later_keeps_it_for_the_next_start(tmp_path, doc):
    folder = tmp_path / "rec"
    left = crash_leaving(doc, folder, 2.5)
    prompt = RecoveryPrompt(Recovery(opened(doc), folder=folder))
    prompt.choose("later")
    assert left.exists()
    assert [f.file for f in Recovery(opened(doc), folder=folder).find()] == [left]


def test_unreadable_copy_and_write_failure_are_messages(tmp_path, doc):
    folder = tmp_path / "rec"
    folder.mkdir()
    (folder / "123-abcdef.scene.json").write_text("{ not json")
    found = Recovery(opened(doc), folder=folder).find()
    assert len(found) == 1 and found[0].error and "\n" not in found[0].error
    st = opened(doc)
    blocked = tmp_path / "file-not-folder"
    blocked.write_text("x")
    r = Recovery(st, folder=blocked)
    edit(st, 2.0)
    assert r.write() is None and "cannot write the recovery copy" in st.last_error


def test_model_path_survives_the_move(tmp_path, example_doc):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "t.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    example_doc["scene"] = {"model": "models/t.obj"}
    src = tmp_path / "scene.json"
    src.write_text(json.dumps(example_doc))
    st = opened(src)
    edit(st, 2.0)
    r = Recovery(st, folder=tmp_path / "config" / "recovery")
    r.write()
    copy = preset_files.load(r.file)
    assert copy.model_path() == (tmp_path / "models" / "t.obj").resolve()
    st2 = opened(src)
    r2 = Recovery(st2, folder=tmp_path / "config" / "recovery")
    r2.restore(read_found(r.file))
    assert st2.preset.model_path().resolve() == (tmp_path / "models" / "t.obj").resolve()
    assert st2.save() and json.loads(src.read_text())["scene"] == {"model": "models/t.obj"}


def test_untitled_work_is_recovered(tmp_path):
    st = EditorState(preset=None)     # type: ignore[arg-type]
    st.new()
    st.add_light("point")
    r = Recovery(st, folder=tmp_path / "rec")
    r.write()
    assert json.loads(r.file.read_text())["recovery"]["source"] is None
    assert ".untitled.json" in r.file.name
    found = read_found(r.file)
    assert found.source is None and "untitled preset" in found.describe()


def test_an_edit_right_after_a_save_is_unsaved(tmp_path, doc):
    """A slider drag that goes on after Ctrl+S used to merge into the saved step: the
    document looked saved, so neither the quit question nor the recovery copy saw it."""
    st = opened(doc)
    edit(st, 2.0)
    assert st.save() and not st.dirty
    edit(st, 3.0)                                          # same key, within the merge time
    assert st.dirty
    st.undo()
    assert not st.dirty and st.preset.lights[0].intensity == 2.0
