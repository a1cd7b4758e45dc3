"""A small light, proven (shaders/include/area.glsl: ``flat_point_limit``, ``cap_point_limit``,
``chart_bracket``; docs/lighting-model.md, "A small light"). A rect, a disk or a sphere under a
tenth of its distance is drawn as its centre's term where a bound on the integrand's second
derivative certifies it within AREA_TOL; where a horizon cuts it or the lobe's tail crosses it,
its polygon goes through the small-region rule (the clipped polygon's area at its centroid in the
gnomonic chart, with its own second-order bound) instead of Lambert's and Arvo's sums, which
cancel in float32 for a light that small. On the GPU in float32, against the float64 reference
(its quadrature over the light's surface), at lights subtending 3e-4 to 3e-2 radians, facing P
and grazing its horizon: the certified points hold the reference inside their bound, every point
is within 1e-3 of what the light gives a surface facing it, the closed forms alone would not
be, and the rule before (the centre's term wherever the light subtended under 0.03 / (1 + s))
was off by far more."""

from __future__ import annotations

import numpy as np
import pytest

import tests.test_area_certified as certified
from lighteditor.reference.area_lights import area_light, extent
from lighteditor.scene.area_lights import DiskLight, RectLight, SphereLight, frame, radiance
from tests.gpu_rows import glsl_function, program

pytestmark = pytest.mark.once       # numerics alike on every Python: .ci/run's first only (conftest.py)

LIGHTS = {
    "rect": RectLight(position=(0.0, 1.0, 0.0), direction=(0.2, -1.0, 0.1), width=0.2, height=0.1),
    "disk": DiskLight(position=(0.0, 1.0, 0.0), direction=(0.2, -1.0, 0.1), radius=0.1),
    "sphere": SphereLight(position=(0.0, 1.0, 0.0), radius=0.1),
}
KD, KS = (0.6, 0.6, 0.6), (0.4, 0.4, 0.4)


@pytest.fixture(scope="module")
def terms(gl_ctx):
    """(tau_1, tau_s, err_1, err_s) and certified, per point; ``closed_only``: the small-region
    rule switched off (what Lambert's and Arvo's sums give on their own)."""
    progs = {}

    def run(light, P, N, V, s, kd=KD, ks=KS, closed_only=False):
        if closed_only not in progs:
            src = certified._area_source(False)
            if closed_only:
                assert src.count("const float CHART_MAX = 0.05;") == 1
                src = src.replace("const float CHART_MAX = 0.05;", "const float CHART_MAX = 0.0;")
            head = certified.HEAD + glsl_function(certified._include("light_terms.glsl"), "spot_factor")
            progs[closed_only] = program(gl_ctx, head + src + certified.MAIN)
        return certified.run_light(gl_ctx, progs[closed_only], light, P, N, V, kd, ks, s)

    yield run
    for prog in progs.values():
        prog.release()


def _points(light, beta: float, n: int, grazing: bool, seed: int):
    """``n`` points where ``light`` subtends 0.7 to 1.3 x ``beta`` (its ball's radius over the
    distance), in front of a rect's or disk's emitting side; normals facing it (within about 50
    degrees) or, with ``grazing``, within 1.5 x its angular radius of P's horizon; half the views
    mirror the light's direction (the specular's peak), half are random."""
    rng = np.random.default_rng(seed)
    c = np.asarray(light.position, dtype=np.float64)
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    if light.type != "sphere":
        dirs = np.where((dirs @ frame(light)[2])[:, None] < 0.0, -dirs, dirs)
    dist = extent(light) / (beta * rng.uniform(0.7, 1.3, n))
    P = c + dirs * dist[:, None]
    l = -dirs
    if grazing:
        t = np.cross(l, rng.normal(size=(n, 3)))
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        N = t + l * (rng.uniform(-1.5, 1.5, n) * extent(light) / dist)[:, None]
    else:
        N = l + rng.normal(size=(n, 3)) * 0.5
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    mirror = 2.0 * np.sum(N * l, axis=1, keepdims=True) * N - l + rng.normal(size=(n, 3)) * 0.02
    V = np.where((np.arange(n) % 2 == 0)[:, None], mirror, rng.normal(size=(n, 3)))
    V = np.where((np.sum(V * N, axis=1) < 0.0)[:, None], -V, V)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    return P, N, V


def _reference(light, P, N, V, s):
    """(tau_1, tau_s) per point, float64 (192 panels a side: converged far under 1e-5 of the
    facing value for lights this small)."""
    le = float(radiance(light)[0])
    return np.concatenate([area_light(light, P[i:i + 4], N[i:i + 4], V[i:i + 4], (1, 0, 0), (0, 1, 0), s, panels=192)[:, :2]
                           for i in range(0, len(P), 4)]) / le


def _facing(light, P) -> np.ndarray:
    """pi sin^2 of the light's ball's cone: about what it gives a surface facing it."""
    return np.pi * extent(light) ** 2 / np.sum((P - np.asarray(light.position)) ** 2, axis=1)


def _mix(t: np.ndarray) -> np.ndarray:
    return KD[0] * t[:, 0] + KS[0] * t[:, 1]


@pytest.mark.parametrize("s", [1.0, 7.5, 64.0, 300.0])
@pytest.mark.parametrize("kind", sorted(LIGHTS))
def test_a_small_light_is_certified_and_the_reference_inside_its_bound(terms, kind, s):
    """Facing P every point is certified; grazing, all but one in fifty (a disk's horizon cutting
    a sliver off it, where its 128-gons' bracket is too wide: it says so). Where certified the
    reference is inside the bound (but for float32's rounding: R.l's raised to the s, and the
    horizon's own place, which float32's inputs give within about 1e-7 radians), and everywhere
    within 1e-3 of the facing value."""
    light = LIGHTS[kind]
    for beta in (3e-4, 3e-3, 3e-2):
        for grazing in (False, True):
            P, N, V = _points(light, beta, 50, grazing, seed=int(s) + len(kind) + int(grazing))
            got, ok = terms(light, P, N, V, s)
            ref = _reference(light, P, N, V, s)
            what = (kind, s, beta, grazing)
            assert ok.mean() >= (0.98 if grazing else 1.0), (*what, int((~ok).sum()))
            # float32's rounding: R.l's (a few 6e-8) raised to the s; and the horizon itself, which
            # float32's N and P place only within about 1e-7 radians, worth 1e-7 / beta of the
            # facing value where it cuts the light (the specular is not small there)
            rounding = (1e-5 + 5e-7 * s) * ref + (1e-7 / beta if grazing else 0.0) * _facing(light, P)[:, None]
            over = np.abs(got[:, :2] - ref) - got[:, 2:] - rounding - certified._floor(light, P)[:, None]
            assert (over[ok] <= 0.0).all(), (*what, float(over[ok].max()))
            assert (np.abs(_mix(got) - _mix(ref)) <= 1e-3 * _facing(light, P)).all(), what


def test_most_facing_points_take_the_point_limit(terms):
    """A rect facing P, at 3e-3 radians: its bound (a polygon's closed form carries none at an
    integer shininess) says the centre's term was taken."""
    light = LIGHTS["rect"]
    P, N, V = _points(light, 3e-3, 200, False, seed=5)
    got, ok = terms(light, P, N, V, 8.0)
    assert ok.all()
    assert (got[:, 2] > 0.0).mean() > 0.9


@pytest.mark.parametrize("kind", sorted(LIGHTS))
def test_the_closed_forms_alone_cancel_for_a_small_light(terms, kind):
    """Without the small-region rule, a light at 3e-4 radians grazing P's horizon is off by more
    than 1e-3 of its facing value (the closed forms' float32 cancellation), with it not."""
    light = LIGHTS[kind]
    P, N, V = _points(light, 3e-4, 100, True, seed=7)
    ref = _mix(_reference(light, P, N, V, 7.5))
    closed, _ = terms(light, P, N, V, 7.5, closed_only=True)
    chart, _ = terms(light, P, N, V, 7.5)
    facing = _facing(light, P)
    assert (np.abs(_mix(closed) - ref) / facing).max() > 1e-3
    assert (np.abs(_mix(chart) - ref) / facing).max() < 1e-3


@pytest.mark.parametrize("kind", ["rect", "disk"])
def test_the_rule_before_was_off_where_the_horizon_cuts_the_light(kind):
    """The centre's term wherever the light subtended under 0.03 / (1 + s) (the rule before): at
    grazing points just inside that size it is off by far more than AREA_TOL of the value, by
    over a tenth of the facing value where the view mirrors the light (the horizon cuts the lobe
    off half the light; the centre's cosine does not see it)."""
    light = LIGHTS[kind]
    s = 7.5
    P, N, V = _points(light, 0.02 / (1.0 + s), 100, True, seed=9)
    ref = _reference(light, P, N, V, s)
    c = np.asarray(light.position) - P
    d = np.linalg.norm(c, axis=1)
    l = c / d[:, None]
    R = 2.0 * np.sum(N * V, axis=1, keepdims=True) * N - V
    nl = np.sum(N * l, axis=1)
    area = light.width * light.height if kind == "rect" else np.pi * light.radius ** 2
    w = area * -(c @ frame(light)[2]) / d ** 3
    old = w[:, None] * np.stack([np.maximum(nl, 0.0), np.where(nl > 0.0, np.maximum(np.sum(R * l, axis=1), 0.0) ** s, 0.0)], 1)
    tol = certified.AREA_TOL * _mix(ref) + certified._floor(light, P)
    assert (np.abs(_mix(old) - _mix(ref)) > tol).mean() > 0.3
    assert (np.abs(_mix(old) - _mix(ref)) / _facing(light, P)).max() > 0.05
