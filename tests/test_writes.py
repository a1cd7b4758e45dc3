"""One way to write files: atomic, permissions as users expect, clear one-line failures."""

from __future__ import annotations

import contextlib
import errno
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lighteditor.io import writes
from lighteditor.io.writes import WriteError, atomic_write

ROOT = Path(__file__).resolve().parent.parent


@contextlib.contextmanager
def umask(mask: int):
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def mode(p: Path) -> int:
    return stat.S_IMODE(os.stat(p).st_mode)


def only(folder: Path) -> list[str]:
    return sorted(x.name for x in folder.iterdir())


@pytest.mark.parametrize("mask,expected", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_new_file_gets_the_umask_permissions(tmp_path, mask, expected):
    with umask(mask):
        w = atomic_write(tmp_path / "a.txt", "hello")
    assert mode(tmp_path / "a.txt") == expected == w.mode
    assert w.created and not w.through_symlink
    assert (tmp_path / "a.txt").read_text() == "hello"
    assert only(tmp_path) == ["a.txt"]


def test_replaced_file_keeps_its_mode(tmp_path):
    f = tmp_path / "shared.png"
    f.write_bytes(b"old")
    os.chmod(f, 0o664)
    with umask(0o077):
        w = atomic_write(f, b"new")
    assert f.read_bytes() == b"new" and mode(f) == 0o664 == w.mode and not w.created
    os.chmod(f, 0o600)
    atomic_write(f, b"newer")
    assert mode(f) == 0o600


def test_symlink_is_written_through_and_stays_a_link(tmp_path):
    real = tmp_path / "real" / "scene.json"
    real.parent.mkdir()
    real.write_text("old")
    os.chmod(real, 0o640)
    link = tmp_path / "link.json"
    link.symlink_to(real)
    w = atomic_write(link, "new")
    assert link.is_symlink() and link.read_text() == "new" and real.read_text() == "new"
    assert w.through_symlink and w.target == real.resolve() and mode(real) == 0o640
    assert "through the symlink to" in w.describe()
    assert only(real.parent) == ["scene.json"]
    # a dangling link: its target is created
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(tmp_path / "real" / "new.json")
    atomic_write(dangling, "x")
    assert (tmp_path / "real" / "new.json").read_text() == "x" and dangling.is_symlink()


def test_symlink_loop_is_one_line(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.symlink_to(b)
    b.symlink_to(a)
    with pytest.raises(WriteError) as e:
        atomic_write(a, "x")
    assert str(e.value).startswith(f"{a}: cannot write:") and "\n" not in str(e.value)


def test_path_that_is_a_folder_or_missing_folder(tmp_path):
    (tmp_path / "out.png").mkdir()
    with pytest.raises(OSError) as e:
        atomic_write(tmp_path / "out.png", b"x")
    assert isinstance(e.value, WriteError)
    assert str(e.value) == f"{tmp_path / 'out.png'}: cannot write: is a folder, not a file"
    with pytest.raises(WriteError, match="does not exist"):
        atomic_write(tmp_path / "missing" / "x.png", b"x")
    assert only(tmp_path) == ["out.png"]


def test_device_is_refused_not_replaced(tmp_path):
    if not Path("/dev/null").exists():
        pytest.skip("no /dev/null")
    link = tmp_path / "null.png"
    link.symlink_to("/dev/null")
    with pytest.raises(WriteError, match="not a regular file"):
        atomic_write(link, b"x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.mark.parametrize("where", ["write", "fsync", "replace"])
def test_disk_full_keeps_old_file_and_removes_temp(tmp_path, monkeypatch, where):
    f = tmp_path / "scene.json"
    f.write_text("old")

    def full(*a, **k):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    if where == "write":
        content = lambda fh: (fh.write(b"partial"), full())      # noqa: E731
    else:
        content = "new"
        monkeypatch.setattr(writes.os, where, full)
    with pytest.raises(WriteError) as e:
        atomic_write(f, content)
    monkeypatch.undo()
    assert str(e.value) == f"{f}: cannot write: No space left on device (disk full)"
    assert e.value.errno == errno.ENOSPC
    assert f.read_text() == "old" and only(tmp_path) == ["scene.json"]


def test_writer_exception_removes_temp(tmp_path):
    f = tmp_path / "a.png"
    f.write_bytes(b"old")

    def bad(fh):
        fh.write(b"half")
        raise ValueError("encoder broke")

    with pytest.raises(ValueError, match="encoder broke"):
        atomic_write(f, bad)
    assert f.read_bytes() == b"old" and only(tmp_path) == ["a.png"]


def test_read_only_folder_simulated(tmp_path, monkeypatch):
    real_open = os.open

    def ro(path, flags, *a):
        if str(path).endswith(".tmp"):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real_open(path, flags, *a)

    monkeypatch.setattr(writes.os, "open", ro)
    with pytest.raises(WriteError) as e:
        atomic_write(tmp_path / "x.json", "x")
    assert "read-only file system" in str(e.value) and str(e.value).startswith(str(tmp_path / "x.json"))


def _tmpfs(path: Path, size: str) -> bool:
    if os.geteuid() != 0 or not sys.platform.startswith("linux"):
        return False
    path.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
                       capture_output=True)
    return r.returncode == 0


def _umount(path: Path) -> None:
    subprocess.run(["umount", str(path)], capture_output=True)


def test_real_read_only_folder(tmp_path):
    folder = tmp_path / "ro"
    if _tmpfs(folder, "1m"):
        (folder / "keep.json").write_text("old")
        subprocess.run(["mount", "-o", "remount,ro", str(folder)], check=True)
        cleanup = lambda: _umount(folder)    # noqa: E731
    elif os.geteuid() != 0:
        folder.mkdir()
        (folder / "keep.json").write_text("old")
        os.chmod(folder, 0o555)
        cleanup = lambda: os.chmod(folder, 0o755)    # noqa: E731
    else:
        pytest.skip("root without mount: permissions do not stop root")
    try:
        with pytest.raises(WriteError) as e:
            atomic_write(folder / "keep.json", "new")
        msg = str(e.value)
        assert msg.startswith(f"{folder / 'keep.json'}: cannot write: ") and "\n" not in msg
        assert "read-only" in msg or "not writable" in msg
        assert (folder / "keep.json").read_text() == "old" and only(folder) == ["keep.json"]
    finally:
        cleanup()


def test_real_disk_full(tmp_path):
    folder = tmp_path / "small"
    if not _tmpfs(folder, "64k"):
        pytest.skip("needs root and tmpfs to fill a real disk")
    try:
        (folder / "scene.json").write_text("old")
        with pytest.raises(WriteError, match=r"scene.json: cannot write: No space left on device \(disk full\)"):
            atomic_write(folder / "scene.json", b"x" * (1 << 20))
        assert (folder / "scene.json").read_text() == "old" and only(folder) == ["scene.json"]
    finally:
        _umount(folder)


def test_every_writer_goes_through_the_helper(tmp_path, example_doc):
    """presets, PNGs, glTF and settings keep a replaced file's mode: they all use atomic_write."""
    from lighteditor.io.gltf.lights import export_lights
    from lighteditor.io.images import save_png
    from lighteditor.io.preset_files import save
    from lighteditor.scene.presets import loads

    preset = loads(json.dumps(example_doc))
    jobs = {"p.json": lambda p: save(preset, p), "i.png": lambda p: save_png(np.zeros((2, 2, 3), np.uint8), p),
            "l.gltf": lambda p: export_lights(preset.lights, p), "l.glb": lambda p: export_lights(preset.lights, p)}
    with umask(0o022):
        for name, job in jobs.items():
            job(tmp_path / name)
            assert mode(tmp_path / name) == 0o644, name           # not mkstemp's 0600
            os.chmod(tmp_path / name, 0o660)
            job(tmp_path / name)
            assert mode(tmp_path / name) == 0o660, name
    assert only(tmp_path) == sorted(jobs)
    # and no other module renames temporary files itself
    for src in (ROOT / "lighteditor").rglob("*.py"):
        if src.name != "writes.py":
            text = src.read_text()
            assert "mkstemp" not in text and "os.replace" not in text, src


def test_preset_save_says_symlink_and_one_line_errors(tmp_path, example_doc):
    from lighteditor.io.preset_files import save
    from lighteditor.scene.presets import PresetError, loads

    preset = loads(json.dumps(example_doc))
    real = tmp_path / "real.json"
    save(preset, real)
    (tmp_path / "link.json").symlink_to(real)
    w = save(preset, tmp_path / "link.json")
    assert w.through_symlink and (tmp_path / "link.json").is_symlink()
    (tmp_path / "dir.json").mkdir()
    with pytest.raises(PresetError) as e:
        save(preset, tmp_path / "dir.json")
    assert str(e.value) == f"{tmp_path / 'dir.json'}: cannot save: is a folder, not a file"


def test_cli_export_into_a_folder_path_is_one_line(tmp_path, capsys):
    from lighteditor.cli import main

    (tmp_path / "out.gltf").mkdir()
    assert main(["export-gltf", str(ROOT / "presets" / "three_lights.json"), "-o", str(tmp_path / "out.gltf")]) == 1
    err = capsys.readouterr().err
    assert err == f"lighteditor: {tmp_path / 'out.gltf'}: cannot write: is a folder, not a file\n"


def test_editor_save_says_it_wrote_through_a_symlink(tmp_path, example_doc):
    from lighteditor.editor.state import EditorState

    real = tmp_path / "real.json"
    real.write_text(json.dumps(example_doc))
    (tmp_path / "link.json").symlink_to(real)
    st = EditorState(preset=None)     # type: ignore[arg-type]
    assert st.open(tmp_path / "link.json")
    st.edit("light intensity").lights[0].intensity = 3.0
    assert st.save()
    assert st.message == f"saved {tmp_path / 'link.json'} (through the symlink to {real.resolve()})"
    assert (tmp_path / "link.json").is_symlink() and json.loads(real.read_text())["lights"][0]["intensity"] == 3.0
