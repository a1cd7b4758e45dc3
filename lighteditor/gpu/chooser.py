"""Relight or draw the whole frame: whichever an edit frame costs less, measured.

Relighting (gpu/relight.py) shades only the edited light, only where it matters, over a
base image of the others; it wins where lights are many and small (many_short_range: tens
of times a full frame) and loses where they are few and each covers the screen (its deep
framebuffer's reads and writes cost more than shading three lights again). Which of the
two a scene is depends on the scene, the edited light and the machine, so the renderer
measures both: an edit frame's wall time (``ctx.finish()`` at its end, on the frames it
samples) is booked to the path it took, and the next frames take the path whose recent
median is lower. While the two are within 2x of each other, every ``EXPLORE`` frames the
other path is taken once, so a change (the light moved into a corner) is seen; far apart
(relighting 10x cheaper), never: a drag never pays a whole frame for the look. ``Renderer.stats.path`` says
which path the last edit frame took.

The decision alone (``choose``) is a function of the costs, tested as such."""

from __future__ import annotations

import time
from collections import deque

import numpy as np

__all__ = ["EXPLORE", "PathChooser", "choose", "edit_frame"]

EXPLORE = 24          # edit frames between two tries of the path not taken
KEEP = 5              # frame times kept per path (their median decides)
SLACK = 1.0           # relight while it costs at most this times a full frame
CLOSE = 0.5           # the other path is tried again only while the two are this close (no 10x hitch)


def choose(relight_ms: float | None, full_ms: float | None) -> str:
    """The path for the next edit frame from the paths' recent costs (None: not measured
    yet; relighting is tried first, as before the chooser, and its first frame, a whole
    one, measures the other path)."""
    if relight_ms is None or full_ms is None:
        return "relight" if relight_ms is None else "full"
    return "relight" if relight_ms <= SLACK * full_ms else "full"


class PathChooser:
    """The costs of the two paths for one scene context, and the decision."""

    def __init__(self) -> None:
        self.costs: dict[str, deque] = {"relight": deque(maxlen=KEEP), "full": deque(maxlen=KEEP)}
        self.context = None
        self.frames = 0
        self.force: str | None = None      # "relight" or "full": that path always (bench --path, tests)

    def reset(self, context) -> None:
        """A new scene, camera or size: the costs measured no longer hold."""
        if context != self.context:
            self.context = context
            for c in self.costs.values():
                c.clear()

    def median(self, path: str) -> float | None:
        c = self.costs[path]
        return float(np.median(c)) if c else None

    def pick(self) -> str:
        """The path for this edit frame."""
        self.frames += 1
        if self.force is not None:
            return self.force
        relight, full = self.median("relight"), self.median("full")
        path = choose(relight, full)
        if (relight is not None and full is not None and self.frames % EXPLORE == 0
                and min(relight, full) > CLOSE * max(relight, full)):
            path = "full" if path == "relight" else "relight"          # close: try the other now and then
        return path

    def record(self, path: str, seconds: float) -> None:
        self.costs[path].append(1000.0 * seconds)


def edit_frame(r, relighter, preset, size, changed):
    """Renderer.draw_edit where relighting is possible: the cheaper path, timed and booked
    (a relight frame only when it was a relight alone, not a rebuild of its base image)."""
    from .geometry import scene_key

    c, chooser = preset.camera, r.chooser
    chooser.reset((scene_key(preset), (c.position, c.target, c.up, c.fov_y_deg, c.near, c.far), size,
                   r.strategy, r.budget, r.shadows))
    path = chooser.pick()
    s = r.stats
    before = (s.relights, s.rebuilds, s.full_frames)
    with Timed(r.ctx) as t:
        if path == "relight":
            # after full frames the relighter finds out itself what changed since its own last one
            tex = relighter.frame(preset, size, None if r.stats.path == "full" else changed)
        else:
            r.mark_dirty()
            tex = r.draw_radiance(preset, size)
            s.chosen_full += 1
    done = (s.relights - before[0], s.rebuilds - before[1], s.full_frames - before[2])
    if path == "full" or done == (0, 0, 1):          # (the relighter drew a whole frame: its cost too)
        chooser.record("full", t.seconds)
    elif done == (1, 0, 0):                          # a relight alone (not a rebuild of its base)
        chooser.record("relight", t.seconds)
    s.path = path
    return tex


class Timed:
    """``with Timed(ctx) as t:`` ... ``t.seconds``: wall time to ``ctx.finish()``."""

    def __init__(self, ctx) -> None:
        self.ctx = ctx
        self.seconds = 0.0

    def __enter__(self):
        self._t0 = time.perf_counter()
        return self

    def __exit__(self, *exc) -> None:
        self.ctx.finish()
        self.seconds = time.perf_counter() - self._t0
