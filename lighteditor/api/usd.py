"""The public API's USD doors (re-exported by ``lighteditor.api``): a stage opened whole,
its UsdLux lights read, and our lights written as a layer (docs/interop.md, "USD"). They
need Pixar's usd-core (``pip install 'lighteditor[usd]'``); without it each raises
``UsdError`` saying so."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

from ..scene.lights import Preset

__all__ = ["UsdImportWarning", "export_usd", "import_usd", "open_usd"]


class UsdImportWarning(UserWarning):
    """What :func:`open_usd` and :func:`import_usd` mapped or left out: the stage's axes and
    units, each light's conversion, what is not drawn."""


def open_usd(path: str | os.PathLike[str], camera: str | None = None) -> Preset:
    """A USD stage whole as a preset: the stage as its model (its meshes, composed by USD),
    its UsdLux lights and its first camera (or the one whose prim path or name is
    ``camera``); a Z-up stage is turned to Y up. What was mapped is a
    :class:`UsdImportWarning`; ``UsdError`` names the file."""
    from ..io.usd.scene import open_usd_scene

    preset, messages = open_usd_scene(path, camera)
    for m in messages:
        warnings.warn(m, UsdImportWarning, stacklevel=2)
    return preset


def import_usd(path: str | os.PathLike[str], into: Preset | None = None) -> Preset:
    """The UsdLux lights of a stage as a preset (added to a copy of ``into`` if given)."""
    from ..io.usd.worker import isolated

    said, found, messages = isolated("lighteditor.io.usd.scene:stage_lights", str(path), str(path))
    for m in [said, *messages]:
        warnings.warn(m, UsdImportWarning, stacklevel=2)
    preset = into.copy() if into is not None else Preset(name=Path(path).stem)
    preset.lights += [light for _, light in found]
    return preset


def export_usd(preset: Preset, path: str | os.PathLike[str], *, into: str | os.PathLike[str] | None = None,
               in_place: bool = False, root: str = "/Lights") -> list[str]:
    """Write the preset's lights as a USD layer (.usda, .usd, .usdc), atomically: alone, or
    with ``into`` a layer over that stage holding only the lighting (overs on its edited
    lights, new prims under ``root``, ``active = false`` for removed ones; the stage's file
    untouched, ``path`` may be it only with ``in_place``). Returns a line per change."""
    from ..io.usd.layer import write_usd_lights

    return write_usd_lights(preset, path, into=into, in_place=in_place, root=root)
