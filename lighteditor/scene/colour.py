"""Colour conversions between linear RGB (what files and the shader hold) and sRGB
(what a colour picker should show)."""

from __future__ import annotations


def linear_to_srgb(c: float) -> float:
    c = min(max(c, 0.0), 1.0)
    return c * 12.92 if c < 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


def srgb_to_linear(c: float) -> float:
    c = min(max(c, 0.0), 1.0)
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def to_srgb3(rgb) -> list[float]:
    return [linear_to_srgb(float(x)) for x in rgb]


def to_linear3(rgb) -> tuple[float, float, float]:
    r, g, b = (srgb_to_linear(float(x)) for x in rgb)
    return (r, g, b)


# ---- colour temperature -------------------------------------------------------------------
KELVIN_MIN, KELVIN_MAX = 1000.0, 40000.0

# CIE 1931 2-degree colour matching functions as sums of piecewise Gaussians
# (Wyman, Sloan and Shirley, "Simple Analytic Approximations to the CIE XYZ Color Matching
# Functions", JCGT 2013): (weight, mean nm, sigma below the mean, sigma above).
_CMF = {
    "x": ((1.056, 599.8, 37.9, 31.0), (0.362, 442.0, 16.0, 26.7), (-0.065, 501.1, 20.4, 26.2)),
    "y": ((0.821, 568.8, 46.9, 40.5), (0.286, 530.9, 16.3, 31.1)),
    "z": ((1.217, 437.0, 11.8, 36.0), (0.681, 459.0, 26.0, 13.8)),
}
_XYZ_TO_LINEAR_SRGB = ((3.2404542, -1.5371385, -0.4985314),
                       (-0.9692660, 1.8760108, 0.0415560),
                       (0.0556434, -0.2040259, 1.0572252))


def _cmf(lobes, nm):
    import numpy as np

    out = np.zeros_like(nm)
    for w, mu, s1, s2 in lobes:
        s = np.where(nm < mu, s1, s2)
        out += w * np.exp(-0.5 * ((nm - mu) / s) ** 2)
    return out


def kelvin_to_linear_srgb(kelvin: float) -> tuple[float, float, float]:
    """Linear sRGB colour of a black body at ``kelvin`` (1000 K to 40000 K): Planck's law
    integrated against the CIE 1931 observer (380-780 nm), to linear sRGB, negative
    components clipped, normalised so that the largest component is 1."""
    import numpy as np

    if not (KELVIN_MIN <= kelvin <= KELVIN_MAX):
        raise ValueError(f"temperature must be between {KELVIN_MIN:g} K and {KELVIN_MAX:g} K, got {kelvin:g}")
    nm = np.linspace(380.0, 780.0, 401)
    lam = nm * 1e-9
    c2 = 1.438776877e-2                                         # second radiation constant, m K
    spectrum = 1.0 / (lam ** 5 * np.expm1(c2 / (lam * kelvin)))
    xyz = [np.trapezoid(spectrum * _cmf(_CMF[k], nm), nm) for k in "xyz"]
    rgb = np.maximum(np.asarray(_XYZ_TO_LINEAR_SRGB) @ np.asarray(xyz), 0.0)
    rgb = rgb / rgb.max()
    return (float(rgb[0]), float(rgb[1]), float(rgb[2]))
