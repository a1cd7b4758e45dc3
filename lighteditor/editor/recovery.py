"""Crash recovery, after Blender's autosave and File > Recover.

While the document has unsaved changes, :class:`Recovery` writes it to
``$LIGHTEDITOR_CONFIG_DIR/recovery/`` (``~/.config/lighteditor/recovery/``) a couple of
seconds after the last edit: debounced (:data:`DELAY_S`, and at least every
:data:`MAX_WAIT_S` while edits keep coming), never per frame, atomically
(:func:`lighteditor.io.writes.atomic_write`). The file is a valid preset whose
``recovery`` object names the file it came from and when it was written. A save, an
undo back to the saved state, opening another file or a clean quit removes it.

Each running editor is one *session* (``<pid>-<random>``) holding an advisory lock on
``<session>.lock`` for as long as it runs; its recovery file is
``<session>.<file stem>.json``, so windows and files never overwrite each other. A
recovery file whose lock nobody holds belongs to an editor that died: the next start
offers it back (:class:`RecoveryPrompt`): restore it (marked unsaved), open the saved
file instead, or discard it.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Callable

from ..io import preset_files
from ..io.ies.lights import ies_path
from ..io.writes import WriteError, atomic_write, remove_quietly
from ..scene import presets
from .settings import config_dir

DELAY_S = 2.0       # quiet time after the last edit before the copy is written
MAX_WAIT_S = 30.0   # the longest an unsaved edit waits while edits keep coming

try:
    import fcntl
except ImportError:      # Windows: a lock file naming a live process stands in
    fcntl = None


def recovery_dir() -> Path:
    return config_dir() / "recovery"


class _Lock:
    """An exclusive advisory lock on a file, held while the object lives (flock: the
    kernel drops it when the process dies, SIGKILL included)."""

    def __init__(self, path: Path, fd: int) -> None:
        self.path, self.fd = path, fd

    @classmethod
    def take(cls, path: Path, create: bool) -> _Lock | None:
        """The lock, or None where another process (or object) holds it."""
        try:
            fd = os.open(path, os.O_RDWR | (os.O_CREAT if create else 0), 0o600)
        except OSError:
            return None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                return None
        else:
            try:
                pid = int(os.read(fd, 32) or b"0")
            except ValueError:
                pid = 0
            if pid and pid != os.getpid() and _alive(pid):
                os.close(fd)
                return None
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        return cls(path, fd)

    def __del__(self) -> None:
        if getattr(self, "fd", None) is not None:
            os.close(self.fd)

    def release(self, remove: bool) -> None:
        if self.fd is None:
            return
        if remove:
            remove_quietly(self.path)        # while still held: no one can take it meanwhile
        os.close(self.fd)
        self.fd = None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except PermissionError:
        return True
    except OSError:
        return False
    return True


@dataclass
class Found:
    """A recovery file left by an editor that did not quit cleanly."""

    file: Path
    source: Path | None          # the file it came from; None for an untitled preset
    saved_at: datetime
    name: str                    # the preset's name
    error: str = ""              # the file cannot be read back (then only Discard)
    lock: _Lock | None = None    # held while we offer it, so a second editor does not

    def describe(self) -> str:
        what = str(self.source) if self.source else f"an untitled preset ({self.name})"
        return f"{what}, last edited {self.saved_at:%Y-%m-%d %H:%M:%S}"


def _session_of(file: Path) -> str:
    return file.name.split(".", 1)[0]


def _safe_stem(path: Path | None) -> str:
    stem = path.stem if path else "untitled"
    return re.sub(r"[^A-Za-z0-9_-]+", "_", stem)[:60] or "preset"


class Recovery:
    """The autosave of one editor session over one :class:`EditorState`."""

    def __init__(self, state, folder: Path | None = None, clock: Callable[[], float] = time.monotonic,
                 delay: float = DELAY_S, max_wait: float = MAX_WAIT_S) -> None:
        self.state = state
        self.folder = Path(folder) if folder is not None else recovery_dir()
        self.clock, self.delay, self.max_wait = clock, delay, max_wait
        self.session = f"{os.getpid()}-{secrets.token_hex(3)}"
        self.file: Path | None = None          # our recovery file, while there is one
        self.writes = 0
        self._lock: _Lock | None = None
        self._seen = state.version
        self._first: float | None = None       # the oldest edit not yet written
        self._last = 0.0                       # the newest edit
        self.prompt: RecoveryPrompt | None = None

    @classmethod
    def start(cls, state, **kwargs) -> Recovery:
        """The editor's autosave, with the prompt for what dead editors left behind."""
        r = cls(state, **kwargs)
        r.prompt = RecoveryPrompt(r)
        return r

    @property
    def asking(self) -> bool:
        """The 'unsaved work found' question is open (shortcuts wait)."""
        return self.prompt is not None and self.prompt.open

    def draw(self) -> None:
        if self.prompt is not None:
            self.prompt.draw()

    # ---- writing -------------------------------------------------------------------
    def tick(self) -> bool:
        """Call often (every loop iteration): cheap; writes only when due. True if it wrote."""
        st = self.state
        if not st.dirty:
            self._first = None
            self._seen = st.version
            if self.file is not None:
                self.remove()
            return False
        now = self.clock()
        if st.version != self._seen:
            self._seen = st.version
            self._last = now
            if self._first is None:
                self._first = now
        if self._first is None:
            return False
        if now - self._last >= self.delay or now - self._first >= self.max_wait:
            self.write()
            return True
        return False

    def write(self) -> Path | None:
        """Write the recovery copy now (atomically); returns its path, None on failure
        (the Status section says why)."""
        st = self.state
        self._first = None
        try:
            self.folder.mkdir(parents=True, exist_ok=True, mode=0o700)
            if self._lock is None:
                self._lock = _Lock.take(self.folder / f"{self.session}.lock", create=True)
            target = self.folder / f"{self.session}.{_safe_stem(st.path)}.json"
            atomic_write(target, recovery_text(st.preset, st.path))
        except (OSError, WriteError, presets.PresetError) as e:
            st.last_error = f"cannot write the recovery copy: {e}"
            return None
        if self.file is not None and self.file != target:
            remove_quietly(self.file)
        self.file = target
        self.writes += 1
        return target

    def remove(self) -> None:
        """Our recovery file goes (saved, discarded, or back to the saved state)."""
        if self.file is not None:
            remove_quietly(self.file)
            self.file = None

    def close(self) -> None:
        """A clean quit: nothing to recover, locks released (what is still being offered
        stays for the next start)."""
        if self.prompt is not None:
            self.prompt.close()
        self.remove()
        if self._lock is not None:
            self._lock.release(remove=True)
            self._lock = None

    # ---- finding and offering back -----------------------------------------------
    def find(self) -> list[Found]:
        """Recovery files of editors that died (their lock is free), newest first; each
        comes back claimed (locked) until :meth:`discard` or :meth:`release`."""
        found = []
        try:
            files = sorted(self.folder.glob("*.json"))
            locks = sorted(self.folder.glob("*.lock"))
        except OSError:
            return []
        sessions = {_session_of(f) for f in files}
        for stale in locks:                      # a dead editor's lock with nothing to recover
            if stale.stem not in sessions and stale.stem != self.session:
                lock = _Lock.take(stale, create=False)
                if lock is not None:
                    lock.release(remove=True)
        for f in files:
            session = _session_of(f)
            if session == self.session:
                continue
            lock = _Lock.take(self.folder / f"{session}.lock", create=True)
            if lock is None:
                continue                             # a running editor's, or offered elsewhere
            found.append(read_found(f, lock))
        return sorted(found, key=lambda x: x.saved_at, reverse=True)

    def restore(self, found: Found) -> bool:
        """Make the recovered preset the document (unsaved, its path the original file);
        our own recovery copy is written before the old one goes."""
        try:
            preset = preset_files.load(found.file)
        except presets.PresetError as e:
            self.state.last_error = str(e)
            return False
        st = self.state
        preset.base_dir = found.source.parent if found.source else None
        st.preset, st.path, st.solo = preset, found.source, None
        st.selected = 0 if preset.lights else None
        st.history.reset()
        st.history.state_id, st.history.saved_id = -1, 0       # unsaved until written
        st.version += 1
        st.last_error = ""
        st.message = f"restored unsaved work: {found.describe()}"
        self._seen = st.version
        if self.write() is not None:
            self.discard(found)
        return True

    def open_saved(self, found: Found) -> bool:
        """Open the saved file instead and drop the recovery copy."""
        if found.source is None or not self.state.open(found.source):
            return False
        self.discard(found)
        return True

    @staticmethod
    def discard(found: Found) -> None:
        remove_quietly(found.file)
        if found.lock is not None:
            others = found.lock.path.parent.glob(f"{_session_of(found.file)}.*.json")
            found.lock.release(remove=not any(others))
            found.lock = None

    @staticmethod
    def release(found: Found) -> None:
        """Decide later: the file stays for the next start."""
        if found.lock is not None:
            found.lock.release(remove=False)
            found.lock = None


def recovery_text(preset, source: Path | None) -> str:
    """The preset as saved JSON, with its model path and its lights' IES files made absolute
    (the copy lives in another folder) and a ``recovery`` object naming the source file and the time."""
    p = preset.copy()
    model = p.model_path()
    if model is not None:
        p.model = str(model.resolve())
    for x in p.lights:
        if getattr(x, "ies", None):
            x.ies = str(ies_path(x.ies, p.base_dir).resolve())
    body = json.loads(presets.dumps(p))
    info = {"source": str(Path(source).resolve()) if source else None,
            "saved_at": datetime.now().astimezone().isoformat(timespec="seconds")}
    doc = {"format": body.pop("format"), "version": body.pop("version"), "recovery": info, **body}
    return presets._one_line_arrays(json.dumps(doc, indent=2, allow_nan=False)) + "\n"


def read_found(file: Path, lock: _Lock | None = None) -> Found:
    """What a recovery file says about itself (its mtime where it cannot be read)."""
    try:
        when = datetime.fromtimestamp(file.stat().st_mtime)
    except OSError:
        when = datetime.now()
    try:
        doc = json.loads(file.read_text(encoding="utf-8"))
        info = doc.get("recovery") or {}
        source = Path(info["source"]) if info.get("source") else None
        if info.get("saved_at"):
            when = datetime.fromisoformat(info["saved_at"]).astimezone().replace(tzinfo=None)
        preset_files.load(file)
        return Found(file, source, when, str(doc.get("name", "")), lock=lock)
    except (OSError, ValueError, TypeError, AttributeError, KeyError, presets.PresetError) as e:
        return Found(file, None, when, file.name, error=presets.one_line(str(e)), lock=lock)


class RecoveryPrompt:
    """'Unsaved work found' at start: Restore (Enter), Open saved file (O), Discard (D);
    Escape decides later (the file stays for the next start)."""

    def __init__(self, recovery: Recovery) -> None:
        self.recovery = recovery
        self.pending: list[Found] = recovery.find()
        self._opened = False

    @property
    def open(self) -> bool:
        return bool(self.pending)

    def draw(self) -> None:
        if not self.pending:
            return
        from imgui_bundle import imgui

        from .files import begin_modal
        from .panel import RECTS, _rect

        found = self.pending[0]
        if not begin_modal(self, "Unsaved work found"):
            return
        imgui.text("lighteditor was closed without saving:")
        imgui.text(found.describe())
        choice = ""
        if found.error:
            imgui.text_colored(imgui.ImVec4(1, 0.4, 0.35, 1),
                               f"the recovery copy cannot be read: {found.error}")
        else:
            if imgui.button("Restore (Enter)") or imgui.is_key_pressed(imgui.Key.enter):
                choice = "restore"
            RECTS["recovery.restore"] = _rect()
            imgui.same_line()
            can_open = found.source is not None and found.source.is_file()
            imgui.begin_disabled(not can_open)
            if imgui.button("Open saved file (O)") or (can_open and imgui.is_key_pressed(imgui.Key.o)):
                choice = "open"
            imgui.end_disabled()
            RECTS["recovery.open"] = _rect()
            imgui.same_line()
        if imgui.button("Discard (D)") or imgui.is_key_pressed(imgui.Key.d):
            choice = "discard"
        RECTS["recovery.discard"] = _rect()
        imgui.same_line()
        if imgui.button("Later (Esc)") or imgui.is_key_pressed(imgui.Key.escape):
            choice = "later"
        if choice:
            self.choose(choice)
            imgui.close_current_popup()
            self._opened = False
        imgui.end_popup()

    def choose(self, choice: str) -> None:
        """Act on the first pending recovery file: restore, open, discard or later."""
        found = self.pending.pop(0)
        r = self.recovery
        if choice == "restore":
            r.restore(found)
            for other in self.pending:             # one document at a time: the rest wait
                r.release(other)
            self.pending = []
        elif choice == "open":
            r.open_saved(found)
        elif choice == "discard":
            r.discard(found)
        else:
            r.release(found)

    def close(self) -> None:
        for found in self.pending:
            self.recovery.release(found)
        self.pending = []


__all__ = ["DELAY_S", "MAX_WAIT_S", "Found", "Recovery", "RecoveryPrompt", "recovery_dir", "recovery_text"]
