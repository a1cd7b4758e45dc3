"""The public API's audit (re-exported by ``lighteditor.api``): which lights matter, each light's
visible footprint (lighteditor/footprints/, docs/audit.md)."""

from __future__ import annotations

from collections.abc import Sequence

from ..footprints import Audit
from ..scene.lights import Preset
from .presets import validate
from .rendering import _check_size, _renderer

__all__ = ["Audit", "audit"]


def audit(preset: Preset, size: Sequence[int] = (640, 360)) -> Audit:
    """Every light's visible footprint in the preset's view at ``size`` (width, height):
    the pixels where removing that light alone moves the 8-bit output by half a step or more
    (any channel, after the exposure and the encoding), the largest move in steps, and why a
    light moves nothing (disabled, zero intensity, out of view, facing away, below half a
    step). ``Audit.visible_per_pixel``: how many lights visibly change each pixel (docs/audit.md)."""
    from ..footprints import audit as run

    validate(preset)
    return run(_renderer(), preset, _check_size(size))
