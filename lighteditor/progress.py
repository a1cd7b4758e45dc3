"""The progress bar of long computations (the float64 reference of thousands of lights, bench's
suite, render's batches): tqdm's, through ``tqdm.auto``, so a terminal shows what its users'
other tools show (rate, time left) and a notebook shows a widget. A :class:`ProgressBar` is
called as the computations report, ``bar(done, total[, label])``; it stays silent for the first
``delay`` seconds (quick computations print nothing) and ends its line when done.

Imports nothing of ours (a leaf, beside ``scene``); tqdm is imported on first use, so that
``import lighteditor`` stays cheap.
"""

from __future__ import annotations

import threading

DELAY = 2.0          # seconds before the bar shows: quick computations stay quiet
LABEL = 40           # characters of a label shown


class ProgressBar:
    """Call with (done, total[, label]); shows once ``delay`` seconds have passed. ``unit``:
    what the total counts ("blocks", "runs", "images"); ``stream``: where a terminal bar goes
    (stderr by default)."""

    def __init__(self, label: str = "", stream=None, delay: float | None = None, unit: str = "blocks") -> None:
        self.label, self.stream, self.unit = label, stream, unit
        self.delay = DELAY if delay is None else delay
        self._bar = None
        self._lock = threading.Lock()          # the reference's blocks report from worker threads

    def __call__(self, done: int, total: int, label: str | None = None) -> None:
        with self._lock:
            if label is not None:
                self.label = label
            if self._bar is None:
                from tqdm.auto import tqdm

                self._bar = tqdm(total=total, desc=self.label[:LABEL], unit=f" {self.unit}", unit_scale=False,
                                 file=self.stream, delay=self.delay, leave=True, dynamic_ncols=True,
                                 mininterval=0.2)
            bar = self._bar
            if bar.total != total:
                bar.total = total
            if label is not None:
                bar.set_description_str(self.label[:LABEL], refresh=False)
            bar.update(done - bar.n)              # absolute: a later stage may restart the count
            if done >= total:
                bar.close()
                self._bar = None
