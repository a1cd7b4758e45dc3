"""IES profiles on the GPU (issue 32): each profile a run of float32 numbers in one table
(a float texture, TEX_WIDTH texels a row), and each profiled light's frame as one angle.

A profile's run: ``nv, nh``, its ``nv`` vertical angles, ``nh`` horizontal angles, then
``nh`` rows of ``nv`` values (candela over the peak). The horizontal symmetry is unfolded
here into angles over 0-360 (one angle: round), so the shader folds nothing: bilinear
interpolation over the unfolded table is the interpolation over the table as written (every
fold angle is one of its angles, so no cell straddles a mirror). A light's record holds its
run's offset + 1 in ``direction.w`` (0: no profile) and, in ``cone.w``, the angle psi of its
horizontal angle 0 in the basis shaders/include/ies.glsl builds from the direction."""

from __future__ import annotations

import math

import numpy as np

from ..scene.lighting import profile_frame

__all__ = ["ProfileTable", "onb", "profile_angle", "unfolded"]


def unfolded(profile) -> tuple[np.ndarray, np.ndarray]:
    """(horizontal angles over 0-360, values[h, v] over the peak): the table with its
    symmetry unfolded (one angle for a round profile)."""
    table = profile.candela / profile.peak
    hs = profile.horizontal
    if len(hs) == 1:
        return hs[:1].copy(), table[:1]
    if profile.symmetry == "full":          # a last plane below 360 wraps to the first
        return (hs, table) if hs[-1] >= 360.0 else (np.append(hs, 360.0), np.vstack([table, table[:1]]))
    cand = np.concatenate([hs, 180.0 - hs, 180.0 + hs, 360.0 - hs, 540.0 - hs])
    cand = np.unique(np.round(cand[(cand >= 0.0) & (cand <= 360.0)], 9))
    folded = profile.fold(cand)             # each a mirror image of a written angle
    idx = np.clip(np.searchsorted(hs, folded - 1e-7), 0, len(hs) - 1)
    written = np.abs(hs[idx] - folded) < 1e-6
    return cand[written], table[idx[written]]


def onb(d) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing unit ``d`` to an orthonormal basis (Duff et al. 2017,
    "Building an orthonormal basis, revisited"): the same arithmetic as ies.glsl's."""
    x, y, z = (float(v) for v in d)
    s = 1.0 if z >= 0.0 else -1.0
    a = -1.0 / (s + z)
    b = x * y * a
    return np.array([1.0 + s * x * x * a, s * b, -s * x]), np.array([b, s + y * y * a, -y])


def profile_angle(direction32, rotation_deg: float) -> float:
    """psi: the profile's horizontal angle 0 (scene/lighting.profile_frame) as an angle in
    the basis :func:`onb` builds from the direction as the GPU holds it (float32)."""
    d = np.asarray(direction32, dtype=np.float64)
    x, _, _ = profile_frame(d, rotation_deg)
    b1, b2 = onb(d / np.linalg.norm(d))
    return math.atan2(float(x @ b2), float(x @ b1))


class ProfileTable:
    """The runs of one pack's profiles, each profile once; ``slot(profile)`` is what a
    light's ``direction.w`` holds."""

    def __init__(self) -> None:
        self._at: dict[int, int] = {}
        self._runs: list[np.ndarray] = []
        self._size = 0

    def slot(self, profile) -> float:
        k = id(profile)
        if k not in self._at:
            hs, values = unfolded(profile)
            run = np.concatenate([[len(profile.vertical), len(hs)], profile.vertical, hs, values.reshape(-1)])
            self._at[k] = self._size
            self._runs.append(run.astype(np.float32))
            self._size += len(run)
        return float(self._at[k] + 1)

    def data(self) -> np.ndarray:
        """Every run, one float a texel (one 0 where there is none: the texture exists)."""
        return np.concatenate(self._runs) if self._runs else np.zeros(1, np.float32)
