"""The public API's presets (re-exported by ``lighteditor.api``): read, parse, write and
validate preset files (docs/preset-format.md), and the presets that ship with the package."""

from __future__ import annotations

import os
from pathlib import Path

from ..io import preset_files as _files
from ..scene import presets as _presets
from ..scene.lights import Preset
from ..scene.presets import PresetError

__all__ = ["dumps", "load", "loads", "save", "shipped_preset", "shipped_presets", "validate"]


def load(path: str | os.PathLike[str]) -> Preset:
    """Read and validate a preset file (docs/preset-format.md).

    Raises :class:`PresetError` naming the file and the field, e.g.
    ``scene.json: lights[2].attenuation.linear: must be >= 0``. A relative model path
    (``scene: {"model": ...}``) is relative to the file's folder.
    """
    return _files.load(path)


def loads(text: str, source: str = "<string>") -> Preset:
    """Parse and validate preset JSON text; ``source`` names it in error messages."""
    return _presets.loads(text, source)


def dumps(preset: Preset) -> str:
    """The preset as preset-format JSON text; raises :class:`PresetError` if it is invalid."""
    try:
        return _presets.dumps(preset)
    except (TypeError, ValueError) as e:
        if isinstance(e, PresetError):
            raise
        raise PresetError(f"not a valid preset: {e}") from None


def save(preset: Preset, path: str | os.PathLike[str]) -> None:
    """Write the preset atomically (temporary file, fsync, rename); refuses an invalid one
    with :class:`PresetError`. A model's path is rewritten relative to the new folder."""
    _files.save(preset, path)


def validate(preset: Preset) -> None:
    """Check a preset built or edited in code with the file format's rules; raises
    :class:`PresetError` naming the field (``lights[1].intensity: must be >= 0``)."""
    try:
        _presets.preset_from_dict(_presets.preset_to_dict(preset))
    except PresetError:
        raise
    except (TypeError, ValueError, AttributeError) as e:
        raise PresetError(f"not a valid preset: {e}") from None


def shipped_presets() -> list[Path]:
    """The presets that come with the package (``three_lights.json``, ...), sorted."""
    from ..io.resources import shipped_presets as _shipped

    return _shipped()


def shipped_preset(name: str) -> Path:
    """The path of a shipped preset by name, with or without ``.json``
    (``shipped_preset("three_lights")``); KeyError lists the names there are."""
    found = {p.stem: p for p in shipped_presets()}
    stem = name.removesuffix(".json")
    if stem not in found:
        raise KeyError(f"no shipped preset {name!r} (there are: {', '.join(sorted(found))})")
    return found[stem]
