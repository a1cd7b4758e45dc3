"""The public API's float64 reference and comparisons (re-exported by ``lighteditor.api``): the
exact lighting model ray-cast at pixel centres, and how far two 8-bit images are apart."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..scene.lights import Preset
from .presets import validate
from .rendering import DEFAULT_SIZE, _check_samples, _check_size

if TYPE_CHECKING:
    import numpy as np

__all__ = ["Comparison", "Reference", "compare", "render_reference"]


@dataclass(frozen=True, eq=False)
class Reference:
    """The float64 reference of a preset: the exact lighting model ray-cast at pixel centres.

    ``linear`` (H, W, 3) float64 linear radiance (the background where no surface is hit;
    with several samples per pixel, the mean of the clamped radiance of the samples);
    ``image`` (H, W, 3) uint8 in the preset's output encoding, as :func:`render` returns;
    ``reliable`` (H, W) bool: pixels away from silhouettes, shadow boundaries and hard spot
    edges, where a rendered pixel must agree (elsewhere a sample may fall either side).
    """

    linear: np.ndarray
    image: np.ndarray
    reliable: np.ndarray


def render_reference(preset: Preset, size: Sequence[int] = DEFAULT_SIZE, *,
                     samples: int | None = None, progress: bool = False) -> Reference:
    """The float64 reference image of a preset, to check :func:`render` against
    (:func:`compare`). ``size`` is (width, height) in pixels; ``samples`` per pixel as
    :func:`render` (None: the same default), at the renderer's sample positions, so that
    ``compare(render(p, size), render_reference(p, size))`` compares like with like.
    ``progress``: tqdm's bar while it works (on stderr, or a widget in Jupyter), once it has
    taken 2 s (thousands of lights take a while: lighteditor/reference/blocked.py)."""
    import numpy as np

    from .. import reference as _ref
    from ..progress import ProgressBar

    validate(preset)
    w, h = _check_size(size)
    n = _check_samples(samples)
    out = _ref.render_scene(preset, w, h, samples=n,
                            progress=ProgressBar(f"reference of {preset.name}") if progress else None)
    return Reference(linear=np.asarray(out.linear, dtype=np.float64),
                     image=np.asarray(out.image8, dtype=np.uint8),
                     reliable=np.asarray(out.reliable, dtype=bool))


@dataclass(frozen=True)
class Comparison:
    """How far two 8-bit images are apart.

    ``max_error``: the largest difference of any channel, in codes (steps of 8 bits), over
    the compared pixels (the reference's reliable ones when a :class:`Reference` is given);
    ``psnr``: peak signal-to-noise ratio in dB over all pixels (inf when identical);
    ``pixels``: how many pixels ``max_error`` covers.
    """

    max_error: int
    psnr: float
    pixels: int

    def __str__(self) -> str:
        return f"max error {self.max_error} codes over {self.pixels} pixels, PSNR {self.psnr:.2f} dB"


def compare(a: np.ndarray | Reference, b: np.ndarray | Reference) -> Comparison:
    """Compare two images of the same size: each an (H, W, 3) uint8 array (:func:`render`)
    or a :class:`Reference` (:func:`render_reference`; then only its reliable pixels count
    towards ``max_error``, and the renderer is built to stay within 1 code of the
    reference there at the default budget)."""
    import numpy as np

    def unpack(x, name):
        if isinstance(x, Reference):
            return x.image, x.reliable
        arr = np.asarray(x)
        if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 3:
            raise ValueError(f"{name} must be a (height, width, 3) uint8 image or a Reference, "
                             f"got {arr.shape} {arr.dtype}")
        return arr, None

    ia, ma = unpack(a, "a")
    ib, mb = unpack(b, "b")
    if ia.shape != ib.shape:
        raise ValueError(f"images differ in size: {ia.shape[1]}x{ia.shape[0]} and "
                         f"{ib.shape[1]}x{ib.shape[0]}")
    mask = np.ones(ia.shape[:2], dtype=bool)
    for m in (ma, mb):
        if m is not None:
            mask &= m
    diff = np.abs(ia.astype(np.int16) - ib.astype(np.int16)).max(axis=2)
    max_error = int(diff[mask].max()) if mask.any() else 0
    mse = float(np.mean((ia.astype(np.float64) - ib.astype(np.float64)) ** 2))
    psnr = float("inf") if mse == 0 else float(10.0 * np.log10(255.0 ** 2 / mse))
    return Comparison(max_error=max_error, psnr=psnr, pixels=int(mask.sum()))
