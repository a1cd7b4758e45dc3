"""OpenEXR output through the official bindings (``OpenEXR`` 3.x): linear radiance as
float32 (or half) RGB, one part. Light-group passes are layers of that part, named as
compositors read them: the beauty as plain ``R``, ``G``, ``B``, a group ``key`` as
``key.R``, ``key.G``, ``key.B`` (Nuke, Blender, Natron split layers at the last dot).
One multi-layer part rather than a multi-part file: every EXR reader back to OpenEXR
1.x (and Blender's "MultiLayer" image) reads it, and all layers share one size. Encoded
in memory, then written atomically (io/writes.py): a failed write leaves the old file as
it was."""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from .writes import WriteError, atomic_write

EXTENSIONS = (".png", ".exr")     # what `render -o` writes, by the name's extension


class ExrError(ValueError):
    """Layers that cannot be written as an EXR; the message says which."""


def channels(layers: dict[str, np.ndarray], beauty: str = "beauty", half: bool = False) -> dict[str, np.ndarray]:
    """EXR channel name -> (H, W) array: the ``beauty`` layer as R, G, B, every other as
    ``<name>.R`` ... (float32, or float16 with ``half``; rows top first, as EXR's)."""
    out = {}
    dtype = np.float16 if half else np.float32
    for name, image in layers.items():
        a = np.asarray(image)
        if a.ndim != 3 or a.shape[2] != 3:
            raise ExrError(f"layer {name!r}: must be (height, width, 3), got {a.shape}")
        prefix = "" if name == beauty else f"{name}."
        for k, c in enumerate("RGB"):
            out[prefix + c] = np.ascontiguousarray(a[..., k], dtype=dtype)
    return out


def exr_attributes(preset, samples: int, passes: list[str] | None) -> dict:
    """The header of our EXRs: what was rendered, and that the exposure is not applied."""
    c = preset.camera
    attrs = {
        "lighteditorPreset": preset.name,
        "lighteditorCamera": (f"position {list(c.position)} target {list(c.target)} up {list(c.up)} "
                              f"fov_y_deg {c.fov_y_deg:g} near {c.near:g} far {c.far:g}"),
        "lighteditorSamples": int(samples),
        "lighteditorExposureEV": float(preset.exposure_ev),
        "comments": (f"linear scene radiance (linear sRGB primaries), unclamped; exposure_ev "
                     f"{preset.exposure_ev:g} recorded, not applied"),
    }
    if getattr(preset, "view", "standard") != "standard":   # recorded, not applied: the EXR stays scene-linear
        attrs["lighteditorView"] = "; ".join(f"{k} {v}" for k, v in (
            ("view", preset.view), ("look", preset.look), ("display", preset.display),
            ("config", preset.color_config)) if v)
        attrs["comments"] += f"; view transform {preset.view!r} recorded, not applied"
    if passes:
        attrs["lighteditorLayers"] = "beauty: R, G, B; " + ", ".join(passes) + " (they add up to the beauty)"
    return attrs


def save_exr(path: str | os.PathLike, layers: dict[str, np.ndarray], *, half: bool = False,
             attributes: dict[str, str | float | int] | None = None, beauty: str = "beauty") -> Path:
    """Write ``layers`` (name -> (H, W, 3) linear radiance) as one EXR part, ZIP
    compressed, with ``attributes`` added to the header (strings, floats, ints).
    WriteError (an OSError naming the file) when it cannot be written."""
    import OpenEXR

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    for k, v in (attributes or {}).items():
        header[k] = v
    data = channels(layers, beauty, half)
    buf = io.BytesIO()
    try:
        OpenEXR.File(header, data).write(buf)          # the bindings write to a file object too
    except Exception as e:  # noqa: BLE001 - the bindings raise RuntimeError or their own
        raise WriteError(path, f"OpenEXR could not write it: {e}") from None
    atomic_write(path, buf.getvalue())
    return Path(path)
