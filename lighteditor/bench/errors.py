"""A benchmark image's error against the float64 reference of the same scene: max 8-bit steps
over the reference's reliable pixels, PSNR and (with flip-evaluator) FLIP; one reference per
scene, kept for every strategy's image of it."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import reference as ref
from ..progress import ProgressBar
from ..scene.lights import Preset

__all__ = ['ErrorStats', 'error_stats']


@dataclass
class ErrorStats:
    max_steps: int
    psnr: float
    flip: float | None
    reference_ms: float = 0.0     # what the float64 reference took (wall clock)


_REFERENCE: list = [None, None, 0.0]     # the last reference: (key, image, ms)


def error_stats(image: np.ndarray, preset: Preset, samples: int = 1, shadows: bool = True) -> ErrorStats:
    """Against the float64 reference of the whole scene (ray-cast, with shadows), over the
    pixels it can check (away from outlines, shadow boundaries and hard spot edges). A
    reference that takes more than 2 s shows a progress bar on stderr."""

    from ..scene.presets import dumps

    h, w = image.shape[:2]
    key = (dumps(preset), str(preset.model_path()), w, h, samples, shadows)
    if _REFERENCE[0] != key:            # every strategy's image of one scene: one reference
        t0 = time.perf_counter()
        expected = ref.render_scene(preset, w, h, samples=samples, shadows=shadows,
                                    progress=ProgressBar(f"reference of {preset.name}"))
        _REFERENCE[:] = [key, expected, 1000 * (time.perf_counter() - t0)]
    expected, reference_ms = _REFERENCE[1], _REFERENCE[2]
    diff = np.abs(image.astype(int) - expected.image8.astype(int)).max(axis=2)
    mask = expected.reliable
    max_steps = int(diff[mask].max()) if mask.any() else 0
    mse = float(np.mean((image.astype(float) - expected.image8.astype(float)) ** 2))
    psnr = float("inf") if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)
    flip = None
    try:
        import flip_evaluator

        _, flip, _ = flip_evaluator.evaluate(expected.image8.astype(np.float32) / 255.0,
                                             image.astype(np.float32) / 255.0, "LDR")
        flip = float(flip)
    except ImportError:
        pass
    return ErrorStats(max_steps, psnr, flip, reference_ms)
