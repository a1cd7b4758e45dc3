"""The public API's tables and conversions (re-exported by ``lighteditor.api``): the Ogre3D
attenuation table, black-body colours and the sRGB transfer function."""

from __future__ import annotations

from collections.abc import Sequence

from ..scene.attenuation import OgreRow, match_row, row_for_distance
from ..scene.colour import kelvin_to_linear_srgb, to_linear3, to_srgb3
from ..scene.lights import Attenuation

__all__ = ["kelvin_to_rgb", "linear_to_srgb", "ogre_match", "ogre_row", "srgb_to_linear"]


def ogre_row(distance: int) -> OgreRow:
    """The Ogre3D attenuation row for a nominal range in world units (7, 13, 20, 32, 50, 65,
    100, 160, 200, 325, 600 or 3250); KeyError names the valid ones.
    ``Attenuation.ogre(distance)`` makes a light's attenuation from it."""
    return row_for_distance(distance)


def ogre_match(attenuation: Attenuation | Sequence[float]) -> OgreRow | None:
    """The Ogre row with exactly these coefficients (an :class:`Attenuation` or
    (constant, linear, quadratic)), or None when they match no row ("custom")."""
    if isinstance(attenuation, Attenuation):
        c, lin, q = attenuation.constant, attenuation.linear, attenuation.quadratic
    else:
        c, lin, q = (float(v) for v in attenuation)
    return match_row(c, lin, q)


def kelvin_to_rgb(kelvin: float) -> tuple[float, float, float]:
    """Linear sRGB colour of a black body at ``kelvin`` (1000 K to 40000 K), largest
    component 1: Planck's law integrated against the CIE 1931 observer. Set a light's
    ``color`` to it (and ``temperature_k`` to ``kelvin`` to remember where it came from)."""
    return kelvin_to_linear_srgb(float(kelvin))


def srgb_to_linear(rgb: Sequence[float]) -> tuple[float, float, float]:
    """An sRGB-encoded colour (what colour pickers show, components in [0, 1]) as the linear
    RGB the lights and material store."""
    return to_linear3(rgb)


def linear_to_srgb(rgb: Sequence[float]) -> tuple[float, float, float]:
    """A linear RGB colour as sRGB-encoded components in [0, 1] (clamped)."""
    r, g, b = to_srgb3(rgb)
    return (r, g, b)
