"""A band too dear even at its thinnest is drawn in pieces side by side, and a band draws
only the model's faces that can reach it (gpu/bands.py, gpu/band_faces.py): the pixels are
the whole frame's bit for bit, the pieces share a band's cost, and the faces drawn are few."""

from __future__ import annotations

import numpy as np

from lighteditor.bench.scenes import model_scenes
from lighteditor.gpu import band_faces
from lighteditor.gpu.band_faces import GAP, runs
from lighteditor.gpu.bands import MIN_COLS, MIN_ROWS, BandedPass
from lighteditor.gpu.passes import read_float
from lighteditor.gpu.renderer import Renderer

SIZE = (331, 150)


def _model():
    p = model_scenes(600)[0]                    # a model on its ground, a casting lamp: the shadow cache's passes
    p.ground = True
    return p


def test_runs_join_near_ones_and_stay_few():
    mask = np.zeros(1000, bool)
    mask[10:20] = mask[20 + GAP:30 + GAP] = True       # a gap of GAP: one run
    mask[500:501] = True
    assert runs(mask) == [(10, 20 + GAP), (500, 1)]
    assert runs(np.zeros(5, bool)) == []
    assert runs(np.ones(5, bool)) == [(0, 5)]
    many = np.zeros(10_000, bool)
    many[::200] = True                                  # 50 runs, 199 apart
    many[1000:1003] = True
    got = runs(many, most=8)
    assert len(got) == 8 and all(many[a:a + n].any() for a, n in got)
    assert sum(many[a:a + n].sum() for a, n in got) == many.sum()   # every face still drawn


def test_a_band_in_pieces_is_the_whole_frame_bit_for_bit(gl_ctx, monkeypatch):
    r = Renderer(gl_ctx)
    p = _model()
    drawn = []
    real = band_faces.BandFaces.ranges

    def spy(self, r, parts, i, mats, ranges=None):
        out = real(self, r, parts, i, mats, ranges)
        if r.region is not None and parts.items[i].sides is not None:
            drawn.append(sum(total for _, _, total in out))
        return out

    monkeypatch.setattr(band_faces.BandFaces, "ranges", spy)
    for offset in ((0.0, 0.0), (0.375, -0.125)):
        whole = read_float(r.draw_radiance(p, SIZE, offset, encode=False)).copy()
        dear = np.full(SIZE[1], 100.0)                  # every row "100 ms": every band at its thinnest, in pieces
        job = BandedPass(r, p, SIZE, offset, budget_ms=4.0, profile=dear)
        shown = (r._shown, r._serial)
        while not job.step():
            assert (r._shown, r._serial) == shown, "a piece changed the image shown"
        assert set(job.heights) == {MIN_ROWS} | ({SIZE[1] % MIN_ROWS} - {0})
        assert max(job.widths) < SIZE[0] and min(job.widths) >= MIN_COLS
        assert sum(h * w for h, w in zip(job.heights, job.widths)) == SIZE[0] * SIZE[1]
        assert np.array_equal(read_float(job.texture), whole), offset
    faces = r.scenes[next(iter(r.scenes))].mesh.indices.size // 3
    assert drawn and min(drawn) == 0 and np.median(drawn) < faces / 4, (faces, drawn[:20])


def test_the_pieces_share_a_bands_cost():
    job = BandedPass.__new__(BandedPass)            # the rule alone
    job.rect, job.rows, job.budget_ms = (0, 0, 640, 480), MIN_ROWS, 10.0
    job._col_ms = np.full(640, np.nan)
    job._plan(35.0)
    assert job.cols == 4 and job._ends == [160, 320, 480, 640]      # unmeasured: equal widths
    job._col_ms[:] = 0.01
    job._col_ms[192:448] = 0.5                      # the model in the middle columns
    job._plan(35.0)
    widths = np.diff([0, *job._ends])
    assert job.cols == 4 and widths.min() >= MIN_COLS
    assert min(widths[0], widths[-1]) > 200 and max(widths[1:-1]) < 80         # ~254, 66, 66, 254
    job._col_ms[:] = 0.01
    job._col_ms[:20] = 5.0                          # one piece's hiccup, all in its first columns (CI, 3.11):
    job._plan(35.0)                                 # the edges move on to MIN_COLS apart, not away
    assert job.cols == 4 and np.diff([0, *job._ends]).min() >= MIN_COLS, job._ends
    job._plan(9.0)
    assert job._ends == [640]                       # within the budget: one piece
    job.rows = 2 * MIN_ROWS
    job._plan(35.0)
    assert job._ends == [640]                       # thicker than the thinnest: thinner rows first


def test_a_rising_row_cost_is_expected_to_go_on_rising():
    """Without an earlier pass, a pass climbing from the floor into a model (each band's rows
    dearer than the last's) sizes the next band for the rise, not for the last band's cost."""
    job = BandedPass.__new__(BandedPass)            # the rule alone
    job.rect, job.size, job.budget_ms, job._per_row = (0, 0, 640, 480), (640, 480), 16.0, None
    job._col_ms = np.full(640, np.nan)
    job.rows = 32
    job._grow(32, 8.0)                              # 0.25 ms a row: twice the rows, 16 ms expected
    assert job.rows == 64 and job.cols == 1
    job._grow(64, 32.0)                             # 0.5 a row, twice the last: expect 1.0 a row
    assert job.rows == 16
    job._grow(16, 8.0)                              # 0.5 again: no rise, 32 rows fit
    assert job.rows == 32
    job._grow(32, 128.0)                            # 4.0 a row, eightfold: expect twofold (8.0): the
    assert job.rows == MIN_ROWS and job.cols == 2   # thinnest band, 32 ms, in 2 pieces
