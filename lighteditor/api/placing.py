"""The public API's placement (re-exported by ``lighteditor.api``): a light placed by its effect
at a pixel (lighteditor/placement/)."""

from __future__ import annotations

from ..scene.lights import Preset

__all__ = ["place_light"]


def place_light(preset: Preset, index: int, mode: str, at, size: tuple[int, int]) -> Preset:
    """A new preset with light ``index`` placed by its effect at pixel ``at`` of an image of
    ``size`` from the preset's camera: ``mode`` "target", "specular", "diffuse" or "shadow"
    (``at`` = (occluder pixel, shadow pixel)); docs/api.md, lighteditor/placement/tools.py."""
    from ..placement.tools import place_light as _place

    return _place(preset, index, mode, at, size)
