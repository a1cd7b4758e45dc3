"""A non-integer shininess's bracket (shaders/include/area.glsl, ``bracket``, ``markov_krein``
and ``markov_krein6``) on the GPU, in float32, against the float64 truth: for measures of the
lobe's cosine x = w.u over random regions of the sphere (caps cut by both horizons, sampled
densely; a measure on [0, 1] is all the bracket assumes), the bracket from the integer moments
tau_lo .. tau_(lo+5) holds the value of x^s, and Markov-Krein's principal representations make it
far narrower than log-convexity alone: within half an 8-bit step (relative width 4.4e-3, sRGB's
steepest relative step) from s = 2 up. docs/lighting-model.md has the bounds."""

from __future__ import annotations

import numpy as np
import pytest

from lighteditor.io.resources import data_dir
from tests.gpu_rows import glsl_function, program, run_rows

pytestmark = pytest.mark.once       # numerics alike on every Python: .ci/run's first only (conftest.py)

HALF_STEP = 0.5 / (255 * 1.055 / 2.4)     # relative: c sRGB'(c) is at most 1.055 / 2.4 (at c = 1)


def _regions(n: int, seed: int = 5):
    """``n`` sample sets of x = w.u over a random cap cut by w's and N's horizons."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        alpha = rng.uniform(0.01, 1.5)
        z = rng.uniform(np.cos(alpha), 1.0, 20000)
        ph = rng.uniform(0.0, 2 * np.pi, 20000)
        e1 = np.cross(a, [0.3, 0.5, 0.8])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(a, e1)
        r = np.sqrt(1 - z * z)
        u = z[:, None] * a + r[:, None] * (np.cos(ph)[:, None] * e1 + np.sin(ph)[:, None] * e2)
        w, nrm = rng.normal(size=(2, 3))
        x = u @ (w / np.linalg.norm(w))
        x = x[(x > 0) & (u @ nrm > 0)]
        if len(x) >= 50:
            out.append(x)
    return out


@pytest.fixture(scope="module")
def gpu_bracket(gl_ctx):
    src = (data_dir("shaders") / "include" / "area.glsl").read_text(encoding="utf-8")
    body = "".join(glsl_function(src, f) for f in ("gauss2", "markov_krein", "markov_krein6", "bracket"))
    prog = program(gl_ctx, "#version 330\nuniform sampler2D u_m; uniform float u_s; out vec4 o;\n" + body +
                   "void main() { ivec2 p = ivec2(gl_FragCoord.xy);\n"
                   "  vec4 m = texelFetch(u_m, ivec2(p.x, 0), 0); vec2 more = texelFetch(u_m, ivec2(p.x, 1), 0).xy;\n"
                   "  o = vec4(bracket(m, more, u_s), 0.0); }\n")

    def run(moments: np.ndarray, s: float) -> np.ndarray:
        """(lower, estimate, upper) from tau_lo .. tau_(lo+5) in each row of ``moments``."""
        rows = np.zeros((2, len(moments), 4), np.float32)
        rows[0] = moments[:, :4]
        rows[1, :, :2] = moments[:, 4:6]
        return run_rows(gl_ctx, prog, rows, sampler="u_m", u_s=float(s))[0][:, :3]

    yield run
    prog.release()


def _log_convex_width(m: np.ndarray, s: float) -> np.ndarray:
    """The log-convex bracket's relative width alone (s > 1: the chord, the two secants)."""
    lam = s - np.floor(s)
    lg = np.log(m)
    up = (1 - lam) * lg[:, 1] + lam * lg[:, 2]
    low = np.maximum(lg[:, 1] + lam * (lg[:, 1] - lg[:, 0]), lg[:, 2] + (lam - 1) * (lg[:, 3] - lg[:, 2]))
    return np.exp(up - low) - 1


@pytest.mark.parametrize("s", [0.5, 1.5, 2.1, 2.5, 2.9, 3.5, 5.5, 7.5, 12.25, 20.5, 64.5, 150.5])
def test_the_bracket_holds_the_value(gpu_bracket, s):
    regions = _regions(300)
    lo = int(np.floor(s)) - 1 if s >= 1 else 0
    m = np.array([[np.mean(x ** (lo + j)) for j in range(6)] for x in regions])
    truth = np.array([np.mean(x ** s) for x in regions])
    seen = truth > 1e-4 * np.array([np.mean(x) for x in regions])   # a lobe that lights the region at all
    m, truth = m[seen], truth[seen]
    low, est, up = gpu_bracket(m, s).T
    slack = 2e-5 * truth                       # float32's rounding of the moments and the rules
    bad = ~((low <= truth + slack) & (truth <= up + slack))
    assert not bad.any(), (s, m[bad][:3], truth[bad][:3], low[bad][:3], up[bad][:3])
    assert ((low <= est) & (est <= up)).all()
    width = (up - low) / truth
    if 1 < s < 10:
        # Markov-Krein matters: the log-convex bracket alone is several times as wide
        assert np.median(_log_convex_width(m, s) / np.maximum(width, 1e-12)) > 2.5
    if s >= 2:
        assert width.max() <= HALF_STEP, (s, width.max())
