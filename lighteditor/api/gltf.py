"""The public API's glTF doors (re-exported by ``lighteditor.api``): lights read from and
written to KHR_lights_punctual files."""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from pathlib import Path

from ..scene.lights import Light, Preset

__all__ = ["GltfImportWarning", "export_gltf", "import_gltf", "open_gltf"]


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
    from ..io.gltf.lights import import_lights

    lights, messages = import_lights(path)
    for m in messages:
        warnings.warn(m, GltfImportWarning, stacklevel=2)
    preset = into.copy() if into is not None else Preset(name=Path(path).stem)
    preset.lights += lights
    return preset


def export_gltf(preset: Preset | Sequence[Light], path: str | os.PathLike[str], *,
                into: str | os.PathLike[str] | None = None, in_place: bool = False) -> Path:
    """Write a preset's lights (or a list of lights) as .gltf (JSON) or .glb (binary),
    atomically; returns the path. Cones become half-angles in radians, intensity and
    ``range`` those a KHR viewer shows closest to ours (exact for inverse-square lights, a
    fit for others: ``lighteditor.io.gltf.lights.export_report``), and the exact light goes in
    ``extras`` (ambient lights, which glTF lacks, in the asset's), so
    :func:`import_gltf` reads our own files back exactly. With ``into`` (a .gltf/.glb),
    ``path`` is a copy of that file with its lights replaced by these and everything else
    kept as it was (``lighteditor.io.gltf.into``); ``path`` may be ``into`` itself only with
    ``in_place`` (written atomically)."""
    from ..io.gltf.lights import export_lights

    lights = preset.lights if isinstance(preset, Preset) else list(preset)
    if into is not None:
        from ..io.gltf.into import write_lights_into

        write_lights_into(lights, into, path, in_place=in_place)
        return Path(path)
    return export_lights(lights, path)


def open_gltf(path: str | os.PathLike[str], camera: str | None = None) -> Preset:
    """A glTF scene whole as a preset: the file as its model, its KHR_lights_punctual lights
    (as :func:`import_gltf`), and its camera (the first camera node, or the one whose node
    or camera is named ``camera``: world position, -Z forward, +Y up, yfov in degrees, znear,
    zfar); without one the model is framed. Physical light units get an exposure
    (``output.exposure_ev``) that maps the brightest light at the model's centre to
    mid-grey. What was mapped is a :class:`GltfImportWarning`; ``GltfError`` names the file."""
    from ..io.gltf.scene import open_scene

    preset, messages = open_scene(path, camera)
    for m in messages:
        warnings.warn(m, GltfImportWarning, stacklevel=2)
    return preset
