"""Where a frame's time goes, pass by pass, when asked (``bench --passes-timing``, the
editor's View > Timings): ``PassClock``.

While a frame is open (``begin`` ... ``end``) with the clock on, each ``mark(name)`` calls
``ctx.finish()`` (the GPU done with what it was given) and books the wall time since the
previous mark to ``name``: the pass's Python (packing, uniforms, draw calls) and its GPU
work, which llvmpipe's timer queries would misreport. ``end`` books the rest to ``other``
and the frame's total; so the split adds up to the total (the same clock's differences).
Off (the default), ``mark`` returns at once: normal frames call no ``finish()`` per pass.

Passes: ``pack`` (lights packed, shadow occluder masks), ``upload`` (the light arrays),
``cull`` (per-piece light lists and their upload), ``shadow`` (the shadow cache's id and
visibility passes), ``phong`` (the forward pass), ``relight`` (an edit's relit pieces),
``aa`` (jittered samples accumulated), ``encode`` (to 8 bits or the window), ``ui``
(panel and gizmos), ``other`` (what lies between them: reading back, the caller's work)."""

from __future__ import annotations

import time
from collections import deque

__all__ = ["PASSES", "PassClock"]

PASSES = ("pack", "upload", "cull", "shadow", "phong", "relight", "aa", "encode", "ui", "other")


class PassClock:
    """Per-pass wall times of the last frames (``frames``: dicts of pass -> seconds, with
    ``total``), when ``on``."""

    def __init__(self, ctx, keep: int = 120) -> None:
        self.ctx = ctx
        self.on = False
        self.frames: deque[dict[str, float]] = deque(maxlen=keep)
        self._frame: dict[str, float] | None = None
        self._t0 = self._last = 0.0

    def begin(self) -> None:
        """Open a frame (with the clock on; else nothing)."""
        if not self.on:
            self._frame = None
            return
        self.ctx.finish()
        self._frame = {}
        self._t0 = self._last = time.perf_counter()

    def mark(self, name: str) -> None:
        """Book the time since the last mark to ``name`` (with a frame open)."""
        if self._frame is None:
            return
        self.ctx.finish()
        now = time.perf_counter()
        self._frame[name] = self._frame.get(name, 0.0) + (now - self._last)
        self._last = now

    def end(self) -> dict[str, float] | None:
        """Close the frame: the rest to ``other``; returns its split (None: the clock is off)."""
        if self._frame is None:
            return None
        self.mark("other")
        frame, self._frame = self._frame, None
        frame["total"] = self._last - self._t0
        self.frames.append(frame)
        return frame

    def medians(self) -> dict[str, float]:
        """Each pass's median over the frames kept, in ms (passes a frame lacks count 0)."""
        import numpy as np

        if not self.frames:
            return {}
        names = [p for p in (*PASSES, "total") if any(p in f for f in self.frames)]
        return {p: round(1000 * float(np.median([f.get(p, 0.0) for f in self.frames])), 4) for p in names}
