"""Reading user files defensively: only regular files, never more than a stated limit
(a preset path can name /dev/zero, a pipe or a 40 GB file)."""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path


class TooLarge(ValueError):
    """A file over the size limit; the message names it and the limit."""


def check_size(path: Path, size: int, limit: int, what: str) -> None:
    if size > limit:
        raise TooLarge(f"{path}: too large for a {what} ({size / 2**20:.1f} MiB; "
                       f"the limit is {limit / 2**20:g} MiB)")


def regular_file(path: str | os.PathLike, limit: int, what: str) -> os.stat_result:
    """The stat of ``path`` if it is a regular file of at most ``limit`` bytes; raises
    FileNotFoundError, IsADirectoryError, OSError (not a regular file) or TooLarge."""
    p = Path(path)
    st = os.stat(p)
    if stat.S_ISDIR(st.st_mode):
        raise IsADirectoryError(errno.EISDIR, "is a folder", str(p))
    if not stat.S_ISREG(st.st_mode):
        raise OSError(errno.EINVAL, "not a regular file (a device, pipe or socket)", str(p))
    check_size(p, st.st_size, limit, what)
    return st


def read_limited(path: str | os.PathLike, limit: int, what: str) -> bytes:
    """All bytes of a regular file of at most ``limit`` bytes (see :func:`regular_file`)."""
    p = Path(path)
    regular_file(p, limit, what)
    with open(p, "rb") as f:
        data = f.read(limit + 1)
    check_size(p, len(data), limit, what)      # it grew since stat
    return data


def read_or_fail(path: str | os.PathLike, limit: int, what: str, error: type[Exception], noun: str) -> bytes:
    """:func:`read_limited`, with every failure one ``error`` naming the file: missing, a
    folder (``is a folder, not a <noun>``), too large, or unreadable."""
    p = Path(path)
    try:
        return read_limited(p, limit, what)
    except FileNotFoundError:
        raise error(f"{p}: no such file") from None
    except IsADirectoryError:
        raise error(f"{p}: is a folder, not a {noun}") from None
    except TooLarge as e:
        raise error(str(e)) from None
    except OSError as e:
        raise error(f"{p}: cannot read: {e.strerror or e}") from None


__all__ = ["TooLarge", "check_size", "read_limited", "read_or_fail", "regular_file"]
