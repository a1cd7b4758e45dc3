"""Where the shipped shaders and presets live, installed or in a source checkout."""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent.parent   # lighteditor/ (this file is lighteditor/io/resources.py)


def data_dir(name: str) -> Path:
    """``shaders`` or ``presets``: inside the installed package, else the repo root."""
    for candidate in (_PKG / name, _PKG.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"lighteditor data folder {name!r} not found (broken install?)")


def shipped_presets() -> list[Path]:
    return sorted(data_dir("presets").glob("*.json"))


def default_preset() -> Path:
    return data_dir("presets") / "three_lights.json"
