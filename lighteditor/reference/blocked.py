"""Many lights at once: the direct light of every point and spot light (and directional
light) that casts no shadow, evaluated as blocks of lights against blocks of pixels
instead of one full-image pass per light. Same model, same float64, function for function
what light_terms.py does (the near-light rule, the range window, the spot cone, N.L and
R.V switched on where the GLSL switches them); only the order of the sum changes:

- per pixel block, lights in blocks of ``LIGHTS`` (per type, in preset order), each
  block's per-light terms (``LIGHTS`` x ``PIXELS`` arrays, a megabyte or so: they stay in
  cache) summed into the pixels with one matrix product (radiance^T @ terms), and the
  blocks' sums added in a fixed order; the result differs from the per-light loop by
  float64 rounding only (tests/test_blocked_reference.py holds it to the old loop);
- pixel blocks run on a thread pool (numpy and BLAS release the GIL), one per CPU;
- exactly-zero work is skipped: disabled lights, and the whole of a block of spot lights
  none of whose cones reaches any pixel of the block (their terms would all be 0).

Lights that cast shadows go through light_terms.py one by one (each needs its shadow rays,
traced only where it reaches). ``discontinuities`` is plane.py's mask of the model's own
jumps, blocked the same way. A ``progress`` callback gets (blocks done, blocks in all)."""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..scene.lighting import NEAR_LIGHT_EPS, cone_cosines, contributes, unit
from ..scene.lights import DirectionalLight, PointLight, SpotLight

LIGHTS = 64           # lights per block: 64 x 512 float64 is 256 KiB an array (cache sized)
PIXELS = 512          # pixels per block
NO_RANGE = 1e300      # a light without a range: its window (d / 1e300)^4 underflows, exactly 1


class LightBlock:
    """Point or spot lights as arrays (positions, attenuation, radiance, cones)."""

    def __init__(self, lights) -> None:
        self.n = len(lights)
        self.pos = np.array([x.position for x in lights], dtype=np.float64).reshape(-1, 3)
        self.kc = np.array([x.attenuation.constant for x in lights], dtype=np.float64)[:, None]
        self.kl = np.array([x.attenuation.linear for x in lights], dtype=np.float64)[:, None]
        self.kq = np.array([x.attenuation.quadratic for x in lights], dtype=np.float64)[:, None]
        self.rng = np.array([NO_RANGE if x.range is None else x.range for x in lights], dtype=np.float64)[:, None]
        self.has_range = any(x.range is not None for x in lights)
        self.rad = np.array([x.intensity * np.asarray(x.color, dtype=np.float64) for x in lights]).reshape(-1, 3)
        self.spot = isinstance(lights[0], SpotLight) if lights else False
        if self.spot:
            self.axis = np.array([unit(x.direction) for x in lights])
            cc = [cone_cosines(x.inner_cone_deg, x.outer_cone_deg) for x in lights]
            self.ci = np.array([c[0] for c in cc])[:, None]
            self.co = np.array([c[1] for c in cc])[:, None]
            self.hard = np.array([c[2] for c in cc])[:, None]
            self.span = np.where(self.hard, 1.0, self.ci - self.co)
            self.smooth = np.array([x.cone_falloff == "smooth" for x in lights])[:, None]


def _blocks(lights, kind) -> list[LightBlock]:
    chosen = [x for x in lights if type(x) is kind and contributes(x)]
    return [LightBlock(chosen[i:i + LIGHTS]) for i in range(0, len(chosen), LIGHTS)]


def _terms(b: LightBlock, P, N, V, ndv, shininess):
    """(A, B): per light and pixel, att * spot * diffuse and att * spot * specular, with the
    near-light rule: L = N and att = 1 / Kc within NEAR_LIGHT_EPS of the light. The dot
    products of L with N and V come from matrix products (lp.N - P.N: float64 keeps
    their difference to 1e-14 of the coordinates' size), the distance from the differences."""
    dx = b.pos[:, 0:1] - P[None, :, 0]
    dy = b.pos[:, 1:2] - P[None, :, 1]
    dz = b.pos[:, 2:3] - P[None, :, 2]
    d2 = dx * dx
    d2 += dy * dy
    d2 += dz * dz
    d = np.sqrt(d2)
    near = d < NEAR_LIGHT_EPS
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.divide(1.0, d)
        ndl = b.pos @ N.T
        ndl -= np.einsum("ij,ij->i", P, N)[None, :]
        ndl *= inv
        ldv = b.pos @ V.T
        ldv -= np.einsum("ij,ij->i", P, V)[None, :]
        ldv *= inv
        att = b.kl * d
        att += b.kc
        att += b.kq * d2
        np.divide(1.0, att, out=att)
        if b.has_range:
            x = d / b.rng
            x *= x
            x *= x
            w = np.clip(1.0 - x, 0.0, 1.0, out=x)
            w *= w
            att *= w
        if b.spot:
            cos = b.axis @ P.T
            cos -= (b.pos * b.axis).sum(axis=1)[:, None]       # -(lp - P).axis
            cos *= inv
    if near.any():
        li, pi = np.nonzero(near)
        ndl[li, pi] = 1.0                                   # L = N
        ldv[li, pi] = ndv[pi]
        att[li, pi] = 1.0 / b.kc[li, 0]
        if b.spot:
            cos[li, pi] = -np.einsum("ij,ij->i", N[pi], b.axis[li])
    if b.spot:
        if b.hard.any():
            att *= np.where(b.hard, (cos >= b.co).astype(np.float64),
                            _edge(np.clip((cos - b.co) / b.span, 0.0, 1.0), b.smooth))
        else:
            cos -= b.co
            cos /= b.span
            att *= _edge(np.clip(cos, 0.0, 1.0, out=cos), b.smooth)
    return _direct(att, ndl, ldv, ndv, shininess)


def _edge(t, smooth):
    """The cone's edge from its clamped ramp t: t, or Blender's smoothstep t^2 (3 - 2t) where
    ``smooth`` (per light), as spot_factor."""
    if not smooth.any():
        return t
    return np.where(smooth, t * t * (3.0 - 2.0 * t), t)


def _direct(att, ndl, ldv, ndv, shininess):
    """att * max(N.L, 0) and att * (R.V)^s where N.L > 0 (0 elsewhere), R = reflect(-L, N)."""
    lit = ndl > 0.0
    rdv = ndl * (2.0 * ndv)[None, :]
    rdv -= ldv
    np.maximum(rdv, 0.0, out=rdv)
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        spec = np.power(rdv, shininess, out=rdv)
    spec *= lit
    spec *= att
    diff = np.maximum(ndl, 0.0, out=ndl)
    diff *= att
    return diff, spec


def _reaches(b: LightBlock, P) -> bool:
    """Whether any spot of the block may light any of the points (exact skip otherwise:
    every point outside every cone gets spot factor 0, near-light points excepted)."""
    if not b.spot:
        return True
    lo, hi = P.min(axis=0), P.max(axis=0)
    centre, radius = 0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo))
    v = centre[None, :] - b.pos
    dist = np.linalg.norm(v, axis=1)
    inside = dist <= radius + NEAR_LIGHT_EPS
    with np.errstate(divide="ignore", invalid="ignore"):
        cos_c = np.einsum("ij,ij->i", v, b.axis) / dist
        theta = np.arccos(np.clip(cos_c, -1.0, 1.0))
        half = np.arcsin(np.clip(radius / dist, 0.0, 1.0))
    outer = np.arccos(np.clip(b.co[:, 0], -1.0, 1.0))
    return bool(np.any(inside | (theta - half <= outer + 1e-9)))


def direct_sum(lights, P, N, V, kd, ks, shininess, progress=None, workers: int | None = None) -> np.ndarray:
    """(n, 3) linear radiance at n points (P, unit N, unit V toward the eye; kd, ks (3,) or
    (n, 3); shininess a number or (n,)) of every contributing point, spot and directional
    light in ``lights`` (the caller leaves out those that cast shadows, and ambient ones)."""
    n = len(P)
    out = np.zeros((n, 3))
    positional = _blocks(lights, PointLight) + _blocks(lights, SpotLight)
    dirs = [x for x in lights if isinstance(x, DirectionalLight) and contributes(x)]
    if n == 0 or not (positional or dirs):
        return out
    kd, ks = np.broadcast_to(np.asarray(kd, dtype=np.float64), (n, 3)), np.broadcast_to(np.asarray(ks, dtype=np.float64), (n, 3))
    s = np.asarray(shininess, dtype=np.float64)
    Ld = np.array([-unit(x.direction) for x in dirs]).reshape(-1, 3)
    rad_d = np.array([x.intensity * np.asarray(x.color, dtype=np.float64) for x in dirs]).reshape(-1, 3)
    starts = list(range(0, n, PIXELS))
    total = len(starts) * (len(positional) + (1 if dirs else 0))
    done = [0]
    lock = threading.Lock()

    def tick(k: int = 1) -> None:
        if progress is not None:
            with lock:
                done[0] += k
                progress(done[0], total)

    def run(a: int) -> None:
        sl = slice(a, min(a + PIXELS, n))
        p, nn, v = P[sl], N[sl], V[sl]
        ndv = np.einsum("ij,ij->i", nn, v)
        sh = s if s.ndim == 0 else s[sl][None, :]
        acc_d = np.zeros((sl.stop - a, 3))
        acc_s = np.zeros((sl.stop - a, 3))
        if dirs:
            A, B = _direct(np.ones((len(dirs), 1)), Ld @ nn.T, Ld @ v.T, ndv, sh)
            acc_d += (rad_d.T @ A).T
            acc_s += (rad_d.T @ B).T
            tick()
        for b in positional:
            if _reaches(b, p):
                A, B = _terms(b, p, nn, v, ndv, sh)
                acc_d += (b.rad.T @ A).T
                acc_s += (b.rad.T @ B).T
            tick()
        out[sl] = kd[sl] * acc_d + ks[sl] * acc_s

    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        list(pool.map(run, starts))
    return out


def discontinuities(lights, P, N, E, material, ks_max: float | None = None, progress=None) -> np.ndarray:
    """plane.py's ``_discontinuities`` over (n, 3) points, blocked: a hard spot edge, grazing
    light (|N.L| < 1e-5) where the specular term shows, and R.V = 0 when shininess < 1. The
    specular test runs only on the few pairs where N.L is that small (or for all, when
    shininess < 1, where R.V = 0 matters everywhere)."""
    n = len(P)
    out = np.zeros(n, dtype=bool)
    V = np.asarray(E, dtype=np.float64)[None, :] - P
    V /= np.maximum(np.linalg.norm(V, axis=-1), 1e-300)[:, None]
    ks = max(max(material.specular), ks_max or 0.0)
    s = material.shininess
    positional = _blocks(lights, PointLight) + _blocks(lights, SpotLight)
    dirs = [x for x in lights if isinstance(x, DirectionalLight) and contributes(x)]
    Ld = np.array([-unit(x.direction) for x in dirs]).reshape(-1, 3)
    strength_d = np.array([x.intensity * max(x.color) for x in dirs])[:, None]

    def check(hit, ndl, ldv_of, scale_of, strength, ndv):
        """Mark pixels where a pair (light, pixel) sits on a specular discontinuity."""
        pick = np.abs(ndl) < 1e-5 if s >= 1 else np.ones(ndl.shape, bool)
        if not pick.any():
            return
        li, pi = np.nonzero(pick)
        nd = ndl[li, pi]
        rdv = 2.0 * nd * ndv[pi] - ldv_of(li, pi)
        with np.errstate(under="ignore"):
            spec = np.power(np.maximum(rdv, 0.0), s)
        radiance = strength[li, 0] * ks * scale_of(li, pi)
        bad = (np.abs(nd) < 1e-5) & (radiance * spec > 1e-4)
        bad |= (nd > 0) & (np.abs(rdv) < 1e-4) & (radiance * 1e-4 ** s > 1e-4)
        hit[pi[bad]] = True

    def run(a: int) -> None:
        sl = slice(a, min(a + PIXELS, n))
        p, nn, v = P[sl], N[sl], V[sl]
        ndv = np.einsum("ij,ij->i", nn, v)
        hit = np.zeros(sl.stop - a, dtype=bool)
        if dirs:
            ndl = Ld @ nn.T
            check(hit, ndl, lambda li, pi: np.einsum("ij,ij->i", Ld[li], v[pi]), lambda li, pi: 1.0, strength_d, ndv)
        for b in positional:
            dx = b.pos[:, 0:1] - p[None, :, 0]
            dy = b.pos[:, 1:2] - p[None, :, 1]
            dz = b.pos[:, 2:3] - p[None, :, 2]
            d = np.sqrt(dx * dx + dy * dy + dz * dz)
            near = d < NEAR_LIGHT_EPS
            with np.errstate(divide="ignore", invalid="ignore"):
                inv = 1.0 / d
                ndl = np.where(near, 1.0, (dx * nn[None, :, 0] + dy * nn[None, :, 1] + dz * nn[None, :, 2]) * inv)
                cos = None
                if b.spot:
                    cos = np.where(near, -(nn @ b.axis.T).T,
                                   -(dx * b.axis[:, 0:1] + dy * b.axis[:, 1:2] + dz * b.axis[:, 2:3]) * inv)
                    hit |= np.any(b.hard & (np.abs(cos - b.co) < 1e-4), axis=0)

            def ldv_of(li, pi, dx=dx, dy=dy, dz=dz, inv=inv, near=near):
                return np.where(near[li, pi], ndv[pi],
                                (dx[li, pi] * v[pi, 0] + dy[li, pi] * v[pi, 1] + dz[li, pi] * v[pi, 2]) * inv[li, pi])

            def scale_of(li, pi, d=d, near=near, cos=cos, b=b):
                dd = d[li, pi]
                with np.errstate(divide="ignore"):
                    sc = 1.0 / (b.kc[li, 0] + b.kl[li, 0] * dd + b.kq[li, 0] * dd * dd)
                if b.has_range:
                    x = dd / b.rng[li, 0]
                    w = np.clip(1.0 - x * x * x * x, 0.0, 1.0)
                    sc = sc * (w * w)
                sc = np.where(near[li, pi], 1.0 / b.kc[li, 0], sc)
                if cos is not None:
                    sc = sc * np.clip((cos[li, pi] - b.co[li, 0]) / np.maximum(b.ci[li, 0] - b.co[li, 0], 1e-6) + 1.0,
                                      0.0, 1.0)
                return sc

            check(hit, ndl, ldv_of, scale_of, b.rad.max(axis=1, keepdims=True), ndv)
        out[sl] = hit

    starts = list(range(0, n, PIXELS))
    done = [0]
    lock = threading.Lock()

    def run_and_tick(a: int) -> None:
        run(a)
        if progress is not None:
            with lock:
                done[0] += 1
                progress(done[0], len(starts))

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        list(pool.map(run_and_tick, starts))
    return out
