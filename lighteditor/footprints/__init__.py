"""Which lights matter (issue 33): each light's visible footprint in the preset's view, the
lights that change nothing (and why), and per pixel how many lights visibly change it.

``footprint`` renders each light's own contribution on the GPU (exact, single sample) and
counts the pixels where taking that light away moves the output by half an 8-bit step or more;
lights the culling bounds already prove to stay under half a step everywhere are not rendered.

May import: ``lighteditor.scene``, ``lighteditor.io`` and ``lighteditor.gpu``. Never
``reference`` (the tests check against it), ``editor`` or the doors above.
"""

from .results import Audit, LightFootprint

__all__ = ["Audit", "LightFootprint", "audit"]


def audit(renderer, preset, size=(640, 360)) -> Audit:
    """footprint.audit (imported on first use: the GPU's modules stay unloaded until then)."""
    from .footprint import audit as run

    return run(renderer, preset, size)
