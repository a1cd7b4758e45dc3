"""Error-bounded light culling (numpy only).

The scene is split into pieces (floor patches, objects). For every piece and light we
bound the light's largest contribution over the piece from its geometry (nearest
distance, the cone, the facing of the surface, the specular peak <= 1), and the piece's
brightness from below (ambient and the smallest contribution of the lights kept). Per
piece, lights are dropped in order of their bound while the output-space error stays
within the budget:

    encode(min(1, B_kept + dropped)) - encode(min(1, B_kept)) <= budget / 255

per channel, where B_kept is the lower bound of what is still evaluated and ``dropped``
the sum of the upper bounds of what is not. ``encode`` is concave, so the true error
(with the true, larger, brightness) is smaller still. Dropping a light whose bound is 0
(behind the surface, outside the cone) is exact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..scene.area_lights import AREA_TYPES, drawn_with_size
from ..scene.lighting import cone_cosines, profiled, spot_ramp, unit
from ..scene.lights import Material
from .area_bounds import area_bounds, area_lower, ball_radius
from .packing import area_lights, light_key, light_range, live_lights
from .profile_bounds import profile_bounds

DEFAULT_BUDGET = 0.9   # steps of 8 bits: below 1, so after rounding every pixel stays within 1 step


@dataclass
class Pieces:
    """Axis-aligned boxes (world units) with an optional exact normal (flat pieces)."""

    lo: np.ndarray        # (P, 3)
    hi: np.ndarray        # (P, 3)
    normal: np.ndarray    # (P, 3); zero for pieces with many normals (objects)

    def __len__(self) -> int:
        return len(self.lo)

    @property
    def centre(self) -> np.ndarray:
        return 0.5 * (self.lo + self.hi)

    @property
    def radius(self) -> np.ndarray:
        return 0.5 * np.linalg.norm(self.hi - self.lo, axis=1)


def floor_grid(half: float, n: int, y: float = 0.0, centre: tuple[float, float] = (0.0, 0.0)) -> Pieces:
    """n x n patches of the square |x - cx|, |z - cz| <= half on the height y, normal +y,
    row-major in z then x (index = iz * n + ix). Patches are widened by a hair so that a
    fragment a float32 rounding outside its own patch is still inside the patch it is lit
    with."""
    cx, cz = centre
    edges_x = cx + np.linspace(-half, half, n + 1)
    edges_z = cz + np.linspace(-half, half, n + 1)
    eps = 1e-4 * (2 * half / n) + 1e-6 * (half + abs(cx) + abs(cz))
    eps_y = eps + 1e-6 * abs(y)
    iz, ix = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    ix, iz = ix.ravel(), iz.ravel()
    lo = np.stack([edges_x[ix] - eps, np.full(ix.shape, y - eps_y), edges_z[iz] - eps], axis=1)
    hi = np.stack([edges_x[ix + 1] + eps, np.full(ix.shape, y + eps_y), edges_z[iz + 1] + eps], axis=1)
    normal = np.tile([0.0, 1.0, 0.0], (len(lo), 1))
    return Pieces(lo, hi, normal)


def encode_output(c: np.ndarray, encoding: str, exposure: float = 1.0) -> np.ndarray:
    """The 8-bit output's encoding of radiance ``c`` (times ``exposure``, 2^exposure_ev)."""
    c = np.clip(c * exposure, 0.0, 1.0)
    if encoding != "srgb":
        return c
    return np.where(c < 0.0031308, c * 12.92, 1.055 * np.power(np.maximum(c, 0.0031308), 1 / 2.4) - 0.055)


def _positional_bounds(pos, pieces: Pieces):
    """Nearest and farthest distance from each light to each box, and the range of
    N.(p - P) over the box for flat pieces. Shapes (L, P)."""
    p = pos[:, None, :]
    nearest = np.clip(p, pieces.lo[None], pieces.hi[None])
    dmin = np.linalg.norm(p - nearest, axis=2)
    far = np.where(np.abs(p - pieces.lo[None]) > np.abs(p - pieces.hi[None]), pieces.lo[None], pieces.hi[None])
    dmax = np.linalg.norm(p - far, axis=2)
    n = pieces.normal[None]
    # N.(p - P) over the box: extremes at the corners (linear in P)
    base = np.sum(n * p, axis=2)
    lo_dot = np.sum(np.where(n > 0, n * pieces.hi[None], n * pieces.lo[None]), axis=2)
    hi_dot = np.sum(np.where(n > 0, n * pieces.lo[None], n * pieces.hi[None]), axis=2)
    h_min, h_max = base - lo_dot, base - hi_dot
    return dmin, dmax, h_min, h_max


def _facing(dmin, dmax, h_min, h_max, flat):
    """Upper and lower bounds of max(N.L, 0) over the box."""
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.where(dmin > 1e-12, np.clip(h_max / dmin, 0.0, 1.0), 1.0)
        low = np.where((h_min > 0) & (dmax > 0), np.clip(h_min / dmax, 0.0, 1.0), 0.0)
    up = np.where(flat, np.where(h_max <= 0, 0.0, up), 1.0)
    low = np.where(flat, low, 0.0)
    return up, low


def _cones(group) -> np.ndarray:
    """(n, 4): each spot's (cos_inner, cos_outer, hard, smooth)."""
    return np.array([(*cone_cosines(x.inner_cone_deg, x.outer_cone_deg), x.cone_falloff == "smooth")
                     for x in group], dtype=float)


def _spot_bounds(pos, dirs, cones, pieces: Pieces):
    """Upper and lower bounds of the spot factor over each piece's bounding sphere: of the
    linear ramp over the piece's range of cos(theta), then through the smoothstep for a smooth
    cone (increasing on [0, 1], so the ramp's bounds are its bounds)."""
    c = pieces.centre[None]
    r = pieces.radius[None]
    v = c - pos[:, None, :]
    dist = np.linalg.norm(v, axis=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        cos_c = np.sum(v * dirs[:, None, :], axis=2) / dist
        half = np.arcsin(np.clip(r / dist, 0.0, 1.0))
    theta = np.arccos(np.clip(np.nan_to_num(cos_c, nan=1.0), -1.0, 1.0))
    inside = dist <= r * (1 + 1e-9)
    tmin = np.where(inside, 0.0, np.maximum(theta - half, 0.0))
    ci, co, hard = cones[:, 0:1], cones[:, 1:2], cones[:, 2:3] > 0.5
    cmax = np.cos(tmin)
    # the angle to the axis is quasiconvex where it is below 90 degrees, so over a box its
    # largest value is at a corner: a far tighter lower bound than the bounding sphere's
    lo, hi = pieces.lo[None], pieces.hi[None]
    cmin = np.full(dist.shape, np.inf)
    for m in range(8):
        corner = np.where(np.array([m & 1, m & 2, m & 4], bool), hi, lo)
        w = corner - pos[:, None, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            cos_w = np.sum(w * dirs[:, None, :], axis=2) / np.linalg.norm(w, axis=2)
        cmin = np.minimum(cmin, np.nan_to_num(cos_w, nan=-1.0))
    cmin = np.where(inside | (cmin <= 0.0), -1.0, cmin)
    # a margin of 1e-6 in cos(theta) for float32 on the GPU at the cone's edges
    with np.errstate(divide="ignore", invalid="ignore"):
        soft_up = np.clip((cmax + 1e-6 - co) / (ci - co), 0.0, 1.0)
        soft_low = np.clip((cmin - 1e-6 - co) / (ci - co), 0.0, 1.0)
    smooth = cones[:, 3:4] > 0.5
    soft_up = np.where(smooth, spot_ramp(soft_up, True), soft_up)
    soft_low = np.where(smooth, spot_ramp(soft_low, True), soft_low)
    up = np.where(hard, (cmax >= co - 1e-6).astype(float), soft_up)
    low = np.where(hard, (cmin > co + 1e-6).astype(float), soft_low)
    return up, low


@dataclass
class LightLists:
    """Per piece, which packed point, spot and area lights (the lights with a size, in their
    records' order) are still evaluated: ``keep_point`` (P, n_point), ``keep_spot`` (P, n_spot)
    and ``keep_area`` (P, n_area) boolean masks."""

    keep_point: np.ndarray
    keep_spot: np.ndarray
    kept_low: np.ndarray | None = None   # (P,) lower bound of what each piece still evaluates
    keep_area: np.ndarray | None = None  # None: no lights with a size

    def __post_init__(self) -> None:
        if self.keep_area is None:
            self.keep_area = np.zeros((len(self.keep_point), 0), bool)

    @property
    def total(self) -> int:
        return self.keep_point.shape[1] + self.keep_spot.shape[1] + self.keep_area.shape[1]

    def counts(self) -> np.ndarray:
        return self.keep_point.sum(axis=1) + self.keep_spot.sum(axis=1) + self.keep_area.sum(axis=1)

    def csr(self, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(offsets, counts, indices): piece p evaluates indices[offsets[p]:offsets[p]+counts[p]]."""
        keep = {"point": self.keep_point, "spot": self.keep_spot, "area": self.keep_area}[kind]
        counts = keep.sum(axis=1).astype(np.int32)
        offsets = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int32)
        indices = np.nonzero(keep)[1].astype(np.int32)     # row-major: grouped by piece
        return offsets, counts, indices


def _cone_of(target_dir: np.ndarray, dist: np.ndarray, radius: np.ndarray):
    """Unit axis and half-angle of the directions from a box's bounding sphere to a point."""
    with np.errstate(divide="ignore", invalid="ignore"):
        axis = target_dir / dist[..., None]
        half = np.where(dist > radius, np.arcsin(np.clip(radius / dist, 0.0, 1.0)), math.pi)
    return np.nan_to_num(axis), half


def _spec_bound(pos, pieces: Pieces, eye: np.ndarray | None, shininess: float, flat, grow=0.0) -> np.ndarray:
    """Upper bound of pow(max(R.V, 0), s) over each flat piece: R, the mirror of L about
    N, lies in a cone around the mirrored axis; V in a cone around the axis to the eye.
    ``grow`` (L,): the radius of a ball about each light that holds it (a light with a size:
    L is any direction to its ball)."""
    if eye is None:
        return np.ones((len(pos), len(pieces)))
    c, r, n = pieces.centre, pieces.radius, pieces.normal
    lv = pos[:, None, :] - c[None]
    l_axis, l_half = _cone_of(lv, np.linalg.norm(lv, axis=2), r[None] + np.reshape(grow, (-1, 1)))
    r_axis = 2.0 * np.sum(l_axis * n[None], axis=2)[..., None] * n[None] - l_axis
    ev = eye[None, :] - c
    v_axis, v_half = _cone_of(ev, np.linalg.norm(ev, axis=1), r)
    cos_rv = np.clip(np.sum(r_axis * v_axis[None], axis=2), -1.0, 1.0)
    gap = np.maximum(np.arccos(cos_rv) - l_half - v_half[None], 0.0)
    bound = np.where(gap < math.pi / 2, np.power(np.cos(np.minimum(gap, math.pi / 2)), shininess), 0.0)
    return np.where(flat, np.clip(bound * (1 + 1e-6) + 1e-9, 0.0, 1.0), 1.0)


def visible_pieces(pieces: Pieces, view_proj_world: np.ndarray) -> np.ndarray:
    """Pieces not wholly outside one clip plane of ``view_proj_world`` (row-vector layout,
    world to clip). Conservative: a piece that may be seen is kept."""
    lo, hi = pieces.lo, pieces.hi
    corners = np.stack([np.stack([np.where(m & 1, hi[:, 0], lo[:, 0]), np.where(m & 2, hi[:, 1], lo[:, 1]),
                                  np.where(m & 4, hi[:, 2], lo[:, 2]), np.ones(len(lo))], axis=1)
                        for m in range(8)], axis=1)                     # (P, 8, 4)
    clip = corners @ view_proj_world
    x, y, z, w = clip[..., 0], clip[..., 1], clip[..., 2], clip[..., 3]
    outside = ((x > w).all(1) | (x < -w).all(1) | (y > w).all(1) | (y < -w).all(1)
               | (z > w).all(1) | (z < -w).all(1))
    return ~outside


def _window(d: np.ndarray, rng: np.ndarray) -> np.ndarray:
    """glTF's range window clamp(1 - (d/range)^4, 0, 1)^2 (decreasing in d), as the shader's."""
    x = d / rng
    w = np.clip(1.0 - x * x * x * x, 0.0, 1.0)
    return w * w


def _kd(material: Material, kd_range) -> tuple[np.ndarray, np.ndarray]:
    """(smallest, largest) kd per channel: ``kd_range`` where the surfaces' kd varies (a
    model's own colours), else the material's diffuse for both."""
    if kd_range is None:
        kd = np.asarray(material.diffuse, dtype=np.float64)
        return kd, kd
    return np.asarray(kd_range[0], dtype=np.float64), np.asarray(kd_range[1], dtype=np.float64)


def _bounds(kind: str, group, pieces: Pieces, material: Material, eye, flat, shadows: bool = False,
            kd_range=None, ks_hi=None):
    """Scalar upper and lower bounds (L, P) of each light's contribution over each piece:
    upper = the largest channel, lower = the smallest channel (both conservative). A light
    that casts shadows (with ``shadows``) may be blocked anywhere: its lower bound is 0.
    ``kd_range``: (smallest, largest) kd per channel where kd varies over the surfaces
    (upper bounds take the largest, lower bounds the smallest). ``ks_hi``: the largest ks
    per channel where it varies (a model's own specular; a model's piece is not flat, so its
    specular bound does not use the exponent)."""
    kd_lo, kd = _kd(material, kd_range)
    ks = np.asarray(material.specular if ks_hi is None else ks_hi, dtype=np.float64)
    pos = np.array([x.position for x in group], dtype=np.float64)
    rad = np.array([np.multiply(x.color, x.intensity) for x in group], dtype=np.float64)
    att = np.array([(x.attenuation.constant, x.attenuation.linear, x.attenuation.quadratic)
                    for x in group], dtype=np.float64)
    dmin, dmax, h_min, h_max = _positional_bounds(pos, pieces)
    f_up, f_low = _facing(dmin, dmax, h_min, h_max, flat)
    a_up = 1.0 / (att[:, 0:1] + att[:, 1:2] * dmin + att[:, 2:3] * dmin * dmin)
    a_low = 1.0 / (att[:, 0:1] + att[:, 1:2] * dmax + att[:, 2:3] * dmax * dmax)
    # the light's range window falls with d: largest at dmin, smallest at dmax
    rng = np.array([[light_range(x)] for x in group], dtype=np.float64)
    a_up = a_up * _window(dmin, rng)
    a_low = a_low * _window(dmax, rng)
    s_up = s_low = 1.0
    if kind == "spot":
        dirs = np.array([unit(x.direction) for x in group])
        s_up, s_low = _spot_bounds(pos, dirs, _cones(group), pieces)
        if any(profiled(x) for x in group):                  # an IES profile's own bounds (gpu/profile_bounds.py)
            p_up, p_low = profile_bounds(group, pieces)
            s_up, s_low = s_up * p_up, s_low * p_low
    # specular is only there where N.L > 0
    spec = np.where(f_up > 0, _spec_bound(pos, pieces, eye, material.shininess, flat), 0.0)
    d_peak, s_peak = rad * kd, rad * ks                             # (L, 3)
    up = np.max(d_peak[:, None, :] * f_up[..., None] + s_peak[:, None, :] * spec[..., None], axis=2)
    up = up * a_up * s_up
    low = (rad * kd_lo).min(axis=1)[:, None] * f_low * a_low * s_low
    if shadows:
        cast = np.array([x.cast_shadows for x in group], dtype=bool)
        low = np.where(cast[:, None], 0.0, low)
    return up, low


def _area_up(group, pieces: Pieces, shininess: float, flat, kd_hi, ks_hi, eye=None) -> np.ndarray:
    """(L, P) upper bounds of lights with a size (gpu/area_bounds.py), a spot with a radius's
    times its cone's over the piece grown by its radius (the directions from its sphere's
    points to the piece)."""
    peak = None
    if eye is not None:               # the lobe toward the eye, as a point's with the cone grown by the ball
        pos = np.array([x.position for x in group], dtype=np.float64).reshape(-1, 3)
        peak = _spec_bound(pos, pieces, eye, shininess, np.asarray(flat, bool).reshape(1, -1),
                           np.array([ball_radius(x) for x in group]))
    up = area_bounds(group, pieces, shininess, flat, kd_hi, ks_hi, peak)
    for i, x in enumerate(group):
        if x.type == "spot":
            grown = Pieces(pieces.lo - x.radius, pieces.hi + x.radius, pieces.normal)
            pos = np.asarray(x.position, dtype=np.float64)[None]
            up[i] = up[i] * _spot_bounds(pos, unit(x.direction)[None], _cones([x]), grown)[0][0]
    return up


def sized_bounds(group, pieces: Pieces, material: Material, eye, flat, kd_range=None, ks_hi=None):
    """(upper, lower) bounds (L, P) of lights with a size over pieces, as ``_bounds`` gives them
    for point and spot lights (gpu/area_bounds.py; they cast no shadows yet)."""
    kd_lo, kd_hi = _kd(material, kd_range)
    up = _area_up(group, pieces, material.shininess, flat, kd_hi, material.specular if ks_hi is None else ks_hi,
                  None if eye is None else np.asarray(eye, dtype=np.float64))
    return up, area_lower(group, pieces, flat, kd_lo)


class Culler:
    """Computes light lists, keeping each light's bounds until that light, the material,
    the camera or the pieces change, so an edit of one light bounds one light again."""

    def __init__(self) -> None:
        self._context = None
        self._rows: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}

    def cull(self, lights, material: Material, encoding: str, pieces: Pieces,
             budget: float = DEFAULT_BUDGET, eye=None, visible: np.ndarray | None = None,
             shadows: bool = False, kd_range=None, ks_hi=None, exposure: float = 1.0) -> LightLists:
        """Light lists per piece that keep the output within ``budget`` steps of 8 bits
        (of radiance times ``exposure``, 2^exposure_ev, encoded).
        ``kd_range``: (smallest, largest) kd per channel when the surfaces' kd varies (a
        model's own colours; None: ``material.diffuse`` everywhere).
        With ``shadows``, lights that cast shadows count 0 towards the lower bound.
        With ``eye`` (world position of the camera) the specular peak is bounded by the
        view too; without it, by 1. Pieces outside ``visible`` get empty lists (never drawn)."""
        P = len(pieces)
        if visible is None:
            visible = np.ones(P, bool)
        eye = None if eye is None else np.asarray(eye, dtype=np.float64)
        kd_lo, kd_hi = _kd(material, kd_range)
        context = (id(pieces), visible.tobytes(), tuple(material.diffuse), tuple(material.specular),
                   material.shininess, None if eye is None else tuple(eye), kd_lo.tobytes(), kd_hi.tobytes(),
                   None if ks_hi is None else np.asarray(ks_hi, dtype=np.float64).tobytes())
        if context != self._context:
            self._context, self._rows = context, {}
        sub = Pieces(pieces.lo[visible], pieces.hi[visible], pieces.normal[visible])
        ambient, dirs, points, spots = live_lights(lights)
        kd = kd_lo                                             # lower bounds: the smallest kd
        flat = np.any(sub.normal != 0, axis=1)[None]          # (1, V)
        low_total = np.tile(ambient * kd, (len(sub), 1))        # (V, 3)
        for d in dirs:
            if shadows and d.cast_shadows:
                continue                 # may be blocked: nothing is sure to arrive
            ndl = np.maximum(sub.normal @ -unit(d.direction), 0.0)
            rad = d.intensity * np.asarray(d.color, dtype=np.float64)
            low_total += np.where(flat[0][:, None], ndl[:, None] * rad * kd, 0.0)
        ups, lows = [], []
        sized = area_lights(lights)
        for kind, group in (("point", points), ("spot", spots), ("area", sized)):
            keys = [(light_key(x), shadows and getattr(x, "cast_shadows", False)) for x in group]
            missing = [i for i, k in enumerate(keys) if k not in self._rows]
            if missing:
                todo = [group[i] for i in missing]
                if kind == "area":
                    up, low = sized_bounds(todo, sub, material, eye, flat, kd_range, ks_hi)
                else:
                    up, low = _bounds(kind, todo, sub, material, eye, flat, shadows, kd_range, ks_hi)
                for j, i in enumerate(missing):
                    self._rows[keys[i]] = (up[j].astype(np.float32), low[j].astype(np.float32))
            ups += [self._rows[k][0] for k in keys]
            lows += [self._rows[k][1] for k in keys]
        n_point, n_spot = len(points), len(spots)
        out_point = np.zeros((P, n_point), bool)
        out_spot = np.zeros((P, n_spot), bool)
        out_area = np.zeros((P, len(sized)), bool)
        kept_low_all = np.zeros(P)
        if not ups or not len(sub):
            kept_low_all[visible] = low_total.min(axis=1) if len(sub) else 0.0
            return LightLists(out_point, out_spot, kept_low_all, out_area)
        up = np.stack(ups, axis=1)                                  # (V, L) float32
        low = np.stack(lows, axis=1)
        low_all = low_total.min(axis=1) + low.sum(axis=1)           # (V,)
        order = np.argsort(up, axis=1, kind="stable")               # smallest bound first
        dropped = np.cumsum(np.take_along_axis(up, order, axis=1), axis=1)   # dropping the first k+1
        kept_low = np.maximum(low_all[:, None] - np.cumsum(np.take_along_axis(low, order, axis=1), axis=1), 0.0)
        err = (encode_output(kept_low + dropped, encoding, exposure) - encode_output(kept_low, encoding, exposure)) * 255.0
        ok = err <= budget
        n_drop = np.where(ok.all(axis=1), up.shape[1], np.argmin(ok, axis=1))   # first failing prefix
        rank = np.empty_like(order)
        np.put_along_axis(rank, order, np.broadcast_to(np.arange(order.shape[1]), order.shape), axis=1)
        keep = rank >= n_drop[:, None]                              # (V, L), lights in pack order
        out_point[visible] = keep[:, :n_point]
        out_spot[visible] = keep[:, n_point:n_point + n_spot]
        out_area[visible] = keep[:, n_point + n_spot:]
        final = np.where(n_drop > 0, kept_low[np.arange(len(n_drop)), np.maximum(n_drop - 1, 0)], low_all)
        kept_low_all[visible] = final
        return LightLists(out_point, out_spot, kept_low_all, out_area)


def cull(lights, material: Material, encoding: str, pieces: Pieces,
         budget: float = DEFAULT_BUDGET, eye=None, visible: np.ndarray | None = None,
         shadows: bool = False, kd_range=None) -> LightLists:
    """One-off :meth:`Culler.cull` (no bounds kept between calls)."""
    return Culler().cull(lights, material, encoding, pieces, budget, eye, visible, shadows, kd_range)


WINDOW_FRACTION = 0.012   # the windowed falloff reaches 0 where att falls to 1.2 % (Ogre's ranges)
MIN_LIGHTS_TO_CULL = 8    # below this many point and spot lights, lists cost more than they save
AREA_WEIGHT = 4           # a light with a size, in point lights (it costs 10 to 57 of them: docs/benchmarks.md)


def window_ranges(group) -> np.ndarray:
    """Range (world units) of each light's windowed falloff, the inexact fast end: where
    the seed's attenuation falls to 1.2 % of its value at the light, about the nominal
    distance of the Ogre row."""
    from ..scene.attenuation import reach

    out = []
    for x in group:
        a = x.attenuation
        r = reach(a.constant, a.linear, a.quadratic, 1.0 / a.constant, WINDOW_FRACTION / a.constant)
        r = min(r, 1e9) if r > 0 else 1e-6
        out.append(min(r, light_range(x)))        # a light's own range windows it already
    return np.asarray(out, dtype=np.float32)


def cull_windowed(lights, pieces: Pieces) -> LightLists:
    """Lists for the windowed falloff: a light is kept where it reaches the piece (within
    its range, in its cone, in front of the surface); elsewhere it is exactly 0."""
    _, _, points, spots = live_lights(lights)
    flat = np.any(pieces.normal != 0, axis=1)[None]
    keeps = []
    for kind, group in (("point", points), ("spot", spots)):
        if not group:
            keeps.append(np.zeros((len(pieces), 0), bool))
            continue
        pos = np.array([x.position for x in group], dtype=np.float64)
        dmin, dmax, h_min, h_max = _positional_bounds(pos, pieces)
        f_up, _ = _facing(dmin, dmax, h_min, h_max, flat)
        keep = (dmin <= window_ranges(group)[:, None]) & (f_up > 0)
        if kind == "spot":
            dirs = np.array([unit(x.direction) for x in group])
            keep &= _spot_bounds(pos, dirs, _cones(group), pieces)[0] > 0
        keeps.append(keep.T)
    sized = area_lights(lights)                   # no window: kept wherever they reach at all
    area = (_area_up(sized, pieces, 1.0, flat, (1.0,) * 3, (1.0,) * 3) > 0 if sized
            else np.zeros((0, len(pieces)), bool))
    return LightLists(keeps[0], keeps[1], None, area.T)


def worth_lists(n_point_spot: int, n_area: int) -> bool:
    """Whether per-piece lists pay for this many point and spot lights and lights with a size
    (each of those counting ``AREA_WEIGHT``)."""
    return n_point_spot + AREA_WEIGHT * n_area >= MIN_LIGHTS_TO_CULL


def many_lights(lights) -> bool:
    """Enough enabled point and spot lights and lights with a size (``worth_lists``) for
    per-piece lists and relighting to pay: with fewer, a whole frame costs about what one
    light over the whole image does."""
    n = a = 0
    for x in lights:
        if x.enabled and x.type in ("point", "spot", *AREA_TYPES):
            if drawn_with_size(x):
                a += 1
            else:
                n += 1
            if worth_lists(n, a):
                return True
    return False
