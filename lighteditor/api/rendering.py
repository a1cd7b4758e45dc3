"""The public API's rendering (re-exported by ``lighteditor.api``): a preset drawn offscreen on
the process's one headless GL context (made on first use, then reused), as 8-bit images, linear
radiance or passes per light group, and PNG files of them. A Preset shows itself in Jupyter as
a rendered thumbnail."""

from __future__ import annotations

import inspect
import io
import math
import numbers
import os
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..scene.lights import Preset
from ..scene.presets import PresetError
from .presets import validate

if TYPE_CHECKING:
    import moderngl
    import numpy as np

__all__ = ["NoContextError", "RenderError", "render", "render_linear", "render_passes", "save_png"]

DEFAULT_SIZE = (1280, 720)        # pixels, as ``lighteditor render``
MAX_SIZE = 16384                  # largest width or height, pixels (as the command line)
THUMBNAIL_SIZE = (320, 180)       # Preset._repr_png_ (Jupyter), pixels


class RenderError(RuntimeError):
    """A preset the GPU cannot draw: more lights than it holds, a model that fails to load,
    a shader that fails to compile."""


class NoContextError(RenderError):
    """No headless OpenGL 3.3 context can be made on this machine (no EGL, no Mesa or GPU
    driver). Everything but rendering (files, tables, the reference, glTF) still works."""


_lock = threading.RLock()          # one GL context: one render at a time
_ctx: moderngl.Context | None = None
_shared: Any = None                # the renderer that render() and render_linear() use


def _context() -> moderngl.Context:
    """The headless GL context of this process, made on first use and then reused."""
    global _ctx
    with _lock:
        if _ctx is None:
            try:
                from ..gpu.renderer import RenderError as _GpuError
                from ..gpu.renderer import create_headless_context
            except ImportError as e:
                raise NoContextError(f"cannot load the OpenGL bindings (moderngl): {e}") from None
            try:
                _ctx = create_headless_context()
            except _GpuError as e:
                raise NoContextError(
                    f"{e}. lighteditor renders on a headless OpenGL 3.3 context: install EGL and "
                    "Mesa (e.g. apt-get install libegl1 libgl1-mesa-dri) or a GPU driver") from None
        return _ctx


def _renderer():
    global _shared
    with _lock:
        if _shared is None:
            from ..gpu.renderer import Renderer

            _shared = Renderer(_context())
        return _shared


def _check_size(size: Sequence[int]) -> tuple[int, int]:
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ValueError(f"size must be (width, height) in pixels, got {size!r}") from None
    if not all(isinstance(v, numbers.Integral) and not isinstance(v, bool) for v in (w, h)):
        raise ValueError(f"size must be two whole numbers of pixels, got {size!r}")
    w, h = int(w), int(h)
    if not (1 <= w <= MAX_SIZE and 1 <= h <= MAX_SIZE):
        raise ValueError(f"size must be between 1x1 and {MAX_SIZE}x{MAX_SIZE} pixels, got {w}x{h}")
    return w, h


def _default_samples() -> int:
    from ..gpu import renderer as _renderer_module

    return int(getattr(_renderer_module, "DEFAULT_SAMPLES", 1))


def _check_samples(samples: int | None) -> int:
    if samples is None:
        return _default_samples()
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise ValueError(f"samples must be a whole number >= 1 (samples per pixel), got {samples!r}")
    return samples


def _check_budget(budget: float | None) -> float:
    if budget is None:
        from ..gpu.culling import DEFAULT_BUDGET

        return float(DEFAULT_BUDGET)
    try:
        b = float(budget)
    except (TypeError, ValueError):
        raise ValueError(f"budget must be a number of 8-bit steps, got {budget!r}") from None
    if not (b > 0 and math.isfinite(b)):
        raise ValueError(f"budget must be > 0 steps of 8 bits, got {budget!r}")
    return b


def _accepts_samples(method) -> bool:
    try:
        params = inspect.signature(method).parameters
    except (TypeError, ValueError):
        return False
    return "samples" in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def _draw(method_name, preset: Preset, size: Sequence[int], samples: int | None,
          budget: float | None):
    validate(preset)
    wh = _check_size(size)
    n = _check_samples(samples)
    b = _check_budget(budget)
    from ..gpu.renderer import RenderError as _GpuError

    with _lock:
        r = _renderer()
        r.budget = b
        r.mark_dirty()                     # the preset may have been edited in place
        method = getattr(r, method_name) if isinstance(method_name, str) else method_name.__get__(r)
        try:
            if _accepts_samples(method):
                return method(preset, wh, samples=n)
            if n != 1:
                raise ValueError(f"samples={n}: this build renders one sample per pixel (samples=1)")
            return method(preset, wh)
        except _GpuError as e:
            raise RenderError(str(e)) from None


def render(preset: Preset, size: Sequence[int] = DEFAULT_SIZE, *, samples: int | None = None,
           budget: float | None = None) -> np.ndarray:
    """Render a preset offscreen: the same image as ``lighteditor render``.

    Parameters
    ----------
    preset : the scene; it is validated first (:class:`PresetError` names a bad field).
    size : (width, height) in pixels, 1 to 16384 each (default 1280 x 720, as the CLI).
    samples : anti-aliasing samples per pixel; None is the command line's default.
    budget : the culling error budget, in steps of 8 bits of the output encoding
        (None: 0.9, so every pixel stays within one step of the exact model).

    Returns
    -------
    (height, width, 3) uint8 array, top row first, in the preset's output encoding
    (``preset.encoding``: "srgb" or "linear"); no UI, no gizmos.

    The headless GL context is made on the first call and reused (:class:`NoContextError`
    where none can be made); :class:`RenderError` when the GPU cannot draw the preset.
    """
    return _draw("render_image", preset, size, samples, budget)


def render_linear(preset: Preset, size: Sequence[int] = DEFAULT_SIZE, *, samples: int | None = None,
                  budget: float | None = None) -> np.ndarray:
    """Render linear radiance: (height, width, 3) float32, linear RGB, not clamped nor
    encoded, top row first. Arguments and errors as :func:`render`."""
    return _draw("render_float", preset, size, samples, budget)


def render_passes(preset: Preset, size: Sequence[int] = DEFAULT_SIZE, *, samples: int | None = None,
                  budget: float | None = None) -> dict[str, np.ndarray]:
    """Linear radiance per light group, for compositing: ``{"beauty": ..., <group>: ...,
    "background": ...}``, each (height, width, 3) float32, top row first, unclamped (with
    several samples, their plain mean), the exposure not applied. A light's ``group`` names
    its group; a light without one is a group of its own named after it
    (``lighteditor.scene.groups``). The beauty is the sum of the others (to float32
    rounding) and within the culling budget of the whole scene; each group within it of
    the scene of only that group's lights. Arguments and errors as :func:`render`."""
    from ..gpu.light_groups import render_passes as _passes

    return _draw(_passes, preset, size, samples, budget)


def save_png(image: np.ndarray, path: str | os.PathLike[str]) -> Path:
    """Write an (height, width, 3) uint8 image (what :func:`render` returns) as PNG,
    atomically; returns the path. OSError names a missing folder."""
    import numpy as np

    from ..io.images import save_png as _save_png

    a = np.asarray(image)
    if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"image must be (height, width, 3) uint8, got {a.shape} {a.dtype}")
    return _save_png(np.ascontiguousarray(a), path)


def _png_bytes(image: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="PNG")
    return buf.getvalue()


def _preset_repr_png(self: Preset) -> bytes | None:
    """A rendered thumbnail (320 x 180) for Jupyter; None (text repr) when it cannot render."""
    try:
        return _png_bytes(render(self, THUMBNAIL_SIZE))
    except (PresetError, RenderError, ValueError):
        return None


if "_repr_png_" not in Preset.__dict__:     # Jupyter shows a Preset as its thumbnail
    Preset._repr_png_ = _preset_repr_png    # type: ignore[attr-defined]
