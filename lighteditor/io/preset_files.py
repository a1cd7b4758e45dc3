"""Preset files: reading one (size-limited, UTF-8, validated by scene/presets.py) and
saving one atomically, with the model's path rewritten relative to the new file's folder."""

from __future__ import annotations

import os
from pathlib import Path

from ..scene.lights import Preset
from ..scene.presets import MAX_BYTES, PresetError, dumps, loads
from .reads import read_or_fail
from .writes import WriteError, Written, atomic_write

__all__ = ["load", "save"]


def load(path: str | os.PathLike) -> Preset:
    """Read and validate a preset file. Never partially applies anything."""
    p = Path(path)
    raw = read_or_fail(p, MAX_BYTES, "preset", PresetError, "preset file")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise PresetError(f"{p}: not valid JSON: the file is not UTF-8 text") from None
    preset = loads(text, str(p))
    preset.base_dir = p.resolve().parent
    return preset


def _rebase_model(preset: Preset, folder: Path) -> Preset:
    """A copy whose model path is relative to ``folder`` (absolute if on another drive)."""
    target = preset.model_path()
    if target is None or not target.is_absolute():
        return preset
    out = preset.copy()
    try:
        out.model = Path(os.path.relpath(target, folder)).as_posix()
    except ValueError:
        out.model = str(target)
    out.base_dir = folder
    return out


def save(preset: Preset, path: str | os.PathLike) -> Written:
    """Write atomically (:func:`lighteditor.io.writes.atomic_write`: temporary file beside the
    target, fsync, rename; the mode of a replaced file is kept, a symlink written through).
    A model's path is written relative to the new file's folder (where it can be)."""
    p = Path(path)
    rebased = _rebase_model(preset, p.resolve().parent) if p.parent.is_dir() else preset
    try:
        text = dumps(rebased)
    except (PresetError, ValueError) as e:
        raise PresetError(f"{p}: refusing to save an invalid preset: {e}") from None
    if not p.parent.is_dir():
        raise PresetError(f"{p}: cannot save: folder {p.parent} does not exist")
    try:
        written = atomic_write(p, text, verb="cannot save")
    except WriteError as e:
        raise PresetError(str(e)) from None
    preset.model, preset.base_dir = rebased.model, p.resolve().parent
    return written
