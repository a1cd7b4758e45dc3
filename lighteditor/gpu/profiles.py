"""IES profiles on the GPU (issue 32): each profile a run of texels in one RGBA32F table
(TEX_WIDTH texels a row; :func:`profile_run` says what each holds: a header, the angles, and
per cell of the table its four corners, so a lookup is one fetch), and each profiled light's
frame as a texel of its own (its horizontal angle 0 and its profile's run). Evenly spaced
angles are indexed directly, others searched.

The horizontal symmetry is unfolded here into angles over 0-360 (one angle: round), so the
shader folds nothing: bilinear interpolation over the unfolded table is the interpolation over the table as written (every
fold angle is one of its angles, so no cell straddles a mirror). A light's record holds its
texel's index + 1 in ``direction.w`` (0: no profile)."""

from __future__ import annotations

import numpy as np

__all__ = ["ProfileTable", "cached_run", "profile_run", "unfolded"]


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


def _even(angles: np.ndarray) -> bool:
    """Whether the angles are evenly spaced (one angle: yes)."""
    step = np.diff(angles)
    return len(step) == 0 or bool(np.allclose(step, step[0], rtol=1e-9, atol=0.0))


class ProfileTable:
    """The runs of one pack's profiles, each profile once; ``slot(profile)`` is what a
    light's ``direction.w`` holds."""

    def __init__(self) -> None:
        self._at: dict[int, int] = {}
        self._runs: list[np.ndarray] = []
        self._size = 0

    def slot(self, profile, axis) -> float:
        """A light's texel (its horizontal angle 0 ``axis``, its profile's run), as its record's
        ``direction.w``: the texel's index + 1."""
        k = id(profile)
        if k not in self._at:
            run = cached_run(profile)
            self._at[k] = self._size
            self._runs.append(run)
            self._size += len(run)
        self._runs.append(np.array([[*axis, self._at[k]]], np.float32))
        self._size += 1
        return float(self._size)

    @property
    def mode(self) -> int:
        """The shader's IES define: 0 no profile, 1 every table evenly spaced, 2 some searched."""
        if not self._runs:
            return 0
        return 2 if any(len(r) > 1 and (r[0, 0] < 0 or r[0, 1] < 0) for r in self._runs) else 1

    def data(self) -> np.ndarray:
        """Every run, (texels, 4) float32 (one texel of 0s where there is none: the texture exists)."""
        return np.concatenate(self._runs) if self._runs else np.zeros((1, 4), np.float32)


def profile_run(profile) -> np.ndarray:
    """One profile's texels (RGBA): (nv, nh, first, last vertical angle), nv and nh negative
    where those angles are not evenly spaced (the shader searches them; evenly spaced ones it
    indexes directly: the horizontal ones run 0-360 unfolded), the nv vertical angles and the
    nh horizontal ones (in x), then per cell (j, i) of the unfolded table its four corners
    (values[j, i], values[j, i + 1], values[j + 1, i], values[j + 1, i + 1]): one fetch a lookup."""
    hs, values = unfolded(profile)
    vs = profile.vertical
    nv, nh = len(vs), len(hs)
    head = np.array([[nv if _even(vs) else -nv, nh if _even(hs) else -nh, vs[0], vs[-1]]])
    angles = np.zeros((nv + nh, 4))
    angles[:, 0] = np.concatenate([vs, hs])
    t = values
    if nv == 1:
        t = np.hstack([t, t])
    if nh == 1:
        t = np.vstack([t, t])
    cells = np.stack([t[:-1, :-1], t[:-1, 1:], t[1:, :-1], t[1:, 1:]], axis=-1).reshape(-1, 4)
    return np.concatenate([head, angles, cells]).astype(np.float32)


_RUNS: dict[int, tuple] = {}


def cached_run(profile) -> np.ndarray:
    """:func:`profile_run`, once per profile (a profile is never changed once read)."""
    got = _RUNS.get(id(profile))
    if got is None or got[0] is not profile:
        if len(_RUNS) > 256:
            _RUNS.clear()
        got = _RUNS[id(profile)] = (profile, profile_run(profile))
    return got[1]
