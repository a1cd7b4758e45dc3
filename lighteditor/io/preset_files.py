"""Preset files: reading one (size-limited, UTF-8, validated by scene/presets.py) and
saving one atomically, with the model's path rewritten relative to the new file's folder."""

from __future__ import annotations

import os
from pathlib import Path

from ..scene.lights import Preset
from ..scene.presets import MAX_BYTES, PresetError, dumps, loads
from .ies.lights import attach_profiles, ies_path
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
    attach_profiles(preset, str(p))        # IES files: relative to the preset, like a model
    return preset


def _relative(target: Path, folder: Path) -> str:
    try:
        return Path(os.path.relpath(target, folder)).as_posix()
    except ValueError:                          # another drive
        return str(target)


def _rebase_model(preset: Preset, folder: Path) -> Preset:
    """A copy whose model path and lights' IES files are relative to ``folder`` (absolute
    if on another drive)."""
    target = preset.model_path()
    lights = [(i, ies_path(x.ies, preset.base_dir)) for i, x in enumerate(preset.lights) if getattr(x, "ies", None)]
    lights = [(i, t) for i, t in lights if t.is_absolute()]
    if (target is None or not target.is_absolute()) and not lights:
        return preset
    out = preset.copy()
    if target is not None and target.is_absolute():
        out.model = _relative(target, folder)
    for i, t in lights:
        out.lights[i].ies = _relative(t, folder)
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
    for mine, theirs in zip(preset.lights, rebased.lights):
        if getattr(mine, "ies", None):
            mine.ies = theirs.ies
    return written
