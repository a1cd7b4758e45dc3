"""The one progress bar on stderr, for long computations (the float64 reference of thousands
of lights, bench's suite, render's batches): silent for the first ``delay`` seconds, then
``[####....] 25 % of 48 blocks, 3.1 s, about 9 s left  label``, redrawn in place and ended
with a newline when done. A call may name what it is at (``bar(3, 12, "spot_stage.json")``)."""

from __future__ import annotations

import sys
import threading
import time

DELAY = 2.0          # seconds before the bar shows: quick computations stay quiet
WIDTH = 30


class ProgressBar:
    """Call with (done, total[, label]); shows once ``delay`` seconds have passed. ``unit``:
    what the total counts ("blocks", "runs", "files")."""

    def __init__(self, label: str = "", stream=None, delay: float = DELAY, unit: str = "blocks") -> None:
        self.label, self.stream, self.delay, self.unit = label, stream, delay, unit
        self.start = time.monotonic()
        self.shown = False
        self._last = 0.0
        self._lock = threading.Lock()

    def __call__(self, done: int, total: int, label: str | None = None) -> None:
        if label is not None:
            self.label = label
        now = time.monotonic()
        elapsed = now - self.start
        with self._lock:
            finished = done >= total
            if not self.shown and elapsed < self.delay:
                return                                  # quick: never shown
            if not finished and now - self._last < 0.2:
                return                                  # redrawn 5 times a second at most
            self._last = now
            stream = self.stream or sys.stderr
            filled = int(WIDTH * done / max(total, 1))
            eta = f", about {elapsed * (total - done) / done:.0f} s left" if done and not finished else ""
            stream.write(f"\r[{'#' * filled}{'.' * (WIDTH - filled)}] {100 * done // max(total, 1)} % of "
                         f"{total} {self.unit}, {elapsed:.1f} s{eta}  {self.label[:40]}\x1b[K")
            if finished:
                stream.write("\n")
            stream.flush()
            self.shown = True
