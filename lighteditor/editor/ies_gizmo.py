"""A profiled light's gizmo (issue 32): instead of the cone, the profile's shape: its
curves in four vertical planes through the axis (distance from the light proportional to the
candela there) and isocandela lines (where it falls to a half and a tenth of its peak)."""

from __future__ import annotations

import numpy as np

from ..scene.lighting import profile_frame

__all__ = ["ISO_LEVELS", "profile_lines"]

ISO_LEVELS = ((0.5, 1.0), (0.1, 0.55))        # (fraction of the peak, alpha)


def _segments(points: np.ndarray) -> np.ndarray:
    return np.repeat(points, 2, axis=0)[1:-1]


def profile_lines(light, p: np.ndarray, length: float, colour: tuple, add) -> None:
    """Line pairs of the light's profile at ``p``, ``length`` world units at its peak,
    passed to ``add(points, colour)``."""
    prof = light.profile
    X, Z, D = profile_frame(light.direction, light.ies_rotation_deg)

    def toward(theta, phi):
        t, f = np.radians(theta)[..., None], np.radians(phi)[..., None]
        return np.cos(t) * D + np.sin(t) * (np.cos(f) * X + np.sin(f) * Z)

    theta = np.linspace(0.0, 180.0, 91)
    for phi in (0.0, 90.0, 180.0, 270.0):
        r = prof.shape(theta, phi) * length
        add(_segments(p + r[:, None] * toward(theta, np.full_like(theta, phi))), colour[:3] + (0.8,))
    phis = np.linspace(0.0, 360.0, 73)
    fine = np.linspace(0.0, 180.0, 721)
    grid = prof.shape(fine[None, :], phis[:, None])          # (phi, theta)
    for level, alpha in ISO_LEVELS:
        above = grid >= level
        if not above.any():
            continue
        # per plane, the widest angle the profile reaches the level at (the outline seen from the light)
        last = np.where(above.any(axis=1), len(fine) - 1 - np.argmax(above[:, ::-1], axis=1), -1)
        if (last < 0).any():
            continue
        edge = fine[last]
        add(_segments(p + length * level * toward(edge, phis)), colour[:3] + (alpha,))
