"""usd-core in a process of its own: a stage is read by a worker, so that what crashes
usd-core's native code (a 4 KB crate file with one byte changed ends ``Usd.Stage.Open`` in a
segmentation fault, usd-core 26.11: tests/test_usd_isolation.py) ends the worker, not the
editor with the user's unsaved work. The worker runs one function of this package and sends
back its value (the meshes as numpy arrays, the lights, the camera) pickled; an exception it
raises comes back and is raised here. A worker that dies, runs out of time or of memory is
one :class:`UsdError` naming the file.

``LIGHTEDITOR_USD_IN_PROCESS=1`` reads stages in this process instead (the worker itself
does, and the fuzzer's worker, which is a process of its own already). What the isolation
costs is in docs/benchmarks.md ("A stage read in a process of its own")."""

from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys

from .stage import UsdError, pxr

__all__ = ["IN_PROCESS", "MEMORY", "SECONDS", "isolated"]

IN_PROCESS = "LIGHTEDITOR_USD_IN_PROCESS"
SECONDS = 600                 # one stage's reading at most (the 1.3M-triangle stage: about 2 s)
# the worker's address space: 8 GiB, or half the machine's memory where that is less (2 GiB at
# least). A crate file with one byte changed made usd-core take 16.4 GB in one process until
# the kernel killed it (tests/fuzz_corpus/usd-crate-byte-claims-gigabytes); under the limit
# its allocation fails and the prim is a note.
MEMORY = max(2 << 30, min(8 << 30, os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2))


def in_process() -> bool:
    return os.environ.get(IN_PROCESS, "") not in ("", "0")


def isolated(target: str, where: str, *args):
    """``target`` ("module:function" of this package) called with ``args``: in a worker, or
    here where :func:`in_process`. ``where`` (the file) names it in a failure."""
    module, name = target.split(":")
    if not module.startswith(__package__ + "."):
        raise ValueError(f"not a USD reader: {target}")
    _have_pxr()                       # (no usd-core: the message saying how to install it, from here)
    if in_process():
        import importlib

        return getattr(importlib.import_module(module), name)(*args)
    env = dict(os.environ, **{IN_PROCESS: "1"})
    try:
        proc = subprocess.run([sys.executable, "-m", __name__], input=pickle.dumps((target, args)),
                              capture_output=True, timeout=SECONDS, env=env, check=False)
    except subprocess.TimeoutExpired:
        raise UsdError(f"{where}: usd-core took over {SECONDS} s reading it: not opened") from None
    if proc.stderr:                  # (usd-core's own warnings, as when it ran here)
        sys.stderr.write(proc.stderr.decode("utf-8", "replace"))
    if proc.returncode != 0 or not proc.stdout:
        code = proc.returncode
        how = f"signal {signal.Signals(-code).name}" if code < 0 and -code in signal.valid_signals() \
            else f"exit {code}"
        raise UsdError(f"{where}: usd-core crashed reading it ({how}): not opened (the file is damaged "
                       "or not a stage usd-core can read)")
    ok, value = pickle.loads(proc.stdout)
    if not ok:
        raise value
    return value


def _have_pxr() -> None:
    """UsdError saying how to install usd-core where it is missing, without importing it here
    (the editor's process need never load usd-core to read a stage)."""
    import importlib.util

    try:
        found = "pxr" in sys.modules and sys.modules["pxr"] is not None or importlib.util.find_spec("pxr")
    except (ImportError, ValueError):
        found = None
    if not found:
        pxr()                         # (raises the UsdError that says how)


def _main() -> None:
    import importlib
    import resource

    os.environ[IN_PROCESS] = "1"
    try:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
    except (ValueError, OSError):     # (a lower hard limit is already set: that one holds)
        pass
    target, args = pickle.loads(sys.stdin.buffer.read())
    module, name = target.split(":")
    out = sys.stdout.buffer
    sys.stdout = sys.stderr           # (anything printed goes with the warnings, not into the reply)
    try:
        reply = (True, getattr(importlib.import_module(module), name)(*args))
    except MemoryError:
        reply = (False, UsdError(f"{args[0] if args else 'the stage'}: usd-core ran out of memory reading it "
                                 f"(over {MEMORY >> 30} GiB): not opened"))
    except Exception as e:  # noqa: BLE001 - raised again in the caller, as it would have been there
        reply = (False, e)
    try:
        data = pickle.dumps(reply, protocol=pickle.HIGHEST_PROTOCOL)
    except Exception as e:  # noqa: BLE001 - an exception that does not pickle: its message
        data = pickle.dumps((False, UsdError(" ".join(str(e).split())[:300] or type(e).__name__)))
    out.write(data)
    out.flush()
    sys.stderr.flush()
    os._exit(0)                       # (no teardown of usd-core's and numpy's memory: the caller waits on it)


if __name__ == "__main__":
    _main()
