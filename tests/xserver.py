"""An Xvfb for the real-window tests, on a display it picks itself (``-displayfd``): the server
skips displays held by a live server and clears the locks of dead ones, where a test that chose
the first number without a lock file ran out of numbers once killed servers had left 100 of
them behind (CI stop 57). Stopped with SIGTERM, the server removes its own lock and socket."""

from __future__ import annotations

import os
import select
import subprocess
import time

__all__ = ["start_x", "stop_x"]


def start_x(screen: str = "1400x900x24", *args: str, seconds: float = 30.0) -> tuple[subprocess.Popen, str]:
    """(the server, its display name ":N") once it answers; ``args`` go to Xvfb (``-dpi``)."""
    r, w = os.pipe()
    # -noreset: without it the server resets each time its last client (one test's editor)
    # leaves, and the next editor can reach it mid-reset ("Cannot connect", CI stop 54)
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", screen, "-nolisten", "tcp",
                             "-noreset", *args], pass_fds=(w,), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    os.close(w)
    try:
        number = b""
        deadline = time.monotonic() + seconds
        while not number.endswith(b"\n"):            # the server writes its number once it listens
            ready, _, _ = select.select([r], [], [], max(deadline - time.monotonic(), 0.0))
            chunk = os.read(r, 16) if ready else b""
            assert chunk, "Xvfb did not start"        # (nothing by the deadline, or it exited)
            number += chunk
    finally:
        os.close(r)
        if not number.endswith(b"\n"):
            stop_x(proc)
    name = f":{number.decode().strip()}"
    env = dict(os.environ, DISPLAY=name)
    while subprocess.run(["xdotool", "getdisplaygeometry"], env=env, capture_output=True,
                         check=False).returncode != 0:
        assert proc.poll() is None and time.monotonic() < deadline, "Xvfb did not answer"
        time.sleep(0.2)
    return proc, name


def stop_x(proc: subprocess.Popen) -> None:
    """SIGTERM, so the server removes its lock file and socket (SIGKILL leaves both)."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)
