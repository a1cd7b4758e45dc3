"""Every file lighteditor writes goes through :func:`atomic_write`.

A temporary file beside the target (same folder, so the rename cannot cross file
systems), written, flushed and fsynced, renamed over the target, then the folder
fsynced so the rename itself survives a power cut (python-atomicwrites does the same).
Readers see the old file or the new one, never a half-written one.

- A new file gets the permissions the user's umask gives (``0o666 & ~umask``), as
  ``open(path, "w")`` would; a replaced file keeps its mode (and, where we may, owner).
- A symlink is written *through*: its target is replaced and the link stays a link;
  the returned :class:`Written` says so (``through_symlink``, ``target``).
- Failures (disk full, a read-only or missing folder, a path that is a folder, a
  device or pipe) raise :class:`WriteError`: an ``OSError`` whose text is one line
  naming the file. The old file is left as it was and the temporary file is removed.
"""

from __future__ import annotations

import errno
import logging
import os
import secrets
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO, Callable

log = logging.getLogger("lighteditor.io.writes")

Content = bytes | str | Callable[[BinaryIO], object]


class WriteError(OSError):
    """A file that could not be written; ``str()`` is one line naming the file."""

    def __init__(self, path: os.PathLike | str, reason: str, err: int | None = None,
                 verb: str = "cannot write") -> None:
        super().__init__(err, reason, str(path))
        self.path = Path(path)
        self.reason = reason
        self.verb = verb

    def __str__(self) -> str:
        return f"{self.path}: {self.verb}: {self.reason}"


@dataclass(frozen=True)
class Written:
    """What :func:`atomic_write` did."""

    path: Path               # the path as given
    target: Path             # the regular file actually replaced (differs through a symlink)
    through_symlink: bool    # ``path`` is a symlink; it was kept and ``target`` written
    created: bool            # no file was there before
    mode: int                # the permission bits the file has now

    def describe(self) -> str:
        """``path``, or ``path (through the symlink to target)``."""
        if self.through_symlink:
            return f"{self.path} (through the symlink to {self.target})"
        return str(self.path)


_HINTS = {
    errno.ENOSPC: "disk full",
    getattr(errno, "EDQUOT", -1): "disk quota exceeded",
    errno.EROFS: "the folder is on a read-only file system",
}


def _reason(e: OSError, folder: Path, creating_temp: bool) -> str:
    text = e.strerror or str(e)
    if e.errno in _HINTS:
        return f"{text} ({_HINTS[e.errno]})"
    if creating_temp and e.errno in (errno.EACCES, errno.EPERM):
        return f"{text} (the folder {folder} is not writable)"
    if e.errno == errno.EISDIR:
        return "is a folder, not a file"
    return text


def current_umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path: str | os.PathLike, content: Content, *, encoding: str = "utf-8",
                 verb: str = "cannot write") -> Written:
    """Write ``content`` (bytes, text, or a function that writes into a binary file)
    to ``path`` atomically. ``verb`` starts the reason in messages ("cannot save")."""
    p = Path(path)
    through = p.is_symlink()
    target = Path(os.path.realpath(p)) if through else p
    if through and target.is_symlink():
        raise WriteError(p, "the symlink points to itself (a loop)", errno.ELOOP, verb)
    if target.is_dir():
        raise WriteError(p, "is a folder, not a file", errno.EISDIR, verb)
    folder = target.parent
    if not folder.is_dir():
        raise WriteError(p, f"folder {folder} does not exist", errno.ENOENT, verb)
    try:
        old = os.stat(target)
    except FileNotFoundError:
        old = None
    except OSError as e:
        raise WriteError(p, _reason(e, folder, False), e.errno, verb) from None
    if old is not None and not stat.S_ISREG(old.st_mode):
        raise WriteError(p, "is not a regular file (a device, pipe or socket)", errno.EINVAL, verb)

    tmp = folder / f".{target.name}.{secrets.token_hex(4)}.tmp"
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    try:
        # new: 0o666 filtered by the umask, as open() does; replaced: private until chmod below
        fd = os.open(tmp, flags, 0o666 if old is None else 0o600)
    except OSError as e:
        raise WriteError(p, _reason(e, folder, True), e.errno, verb) from None
    done = False
    try:
        with os.fdopen(fd, "wb") as f:
            if old is not None:
                _keep_owner_and_mode(f.fileno(), old)
            if isinstance(content, str):
                f.write(content.encode(encoding))
            elif isinstance(content, (bytes, bytearray, memoryview)):
                f.write(content)
            else:
                content(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
        done = True
    except OSError as e:
        raise WriteError(p, _reason(e, folder, False), e.errno, verb) from None
    finally:
        if not done:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    _fsync_folder(folder)
    if through:
        log.info("%s: wrote through the symlink to %s", p, target)
    mode = stat.S_IMODE(old.st_mode) if old is not None else 0o666 & ~current_umask()
    return Written(p, target, through, old is None, mode)


def _keep_owner_and_mode(fd: int, old: os.stat_result) -> None:
    if hasattr(os, "fchown") and (old.st_uid, old.st_gid) != (os.getuid(), os.getgid()):
        try:
            os.fchown(fd, old.st_uid, old.st_gid)    # only root (or the same group) may
        except OSError:
            pass
    if hasattr(os, "fchmod"):
        os.fchmod(fd, stat.S_IMODE(old.st_mode))


def _fsync_folder(folder: Path) -> None:
    """Make the rename durable; folders cannot be opened for fsync on Windows."""
    if not hasattr(os, "O_DIRECTORY"):
        return
    try:
        dfd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)


def remove_quietly(path: str | os.PathLike) -> bool:
    """Delete a file if it is there; True when it was removed."""
    try:
        os.unlink(path)
        return True
    except FileNotFoundError:
        return False
    except OSError:
        return False


__all__ = ["WriteError", "Written", "atomic_write", "current_umask", "remove_quietly"]
