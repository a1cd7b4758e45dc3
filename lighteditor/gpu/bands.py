"""A frame too slow for the editor's frame budget, drawn a band of rows at a time.

A model whose full frame takes two seconds on llvmpipe would hold the editor for two
seconds at rest, and input with it. ``BandedPass`` draws one pass of such a frame (the
exact one at pixel centres, or one anti-aliasing sample) as horizontal bands, one per
editor frame, each sized to the budget from what the last band cost, so input is answered
between bands and a change drops at most one band's work.

Each band is the full frame's pass (the same projection, viewport and programs, culling,
the shadow cache's passes, blended meshes) with its targets scissored to the band's rows
(``Renderer.region``, ``band_scissor``): every pixel is the one the whole frame gives, bit
for bit (tests compare), and a GPU (llvmpipe too) shades only the band's fragments. The
pass draws into a target of its own, so the image shown stays the one shown before
(``Renderer.show``'s state is kept across each band); when the last band is in, that target
holds the pass.

A pass may cover a rectangle of the frame only (``rect``: the footprints audit draws a light
alone over the rectangle its bounds leave it, footprints/footprint.py); its pixels are the
whole frame's there, and the target's others are left as they were."""

from __future__ import annotations

import time

import numpy as np

from .passes import float_texture

__all__ = ["MIN_COLS", "MIN_PIECE_MS", "MIN_ROWS", "BandedPass", "adopt_radiance", "band_scissor", "radiance_target"]

MIN_ROWS = 4          # a band is never thinner (each band repeats the per-frame work: vertices, setup;
                      # 4 rows of chair_model.obj at 900 px with its shadows traced: 10-15 ms, 8 rows 13-56)
MIN_COLS = 64         # a band too dear even at MIN_ROWS is drawn in pieces this wide at least,
MIN_PIECE_MS = 4.0    # ... and expected to cost this at least (each piece repeats the pass's fixed
                      # work, 1-2 ms on chair_model.obj: thinner pieces would mostly add it)


def band_scissor(r, fbo, on: bool = True) -> None:
    """Scissor ``fbo`` to the region of the band renderer ``r`` draws (``r.region``: x, y, w, h;
    ``on=False``: undo): each pass of a frame (the Phong pass, the shadow cache's) calls it on
    its target."""
    if r.region is not None:
        fbo.scissor = tuple(r.region) if on else None


def radiance_target(r, size: tuple[int, int]):
    """A radiance target (texture, depth, framebuffer) of ``r``'s kind, not its own."""
    tex = float_texture(r.ctx, size)
    depth = r.ctx.depth_renderbuffer(size)
    return tex, depth, r.ctx.framebuffer(color_attachments=[tex], depth_attachment=depth)


def adopt_radiance(r, target) -> None:
    """Make ``target`` (``radiance_target``'s, a pass drawn in bands) ``r``'s radiance target,
    and show it."""
    if r._radiance is not None and r._radiance is not target:
        for obj in r._radiance:
            obj.release()
    r._radiance = target
    r.show(target[0])


class BandedPass:
    """One pass of a ``size`` frame at sample ``offset``, drawn ``step`` by ``step`` into
    ``target`` (``radiance_target``'s: texture, depth, framebuffer).

    ``budget_ms``: what a band may take; the first band's rows come from ``ms_per_row``
    (a full frame's cost spread over its rows; None: ``MIN_ROWS``), the next ones from
    what the last took, a row's cost expected to rise as it rose from the band before (a pass
    climbing from the floor into a model: up to fourfold a band on chair_model.obj; ``ms_per_row``
    0: the whole pass in one band). ``rect`` (x, y, w, h,
    GL's y up): the part of the frame drawn (None: all of it).

    ``profile``: what each row cost in an earlier pass of the same frame (its ``row_ms``; an
    anti-aliasing sample after the exact frame). A row's cost is its content (a model's rows
    trace shadow rays, the floor's do not: on chair_model.obj they differ fivefold), so each
    band then takes the rows whose earlier costs fit the budget, scaled by how the last band
    compared with its own prediction (and at most twice the last band's rows).

    Where even ``MIN_ROWS`` rows are expected over the budget (4 rows of chair_model.obj at
    900 px, its shadows traced: 10-30 ms), the band is drawn in pieces side by side, as many
    as that cost needs (each at least ``MIN_COLS`` wide), one a step: a step is then a piece,
    and the band's rows are complete when its last piece is in."""

    def __init__(self, renderer, preset, size: tuple[int, int], offset=(0.0, 0.0), budget_ms: float = 33.0,
                 ms_per_row: float | None = None, target=None, rect=None, profile=None) -> None:
        self.r, self.preset = renderer, preset
        self.size = (int(size[0]), int(size[1]))
        self.offset = (float(offset[0]), float(offset[1]))
        self.budget_ms = max(1.0, float(budget_ms))
        self.rect = tuple(int(v) for v in rect) if rect is not None else (0, 0) + self.size
        self.y = self.rect[1]              # the rows below are drawn (from the bottom)
        self.x = self.rect[0]              # ... and of the band under way, the columns left of this
        self.bands = 0                     # steps drawn (bands, or pieces of one)
        self.rows = self._rows(float(self.size[1]) if ms_per_row == 0 else
                               self.budget_ms / ms_per_row if ms_per_row else MIN_ROWS)
        self._col_ms = np.full(self.rect[2], np.nan)   # each column's cost in the last band drawn in pieces
        self._plan(ms_per_row * self.rows if ms_per_row else 0.0)   # the pieces of the band under way
        self._band_ms = 0.0                # ... and their time so far
        self._per_row = None               # what a row cost in the last band (no profile: the trend)
        if target is None or tuple(target[0].size) != self.size:
            target = radiance_target(renderer, self.size)
        self.target = target
        self.ms: list[float] = []          # each step's time
        self.heights: list[int] = []       # ... its rows
        self.widths: list[int] = []        # ... and columns
        self.row_ms = np.full(self.size[1], np.nan)    # each row's cost, as its band measured it
        self.profile = None
        if profile is not None and len(profile) == self.size[1] and np.isfinite(profile).any():
            known = np.asarray(profile, np.float64)
            self.profile = np.where(np.isfinite(known), known, np.nanmean(known))
            self.rows = self._fit(1.0)
            self._plan(float(self.profile[self.y:self.y + self.rows].sum()))

    @property
    def texture(self):
        return self.target[0]

    @property
    def done(self) -> bool:
        return self.y >= self.rect[1] + self.rect[3]

    @property
    def progress(self) -> float:
        x0, y0, w, h = self.rect
        rows = min(self.rows, y0 + h - self.y)
        return min(1.0, (self.y - y0 + rows * (self.x - x0) / max(1, w)) / max(1, h))

    def _rows(self, rows: float) -> int:
        return int(min(self.size[1], max(MIN_ROWS, MIN_ROWS * int(rows // MIN_ROWS))))

    def _plan(self, cost: float) -> None:
        """The pieces (``cols``; ``_ends``: each one's right edge) of a band of ``self.rows`` rows
        expected to take ``cost`` ms: one unless it is as thin as a band gets and still over the
        budget. Where the last band drawn in pieces measured its columns, the pieces share its
        cost evenly (a model's columns cost more than the floor's), each ``MIN_COLS`` at least."""
        x0, w = self.rect[0], self.rect[2]
        cols = 1
        if self.rows <= MIN_ROWS and cost > self.budget_ms:
            cols = int(min(max(1, w // MIN_COLS), np.ceil(cost / max(self.budget_ms, MIN_PIECE_MS))))
        edges = np.arange(1, cols) * w // cols                       # equal widths, unmeasured
        if cols > 1 and np.isfinite(self._col_ms).all():
            c = np.cumsum(self._col_ms)
            edges = np.searchsorted(c, c[-1] * np.arange(1, cols) / cols) + 1
        ends, last = [], 0
        for e in edges:           # at least MIN_COLS each: an edge too near the last moves on, so
            e = max(int(e), last + MIN_COLS)      # a cost in a few columns still splits the band
            if w - e < MIN_COLS:
                break
            ends.append(x0 + e)
            last = e
        self._ends = ends + [x0 + w]
        self.cols = len(self._ends)

    def _fit(self, drift: float) -> int:
        """The rows from ``y`` whose cost in the profile, times ``drift``, fits the budget."""
        cost = np.cumsum(self.profile[self.y:]) * drift
        return self._rows(float(np.searchsorted(cost, self.budget_ms, side="right")))

    def step(self) -> bool:
        """Draw the next band, or piece of one (finished on the GPU, so its time is its cost);
        True once the last is in."""
        if self.done:
            return True
        r = self.r
        x0, y0, w, h = self.rect
        rows = min(self.rows, y0 + h - self.y)
        cols = next(e for e in self._ends if e > self.x) - self.x
        t0 = time.perf_counter()
        kept = (r._radiance, r._shown, r._shown_scale, r._change, r._serial)
        r._radiance, r.region = self.target, (self.x, self.y, cols, rows)
        try:
            r.draw_radiance(self.preset, self.size, self.offset, encode=False)
            r.ctx.finish()
        finally:
            r.region = None
            r._radiance, r._shown, r._shown_scale, r._change, r._serial = kept     # the image shown stays
        ms = 1000.0 * (time.perf_counter() - t0)
        self.ms.append(ms)
        self.heights.append(rows)
        self.widths.append(cols)
        self.bands += 1
        self._band_ms += ms
        if self.cols > 1:
            self._col_ms[self.x - x0:self.x - x0 + cols] = ms / cols
        self.x += cols
        if self.x < x0 + w:
            return False
        ms, self._band_ms, self.x = self._band_ms, 0.0, x0      # the band's rows are in
        self.row_ms[self.y:self.y + rows] = ms / rows
        predicted = None if self.profile is None else float(self.profile[self.y:self.y + rows].sum())
        self.y += rows
        if predicted is not None:             # the next band: the rows the earlier pass says fit (at most twice:
            drift = min(4.0, max(0.25, ms / max(predicted, 1e-3)))   # one band's drift may be its own noise)
            self.rows = min(self._fit(drift), self._rows(2 * rows))
            self._plan(drift * float(self.profile[self.y:self.y + self.rows].sum()))
        else:
            self._grow(rows, ms)
        return self.done

    def _grow(self, rows: int, ms: float) -> None:
        """The next band without a profile, after one of ``rows`` rows took ``ms``: as many rows
        as the budget holds (at most twice these), a row's cost expected to rise as fast as it
        rose from the band before (at most twofold)."""
        per_row = max(ms, 1e-3) / rows
        expect = per_row * (min(2.0, max(1.0, per_row / self._per_row)) if self._per_row else 1.0)
        self._per_row = per_row
        self.rows = self._rows(min(2 * rows, self.budget_ms / expect))
        self._plan(expect * self.rows)
