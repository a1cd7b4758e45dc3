"""The whole frame, as the user waits for it: ``FrameClock`` times every frame from the start
of its work to the swap (scene, refinement, viewport, gizmos, UI, swap), always on and with
the wall clock only (no ``ctx.finish()`` of its own: what the GPU still owes lands in the
part that waits for it, in the end the swap). The Status shows its median over the last
second (panel.py); ``lighteditor --frame-log FILE`` writes one JSON line a frame.

A frame's ``kind`` says what it drew: ``scene`` (the view redrawn after a change, at
``scale`` of full resolution), ``refine`` (an anti-aliasing sample at rest), ``prime``,
``footprints`` (work at rest), ``ui`` (the interface only, over the scene's last image) or
``still`` (the interface built, and the frame the last one again: nothing drawn, no swap;
editor/still_frame.py)."""

from __future__ import annotations

import json
import time
from collections import deque
from pathlib import Path

import numpy as np

__all__ = ["FrameClock", "PARTS"]

PARTS = ("scene", "refine", "viewport", "gizmos", "ui", "swap")


class FrameClock:
    def __init__(self, log: str | Path | None = None, keep: int = 600) -> None:
        self.frames: deque[tuple[float, float, str, float]] = deque(maxlen=keep)   # (end, ms, kind, rest ms)
        self._t0: float | None = None
        self._last = 0.0
        self._parts: dict[str, float] = {}
        self.kind = "ui"
        self.scale = 1.0
        self._shown, self._shown_at = None, 0.0
        self.log_path = Path(log) if log else None
        self._log = None
        if self.log_path is not None:
            self.log_path.parent.mkdir(parents=True, exist_ok=True)
            self._log = self.log_path.open("a", encoding="utf-8", buffering=1)   # a line a frame

    def begin(self) -> None:
        """Open a frame (closing one no swap closed: a headless window's)."""
        if self._t0 is not None:
            self.end(swapped=False)
        self._t0 = self._last = time.perf_counter()
        self._parts, self.kind, self.scale = {}, "ui", 1.0

    def mark(self, part: str) -> None:
        """Book the time since the last mark to ``part``."""
        if self._t0 is None:
            return
        now = time.perf_counter()
        self._parts[part] = self._parts.get(part, 0.0) + 1000.0 * (now - self._last)
        self._last = now

    def end(self, swapped: bool = True) -> None:
        """Close the frame (after the swap: its wait is ``swap``)."""
        if self._t0 is None:
            return
        if swapped:
            self.mark("swap")
        now = time.perf_counter()
        total = 1000.0 * (now - self._t0)
        self._t0 = None
        rest = total - self._parts.get("scene", 0.0) - self._parts.get("refine", 0.0)
        self.frames.append((now, total, self.kind, rest))
        if self._log is not None:
            row = {"t": round(now, 4), "ms": round(total, 2), "kind": self.kind, "scale": round(self.scale, 3),
                   **{p: round(self._parts[p], 2) for p in PARTS if p in self._parts}}
            self._log.write(json.dumps(row) + "\n")

    def recent(self, seconds: float = 1.0) -> np.ndarray:
        """The whole-frame times (ms) of the frames that ended in the last ``seconds`` (the
        last frame's, if none did)."""
        if not self.frames:
            return np.zeros(0)
        now = time.perf_counter()
        ms = [m for t, m, _, _ in self.frames if now - t <= seconds]
        return np.array(ms or [self.frames[-1][1]])

    def shown(self, seconds: float = 1.0, every: float = 0.25) -> np.ndarray:
        """``recent(seconds)`` as the Status plots it: refreshed at most every ``every`` seconds
        (a figure redrawn each frame cannot be read, and would redraw the whole panel each
        frame where only the viewport changed: editor/ui_layer.py)."""
        now = time.perf_counter()
        if self._shown is None or now - self._shown_at >= every:
            self._shown, self._shown_at = self.recent(seconds), now
        return self._shown

    def rest_ms(self, seconds: float = 1.0) -> float:
        """The median of what the frames of the last ``seconds`` that drew the scene (else
        all of them) spent beside it (viewport, gizmos, interface, swap): what a frame budget
        leaves the scene (editor/scene_step.py)."""
        now = time.perf_counter()
        recent = [(k, x) for t, _, k, x in self.frames if now - t <= seconds]
        drawn = [x for k, x in recent if k not in ("ui", "still")]   # (a frame that drew the scene encodes and waits more)
        rest = drawn or [x for k, x in recent if k != "still"]        # (a still frame neither draws nor swaps)
        return float(np.median(rest)) if rest else 0.0

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None
