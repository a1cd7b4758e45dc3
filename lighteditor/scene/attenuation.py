"""The Ogre3D attenuation table of the seed deck, with lookups both ways.

Attenuation is ``1 / (Kc + Kl*d + Kq*d*d)`` with ``d`` the distance in world units.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["OgreRow", "OGRE_TABLE", "row_for_distance", "match_row", "DEFAULT_DISTANCE"]


@dataclass(frozen=True)
class OgreRow:
    """One row of the table: a nominal range (world units) and its coefficients."""

    distance: int
    constant: float
    linear: float
    quadratic: float

    @property
    def coefficients(self) -> tuple[float, float, float]:
        return (self.constant, self.linear, self.quadratic)

    @property
    def label(self) -> str:
        return f"Ogre {self.distance}"


OGRE_TABLE: tuple[OgreRow, ...] = (
    OgreRow(7, 1.0, 0.7, 1.8),
    OgreRow(13, 1.0, 0.35, 0.44),
    OgreRow(20, 1.0, 0.22, 0.20),
    OgreRow(32, 1.0, 0.14, 0.07),
    OgreRow(50, 1.0, 0.09, 0.032),
    OgreRow(65, 1.0, 0.07, 0.017),
    OgreRow(100, 1.0, 0.045, 0.0075),
    OgreRow(160, 1.0, 0.027, 0.0028),
    OgreRow(200, 1.0, 0.022, 0.0019),
    OgreRow(325, 1.0, 0.014, 0.0007),
    OgreRow(600, 1.0, 0.007, 0.0002),
    OgreRow(3250, 1.0, 0.0014, 0.000007),
)
assert len(OGRE_TABLE) == 12

DEFAULT_DISTANCE = 50
_BY_DISTANCE = {row.distance: row for row in OGRE_TABLE}


def row_for_distance(distance: int) -> OgreRow:
    """The row whose nominal distance is ``distance``; KeyError names the valid ones."""
    try:
        return _BY_DISTANCE[int(distance)]
    except (KeyError, ValueError, TypeError):
        valid = ", ".join(str(d) for d in _BY_DISTANCE)
        raise KeyError(f"no Ogre row for distance {distance!r} (valid: {valid})") from None


def match_row(
    constant: float, linear: float, quadratic: float, rel_tol: float = 1e-9
) -> OgreRow | None:
    """The row with exactly these coefficients (to ``rel_tol``), or None for "custom"."""
    for row in OGRE_TABLE:
        if all(
            abs(a - b) <= rel_tol * max(abs(a), abs(b), 1e-300)
            for a, b in zip(row.coefficients, (constant, linear, quadratic))
        ):
            return row
    return None


def one_step_linear(encoding: str) -> float:
    """Linear radiance of one 8-bit step above black in the output encoding."""
    return 1.0 / 255.0 / (12.92 if encoding == "srgb" else 1.0)


def reach(constant: float, linear: float, quadratic: float, peak: float, threshold: float) -> float:
    """Distance (world units) beyond which ``peak * att(d)`` stays below ``threshold``.

    ``peak`` is the light's largest radiance before attenuation (intensity * max colour *
    the largest material response). Returns 0 when it never reaches the threshold and
    ``inf`` when it never falls below it (no linear or quadratic term).
    """
    import math

    k = peak / threshold - constant      # solve Kq d^2 + Kl d - k = 0
    if k <= 0:
        return 0.0
    if quadratic > 0:
        return (-linear + math.sqrt(linear * linear + 4.0 * quadratic * k)) / (2.0 * quadratic)
    if linear > 0:
        return k / linear
    return math.inf
