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
