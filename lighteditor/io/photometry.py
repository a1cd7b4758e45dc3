"""Photometry between our lights and glTF's KHR_lights_punctual, written once.

Our lights are the seed's: a unitless intensity I shown as ``kd * I * att(d) * spot``
with ``att(d) = 1 / (Kc + Kl d + Kq d^2)``. A glTF (PBR) viewer shows a Lambert surface
as ``kd / pi * E``, E the irradiance ``I_gltf * window(d) / d^2 * spot^2`` (candela for
point and spot lights, lux for directional ones). So, both ways:

* **intensity**: ``ours = gltf / pi`` (:func:`from_gltf_intensity`, :func:`to_gltf_intensity`);
* **falloff**: a glTF light is inverse square, ours with ``Kl = 0, Kq = 1`` and the small
  ``Kc = IMPORT_KC`` (1e-4, the clamp ``max(d^2, 1e-4)`` Filament and others use near a
  light, so nothing is infinite at d = 0); a glTF ``range`` is kept as our ``range``;
* **cone**: half-angles in radians there, full angles in degrees here; glTF squares its
  smooth edge (:func:`khr_spot`), ours is linear (:func:`our_spot`): the one thing we cannot
  say exactly.

Export writes, for a light that is already inverse square (``Kl = 0``), the exact
``I_gltf = pi * I / Kq`` and its own range; for any other light a fit (:func:`fit_light`):
the glTF intensity and range that minimise the squared error, in 8-bit steps of the sRGB
picture, between our falloff and the KHR spec's recommended one over the distances where
the light shows (evenly spaced, out to 1.25 times its reach) and four surface responses. :class:`Fit` says how far off the result
is. Numpy only.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from ..scene.attenuation import one_step_linear, reach
from ..scene.lighting import blend_of_cone, spot_ramp

IMPORT_KC = 1e-4          # Kc of an imported inverse-square light (world units squared)
GLTF_PER_OURS = math.pi   # glTF intensity (cd, lux) per unit of ours
STEP = 1.0 / 255.0        # one 8-bit step of the encoded picture


def to_gltf_intensity(ours: float) -> float:
    """glTF intensity (cd or lux) that a PBR viewer shows as bright as our ``ours``."""
    return ours * GLTF_PER_OURS


def from_gltf_intensity(gltf: float) -> float:
    """Our intensity for a glTF intensity (cd or lux): ``gltf / pi``."""
    return gltf / GLTF_PER_OURS


# ---- the two models, side by side (numpy, d in world units) ----------------------------------
def our_falloff(d, kc: float, kl: float, kq: float, range_: float | None = None):
    """Our attenuation, windowed by ``clamp(1 - (d/range)^4, 0, 1)^2`` where there is a range."""
    d = np.asarray(d, dtype=np.float64)
    a = 1.0 / (kc + kl * d + kq * d * d)
    if range_ is not None:
        x = d / range_
        a = a * np.clip(1.0 - x ** 4, 0.0, 1.0) ** 2
    return a


def khr_falloff(d, range_: float | None = None, d2_min: float = IMPORT_KC):
    """The KHR spec's recommended falloff: ``max(min(1 - (d/range)^4, 1), 0) / d^2`` (no
    square on the window; three.js and Filament square it, as we do), 1/d^2 without a range;
    d^2 clamped at ``d2_min`` as viewers do near the light."""
    d = np.asarray(d, dtype=np.float64)
    a = 1.0 / np.maximum(d * d, d2_min)
    if range_ is not None:
        a = a * np.clip(1.0 - (d / range_) ** 4, 0.0, 1.0)
    return a


def our_spot(cos_theta, inner_deg: float, outer_deg: float, falloff: str = "linear"):
    """Our cone: linear in cos between cos(outer/2) and cos(inner/2) (full angles in degrees),
    or through Blender's smoothstep for a ``smooth`` falloff."""
    ci, co = math.cos(math.radians(inner_deg) / 2), math.cos(math.radians(outer_deg) / 2)
    c = np.asarray(cos_theta, dtype=np.float64)
    if ci - co < 1e-6:
        return (c >= co).astype(np.float64)
    return spot_ramp((c - co) / (ci - co), falloff == "smooth")


def khr_spot(cos_theta, inner_rad: float, outer_rad: float):
    """The KHR spec's reference cone (half-angles in radians): the linear ramp, squared."""
    scale = 1.0 / max(0.001, math.cos(inner_rad) - math.cos(outer_rad))
    offset = -math.cos(outer_rad) * scale
    t = np.clip(np.asarray(cos_theta, dtype=np.float64) * scale + offset, 0.0, 1.0)
    return t * t


def srgb8(linear):
    """Clamp, encode as sRGB, in units of 8-bit steps (float, not rounded)."""
    c = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    e = np.where(c < 0.0031308, c * 12.92, 1.055 * np.power(np.maximum(c, 0.0031308), 1 / 2.4) - 0.055)
    return e * 255.0


# ---- the fit ---------------------------------------------------------------------------------
@dataclass
class Fit:
    """glTF intensity and range for one of our lights, and how far a KHR viewer's picture is
    from ours: the root-mean-square difference in 8-bit steps (sRGB) for the light's
    brightest channel over evenly spaced distances from 0 to 1.25 times the light's reach
    (what the fit minimises), and the largest also over log-spaced ones down to 1/10^4 of it, for surfaces whose kd * cos(incidence) is 1, 0.5, 0.25 and 0.1."""

    intensity: float            # glTF: candela (point, spot) or lux (directional)
    range: float | None         # glTF range (world units), None: infinite
    max_steps: float
    rms_steps: float
    exact: bool                 # inverse square already: no fit was needed
    method: str                 # "exact", "inverse square", "fit"

    def describe(self) -> str:
        rng = "no range" if self.range is None else f"range {self.range:.4g}"
        return (f"{self.method}: intensity {self.intensity:.4g}, {rng}; a KHR viewer differs by up to "
                f"{self.max_steps:.1f} steps (rms {self.rms_steps:.2f}) of 8 bits")


def light_reach(kc, kl, kq, peak: float, range_: float | None = None) -> float:
    """Distance where ``peak * att`` falls below one 8-bit step of sRGB (inf: never)."""
    r = reach(kc, kl, kq, peak, one_step_linear("srgb"))
    return min(r, range_) if range_ is not None else r


RESPONSES = (1.0, 0.5, 0.25, 0.1)    # kd * cos(angle of incidence) the fit is measured at


def _distances(reach_: float) -> np.ndarray:
    """Evenly spaced distances (the light's reach counts as its near field does) out to 1.25 reach."""
    far = 1.25 * reach_ if math.isfinite(reach_) and reach_ > 0 else 1e4
    return np.linspace(0.0, far, 161)[1:]


@functools.lru_cache(maxsize=4096)
def _fit_cached(kc: float, kl: float, kq: float, peak: float, range_: float | None) -> Fit:
    return _fit_falloff(kc, kl, kq, peak, range_)


def fit_falloff(kc: float, kl: float, kq: float, peak: float, range_: float | None = None) -> Fit:
    """glTF (intensity, range) for our falloff of brightest radiance ``peak`` (intensity times
    the largest colour channel), in units of ``peak``: see :func:`fit_light`. Cached."""
    f = _fit_cached(float(kc), float(kl), float(kq), float(peak), None if range_ is None else float(range_))
    return dataclasses.replace(f)


def _fit_falloff(kc: float, kl: float, kq: float, peak: float, range_: float | None = None) -> Fit:
    r = light_reach(kc, kl, kq, peak, range_)
    k = np.asarray(RESPONSES)

    def grid(d):
        ours = srgb8(peak * np.outer(k, our_falloff(d, kc, kl, kq, range_)).reshape(-1))
        return ours, np.tile(d, len(k)), np.repeat(k, len(d))

    ours, dd, kk = grid(_distances(r))
    far = 1.25 * r if math.isfinite(r) and r > 0 else 1e4
    # the reported error also looks closely at the near field (log-spaced from far / 10^4)
    r_ours, r_dd, r_kk = grid(np.concatenate([_distances(r), np.geomspace(far * 1e-4, far, 200)]))

    def err(s, R, report=False):
        o, d_, k_ = (r_ours, r_dd, r_kk) if report else (ours, dd, kk)
        theirs = srgb8(s[..., None] * k_ * khr_falloff(d_, None if R is None else R[..., None]))
        return theirs - o

    if kl == 0.0 and (kc <= IMPORT_KC * (1 + 1e-9) * kq or kc == 0.0):
        s = peak / kq                      # 1 / (Kq d^2): exact, and the range is ours
        R0 = None if range_ is None else np.array(range_)
        e, e_all = err(np.array(s), R0), err(np.array(s), R0, report=True)
        method = "exact" if kc == IMPORT_KC * kq or kc == 0.0 else "inverse square"
        return Fit(s, range_, float(np.abs(e_all).max()), float(np.sqrt(np.mean(e * e))), True, method)
    # a grid in log intensity and log range (plus "no range"), refined three times around the best
    far = peak / kq if kq > 0 else peak / max(kl, 1e-12)
    base_r = r if math.isfinite(r) and r > 0 else 1e3
    best = None
    s_lo, s_hi, r_lo, r_hi = far * 1e-3, far * 10, base_r * 0.2, base_r * 20
    for _ in range(4):
        ss = np.geomspace(s_lo, s_hi, 32)
        rr = np.geomspace(r_lo, r_hi, 32)
        S, R = np.meshgrid(ss, rr, indexing="ij")
        e = err(S.reshape(-1), R.reshape(-1))
        cost = np.mean(e * e, axis=1)
        k = int(np.argmin(cost))
        cand = (float(cost[k]), float(S.reshape(-1)[k]), float(R.reshape(-1)[k]))
        e_inf = err(ss, None)
        c_inf = np.mean(e_inf * e_inf, axis=1)
        j = int(np.argmin(c_inf))
        if c_inf[j] < cand[0]:
            cand = (float(c_inf[j]), float(ss[j]), None)
        if best is None or cand[0] < best[0]:
            best = cand
        _, s0, r0 = best
        ks = (s_hi / s_lo) ** (2.0 / 31)
        s_lo, s_hi = s0 / ks, s0 * ks
        if r0 is not None:
            kr = (r_hi / r_lo) ** (2.0 / 31)
            r_lo, r_hi = r0 / kr, r0 * kr
    _, s, R = best
    R1 = None if R is None else np.array([R])
    e, e_all = err(np.array([s]), R1)[0], err(np.array([s]), R1, report=True)[0]
    return Fit(s, R, float(np.abs(e_all).max()), float(np.sqrt(np.mean(e * e))), False, "fit")


def fit_light(light) -> Fit:
    """The glTF intensity and range of one of our directional, point or spot lights."""
    peak_colour = max(light.color) if max(light.color) > 0 else 1.0
    if light.type == "directional":
        return Fit(to_gltf_intensity(light.intensity), None, 0.0, 0.0, True, "exact")
    a = light.attenuation
    peak = light.intensity * peak_colour
    if peak <= 0:
        # nothing shows: the intensity converts as an inverse-square light would
        return Fit(to_gltf_intensity(light.intensity) / max(a.quadratic, 1e-12), light.range, 0.0, 0.0,
                   a.linear == 0, "exact" if a.linear == 0 else "fit")
    f = fit_falloff(a.constant, a.linear, a.quadratic, peak, light.range)
    f.intensity = to_gltf_intensity(f.intensity / peak_colour)
    return f


def cone_difference(inner_deg: float, outer_deg: float) -> float:
    """Largest difference between our linear cone edge and glTF's squared one (0..0.25)."""
    c = np.cos(np.linspace(0.0, math.radians(outer_deg) / 2, 2001))
    return float(np.abs(our_spot(c, inner_deg, outer_deg)
                        - khr_spot(c, math.radians(inner_deg) / 2, math.radians(outer_deg) / 2)).max())


__all__ = ["IMPORT_KC", "Fit", "fit_light", "fit_falloff", "to_gltf_intensity", "from_gltf_intensity",
           "our_falloff", "khr_falloff", "our_spot", "khr_spot", "cone_difference",
           "light_reach", "falloff_curves", "spot_profile", "gltf_cone_angles", "FalloffCurves"]


# ---- curves for the panel's plots and the docs' figures ---------------------------------------
@dataclass
class FalloffCurves:
    """One light's falloff against distance (world units), as our picture shows it
    (``ours``: radiance at kd = 1, normal incidence, the brightest channel) and as a KHR
    viewer will after export (``gltf``); the Ogre rows around its own; the distance where it
    falls below one 8-bit step of the output encoding (``below_step``, inf: never)."""

    d: np.ndarray
    ours: np.ndarray
    gltf: np.ndarray
    rows: list            # [(label, radiance array)] for the Ogre rows nearest the light's falloff
    below_step: float
    step: float           # the linear radiance of one 8-bit step
    fit: Fit


def falloff_curves(light, encoding: str = "srgb", n: int = 256, far: float | None = None) -> FalloffCurves:
    from ..scene.attenuation import OGRE_TABLE, match_row

    a = light.attenuation
    peak = light.intensity * max(max(light.color), 0.0)
    step = one_step_linear(encoding)
    below = reach(a.constant, a.linear, a.quadratic, peak, step) if peak > 0 else 0.0
    if light.range is not None:
        below = min(below, light.range)
    top = far or (1.3 * below if math.isfinite(below) and below > 0 else 50.0)
    d = np.geomspace(top * 1e-3, top, n)          # log-spaced: the near field shows too
    ours = peak * our_falloff(d, a.constant, a.linear, a.quadratic, light.range)
    fit = fit_light(light)
    colour = max(max(light.color), 1e-30)
    gltf = from_gltf_intensity(fit.intensity) * colour * khr_falloff(d, fit.range)
    row = match_row(a.constant, a.linear, a.quadratic)
    dist = [abs(math.log(r.distance / max(below, 1e-9))) for r in OGRE_TABLE] if below > 0 else None
    k = OGRE_TABLE.index(row) if row is not None else (int(np.argmin(dist)) if dist else 4)
    rows = [(r.label, peak * our_falloff(d, r.constant, r.linear, r.quadratic, light.range))
            for r in OGRE_TABLE[max(0, k - 1): k + 2] if r is not row]
    return FalloffCurves(d, ours, gltf, rows, below, step, fit)


def gltf_cone_angles(light) -> tuple[float, float]:
    """(innerConeAngle, outerConeAngle) in radians that export writes for one of our spots: its
    half-angles, or for a smooth edge Blender's convention inner = outer (1 - blend) (so Blender
    reads the same blend: io/gltf/cones.py); inner < outer, as the glTF-Validator wants."""
    outer = math.radians(light.outer_cone_deg) / 2
    if light.cone_falloff == "smooth":
        inner = outer * (1.0 - blend_of_cone(light.inner_cone_deg, light.outer_cone_deg))
    else:
        inner = math.radians(light.inner_cone_deg) / 2
    return min(inner, outer * (1 - 1e-9)), outer


def spot_profile(light, n: int = 256):
    """(angle from the axis in degrees, our cone factor, glTF's squared one between the angles
    export writes) over 0..outer/2 * 1.15."""
    outer = light.outer_cone_deg / 2
    ang = np.linspace(0.0, min(90.0, outer * 1.15), n)
    c = np.cos(np.radians(ang))
    return ang, our_spot(c, light.inner_cone_deg, light.outer_cone_deg, light.cone_falloff), khr_spot(
        c, *gltf_cone_angles(light))
