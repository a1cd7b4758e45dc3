"""The work at rest of a view whose full frame is over the frame budget, in bands.

``RestBands`` draws the exact frame after a reduced one, then each anti-aliasing sample,
as a ``gpu.bands.BandedPass``: one band of rows per editor frame, each sized to the scene's
budget, while the image shown stays the last one (the exact frame's rows drawn so far
encoded over it: the view sharpens band by band). When a pass is complete it is shown (the
exact frame) or added to the running mean (a sample, as editor/progressive.py adds one
drawn whole). A change cancels what is under way (editor/scene_step.py)."""

from __future__ import annotations

import numpy as np

from ..gpu.bands import BandedPass, adopt_radiance, radiance_target
from ..scene.samples import sample_offsets

__all__ = ["RestBands"]


class RestBands:
    def __init__(self) -> None:
        self.job: BandedPass | None = None
        self._what = None              # ("exact" | sample index, size) of the job
        self._targets: list = []       # full-size radiance targets, reused (never the one shown)
        self.bands = 0                 # bands drawn (tests read it)
        self._renderer = None
        self._revealed = None          # the kept image the last rows were revealed into
        self._profile = None           # each row's cost in this view's last complete pass (gpu/bands.py)
        self._width = 0
        self._row_ms = None            # ... the last view's mean a row and its width (the next view's first guess)

    @property
    def progress(self) -> float | None:
        """How much of the pass under way is drawn (None: none is)."""
        return None if self.job is None else self.job.progress

    @property
    def what(self):
        """The pass under way: "exact", or the anti-aliasing sample's index (None: none)."""
        return None if self._what is None else self._what[0]

    def changed(self) -> None:
        """The view changed: what is under way is dropped, and what its rows cost."""
        self.cancel()
        if self._profile is not None and np.isfinite(self._profile).any():
            self._row_ms = (float(np.nanmean(self._profile)), self._width)
        self._profile = None

    def cancel(self) -> None:
        self.job, self._what = None, None
        if self._renderer is not None:
            self._renderer.keep_screen = False

    def _target(self, r, size):
        """A full-size target whose texture is not the image shown (its 8 bits may be encoded again)."""
        for t in self._targets:
            if tuple(t[0].size) == tuple(size) and t[0] is not r._shown:
                return t
        for t in [t for t in self._targets if t[0] is not r._shown]:
            self._targets.remove(t)
            for obj in t:
                obj.release()
        self._targets.append(radiance_target(r, size))
        return self._targets[-1]

    def _step(self, editor, preset, size, budget: float, what, offset) -> BandedPass | None:
        """Draw the next band of pass ``what``; the pass once complete (else None)."""
        if self._what != (what, size):
            self.cancel()
            s = editor.scaler
            per_row = s.predict(size) / size[1] if s.ms_per_pixel is not None else None
            if self._row_ms is not None and self._profile is None:     # (the scaler learns the moving frames,
                per_row = max(per_row or 0.0, self._row_ms[0] * size[0] / self._row_ms[1])   # shadows dropped)
            self.job = BandedPass(editor.renderer, preset, size, offset, budget, per_row,
                                  self._target(editor.renderer, size), profile=self._profile)
            self._what = (what, size)
        r = editor.renderer
        r.navigating = False
        r.keep_screen = what == "exact"          # (the window's image kept, to reveal the rows drawn)
        self._renderer = r
        self.job.budget_ms = budget
        self.bands += 1
        # (the scaler does not learn from bands: a band's cost is its rows' content more than their count)
        y0 = self.job.y
        if not self.job.step():
            if what == "exact":          # the rows drawn so far shown over the reduced image the window keeps
                kept = r.screen_cache.key
                y0 = y0 if kept is not None and kept == self._revealed else 0
                self._revealed = r.reveal(self.job.texture, preset, (y0, self.job.y))
            return None
        job = self.job
        self._profile, self._width = job.row_ms, size[0]    # (the next pass of this view: its bands sized by it)
        self.cancel()
        return job

    def exact(self, editor, preset, size, budget: float) -> bool:
        """One band of the exact frame; True when it is complete and shown."""
        job = self._step(editor, preset, size, budget, "exact", (0.0, 0.0))
        if job is None:
            return False
        self._targets.remove(job.target)        # the renderer's now (picking, the light complexity read it)
        adopt_radiance(editor.renderer, job.target)
        return True

    def sample(self, editor, preset, size, budget: float) -> None:
        """One band of the next anti-aliasing sample; a complete one joins the mean."""
        aa, samples = editor.aa, editor.state.settings.samples
        job = self._step(editor, preset, size, budget, aa.done, sample_offsets(samples)[aa.done])
        if job is not None:
            aa.add(editor.renderer, job.texture, preset)

