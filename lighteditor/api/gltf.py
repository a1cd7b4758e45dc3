"""The public API's glTF doors (re-exported by ``lighteditor.api``): lights read from and
written to KHR_lights_punctual files."""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from pathlib import Path

from ..scene.lights import Light, Preset

__all__ = ["GltfImportWarning", "export_gltf", "import_gltf"]


class GltfImportWarning(UserWarning):
    """What :func:`import_gltf` mapped or skipped: a light's photometry (intensity / pi,
    inverse square, its range, the cone's edge), a light of an unknown type, a light on no
    node, a node without a usable light."""


def import_gltf(path: str | os.PathLike[str], into: Preset | None = None) -> Preset:
    """The lights of a .gltf or .glb file (KHR_lights_punctual) as a preset.

    Node transforms are applied (-Z forward), the extension's defaults used, glTF's
    half-angles in radians turned into full opening angles in degrees, intensities divided
    by pi, the falloff made inverse square and ``range`` kept (docs/interop.md). Each such
    mapping, and whatever is skipped, is a :class:`GltfImportWarning`; a file with no
    usable light raises ``GltfError``. With ``into`` the lights are added to a copy
    of that preset; otherwise to a new preset named after the file. A file that cannot be
    read raises ``GltfError`` (``lighteditor.GltfError``, a ValueError).
    """
    from ..io.gltf_lights import import_lights

    lights, messages = import_lights(path)
    for m in messages:
        warnings.warn(m, GltfImportWarning, stacklevel=2)
    preset = into.copy() if into is not None else Preset(name=Path(path).stem)
    preset.lights += lights
    return preset


def export_gltf(preset: Preset | Sequence[Light], path: str | os.PathLike[str]) -> Path:
    """Write a preset's lights (or a list of lights) as .gltf (JSON) or .glb (binary),
    atomically; returns the path. Cones become half-angles in radians, intensity and
    ``range`` those a KHR viewer shows closest to ours (exact for inverse-square lights, a
    fit for others: ``lighteditor.io.gltf_lights.export_report``), and the exact light goes in
    ``extras`` (ambient lights, which glTF lacks, in the asset's), so
    :func:`import_gltf` reads our own files back exactly."""
    from ..io.gltf_lights import export_lights

    lights = preset.lights if isinstance(preset, Preset) else list(preset)
    return export_lights(lights, path)
