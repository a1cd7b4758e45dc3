"""What the USD readers and writers share: Pixar's bindings (``usd-core``, an optional
dependency: ``pip install 'lighteditor[usd]'``) imported on first use with a one-line
message where they are missing, a stage opened with its errors naming the file, and the
stage's axes turned to ours (Y up: a Z-up stage turns -90 degrees about x, as Blender and
three.js show one) with its ``metersPerUnit`` said."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

__all__ = ["INSTALL", "USD_SUFFIXES", "UsdError", "composition_notes", "is_usd", "matrix", "open_stage", "pxr",
           "pxr_message", "stage_axes"]

USD_SUFFIXES = (".usd", ".usda", ".usdc", ".usdz")
INSTALL = "USD needs Pixar's usd-core: pip install 'lighteditor[usd]' (or pip install usd-core)"
MAX_BYTES = 256 * 2**20       # as a model file


class UsdError(ValueError):
    """A USD file that cannot be read or written, or no usd-core; the message names the file."""


def is_usd(path) -> bool:
    return Path(path).suffix.lower() in USD_SUFFIXES


def pxr():
    """The ``pxr`` modules (Usd, UsdGeom, UsdLux, UsdShade, Sdf, Gf), or UsdError saying how to
    install them."""
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade
    except ImportError:
        raise UsdError(INSTALL) from None
    return Usd, UsdGeom, UsdLux, UsdShade, Sdf, Gf


def open_stage(path):
    """The composed stage of ``path``; UsdError naming the file where it is not a USD stage."""
    Usd, *_ = pxr()
    p = Path(path)
    if not p.is_file():
        raise UsdError(f"{p}: no such file" if not p.exists() else f"{p}: not a file")
    if p.stat().st_size > MAX_BYTES:
        raise UsdError(f"{p}: larger than {MAX_BYTES // 2**20} MiB")
    try:
        stage = Usd.Stage.Open(str(p), Usd.Stage.LoadAll)
    except Exception as e:  # noqa: BLE001 - pxr raises Tf errors of its own
        raise UsdError(f"{p}: not a USD stage: {pxr_message(e)}") from None
    if stage is None:
        raise UsdError(f"{p}: not a USD stage")
    return stage


def pxr_message(e: BaseException) -> str:
    """An exception's message on one line, pxr's without its C++ location ("Error in
    'pxrInternal_...::Parser' at line 48 in file .../textParserHelpers.h : "), which says where
    usd-core noticed, not what is wrong. pxr's own ``str`` fails on a message quoting bytes
    that are not UTF-8 (a corrupt .usda): then the parts that decode, or what happened."""
    try:
        text = str(e)
    except Exception:  # noqa: BLE001 - pxr's Tf.ErrorException.__str__ decoding the file's bytes
        parts = []
        for a in getattr(e, "args", ()):
            try:
                parts.append(str(getattr(a, "commentary", a)))
            except Exception:  # noqa: BLE001 - (the same, one error deep)
                pass
        text = " ".join(parts + ["(pxr's message quotes bytes that are not UTF-8 text)"])
    text = re.sub(r"Error in '[^']*' at line \d+ in file \S+ : ", "", " ".join(text.split()))
    return (text or type(e).__name__)[:300]


def matrix(m) -> np.ndarray:
    """A Gf.Matrix4d (row vectors: p' = p M) as a 4x4 float64 for column vectors (p' = M p)."""
    return np.array(m, dtype=np.float64).reshape(4, 4).T


def stage_axes(stage) -> tuple[np.ndarray, str]:
    """(4x4 from the stage's space to ours, what was said): Y up as written; Z up turned
    -90 degrees about x ((x, y, z) -> (x, z, -y)); ``metersPerUnit`` named (not applied:
    every length keeps the stage's units, the lights' falloff and the camera's with them)."""
    _, UsdGeom, *_ = pxr()
    up = str(UsdGeom.GetStageUpAxis(stage))
    mpu = float(UsdGeom.GetStageMetersPerUnit(stage))
    turn = np.eye(4)
    if up == "Z":
        turn[:3, :3] = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]
    unit = "m" if math.isclose(mpu, 1.0) else ("cm" if math.isclose(mpu, 0.01) else f"{mpu:g} m")
    if up not in ("Y", "Z"):             # (usdrecord 22.08 draws such a stage as if Z up)
        said = f"the stage's upAxis {up!r} is not Y or Z: read as Y up, USD's fallback"
    else:
        said = f"the stage is {up} up{' (turned to Y up)' if up == 'Z' else ''}"
    return turn, f"{said}, 1 unit = {unit} (metersPerUnit {mpu:g})"


def composition_notes(stage, most: int = 8) -> list[str]:
    """What USD could not compose (a reference, payload or sublayer to a missing file, a
    loop), one note each: the stage is drawn without it, as usdrecord draws it."""
    try:
        errors = list(stage.GetCompositionErrors())
    except Exception:  # noqa: BLE001 - (an older usd-core without it, or its own error)
        return []
    notes = []
    for e in errors[:most]:
        try:
            text = " ".join(str(e).split())
        except Exception:  # noqa: BLE001 - a message pxr cannot decode
            text = type(e).__name__
        notes.append(f"not composed: {text[:300]}")
    if len(errors) > most:
        notes.append(f"not composed: {len(errors) - most} more arcs")
    return notes
