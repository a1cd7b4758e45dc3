"""The public Python API, re-exported by the package: use it as ``import lighteditor``.

Everything here is a thin, documented layer over the package's internal modules (the
same code the command line and the editor run); only the names in ``__all__`` are
public. Heavy modules (numpy, moderngl, pygltflib) are imported on first use, so
``import lighteditor`` stays cheap.

Units and spaces, everywhere: colours are linear RGB (not sRGB; see
:func:`srgb_to_linear`), positions are world units, directions are world-space vectors
of any non-zero length (the way the light travels), cone angles are FULL opening angles
in degrees, the camera's field of view is vertical in degrees, images are (height,
width, 3) arrays with the top row first.

May import: ``scene``, ``io``, ``gpu``, ``reference`` and ``placement`` (mostly inside
functions); never ``editor``, ``bench`` or ``cli``. ``gltf`` holds the glTF doors.
"""

from __future__ import annotations

import inspect
import io
import math
import numbers
import os
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..io import preset_files as _files
from ..scene import presets as _presets
from ..scene.attenuation import OGRE_TABLE, OgreRow, match_row, row_for_distance
from ..scene.colour import KELVIN_MAX, KELVIN_MIN, kelvin_to_linear_srgb, to_linear3, to_srgb3
from ..scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    Light,
    Material,
    PointLight,
    Preset,
    SpotLight,
)
from ..scene.presets import PresetError
from .gltf import GltfImportWarning, export_gltf, import_gltf, open_gltf  # glTF doors: api/gltf.py
from .usd import UsdImportWarning, export_usd, import_usd, open_usd  # USD doors: api/usd.py
from ..footprints import Audit, LightFootprint  # which lights matter: lighteditor/footprints/

if TYPE_CHECKING:
    import moderngl
    import numpy as np

__all__ = [
    # presets
    "load", "loads", "save", "dumps", "validate", "PresetError", "shipped_preset", "shipped_presets",
    # the data
    "Preset", "AmbientLight", "DirectionalLight", "PointLight", "SpotLight", "Attenuation",
    "Material", "Camera", "Light",
    # images
    "render", "render_linear", "render_passes", "render_reference", "compare", "save_png", "Reference", "Comparison",
    "RenderError", "NoContextError",
    # tables and conversions
    "OGRE_TABLE", "OgreRow", "ogre_row", "ogre_match", "kelvin_to_rgb", "KELVIN_MIN", "KELVIN_MAX",
    "srgb_to_linear", "linear_to_srgb",
    # glTF
    "import_gltf", "export_gltf", "open_gltf", "GltfImportWarning",
    "import_usd", "export_usd", "open_usd", "UsdImportWarning",
    # placing lights by their effect
    "place_light",
    # which lights matter
    "audit", "Audit", "LightFootprint",
]

DEFAULT_SIZE = (1280, 720)        # pixels, as ``lighteditor render``
MAX_SIZE = 16384                  # largest width or height, pixels (as the command line)
THUMBNAIL_SIZE = (320, 180)       # Preset._repr_png_ (Jupyter), pixels


# ---- presets --------------------------------------------------------------------------------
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


# ---- rendering ------------------------------------------------------------------------------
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


# ---- the float64 reference and comparisons --------------------------------------------------
@dataclass(frozen=True, eq=False)
class Reference:
    """The float64 reference of a preset: the exact lighting model ray-cast at pixel centres.

    ``linear`` (H, W, 3) float64 linear radiance (the background where no surface is hit;
    with several samples per pixel, the mean of the clamped radiance of the samples);
    ``image`` (H, W, 3) uint8 in the preset's output encoding, as :func:`render` returns;
    ``reliable`` (H, W) bool: pixels away from silhouettes, shadow boundaries and hard spot
    edges, where a rendered pixel must agree (elsewhere a sample may fall either side).
    """

    linear: np.ndarray
    image: np.ndarray
    reliable: np.ndarray


def render_reference(preset: Preset, size: Sequence[int] = DEFAULT_SIZE, *,
                     samples: int | None = None, progress: bool = False) -> Reference:
    """The float64 reference image of a preset, to check :func:`render` against
    (:func:`compare`). ``size`` is (width, height) in pixels; ``samples`` per pixel as
    :func:`render` (None: the same default), at the renderer's sample positions, so that
    ``compare(render(p, size), render_reference(p, size))`` compares like with like.
    ``progress``: a bar on stderr while it works, once it has taken 2 s (thousands of
    lights take a while: lighteditor/reference/blocked.py)."""
    import numpy as np

    from .. import reference as _ref
    from ..io.progress import ProgressBar

    validate(preset)
    w, h = _check_size(size)
    n = _check_samples(samples)
    out = _ref.render_scene(preset, w, h, samples=n,
                            progress=ProgressBar(f"reference of {preset.name}") if progress else None)
    return Reference(linear=np.asarray(out.linear, dtype=np.float64),
                     image=np.asarray(out.image8, dtype=np.uint8),
                     reliable=np.asarray(out.reliable, dtype=bool))


@dataclass(frozen=True)
class Comparison:
    """How far two 8-bit images are apart.

    ``max_error``: the largest difference of any channel, in codes (steps of 8 bits), over
    the compared pixels (the reference's reliable ones when a :class:`Reference` is given);
    ``psnr``: peak signal-to-noise ratio in dB over all pixels (inf when identical);
    ``pixels``: how many pixels ``max_error`` covers.
    """

    max_error: int
    psnr: float
    pixels: int

    def __str__(self) -> str:
        return f"max error {self.max_error} codes over {self.pixels} pixels, PSNR {self.psnr:.2f} dB"


def audit(preset: Preset, size: Sequence[int] = (640, 360)) -> Audit:
    """Every light's visible footprint in the preset's view at ``size`` (width, height):
    the pixels where removing that light alone moves the 8-bit output by half a step or more
    (any channel, after the exposure and the encoding), the largest move in steps, and why a
    light moves nothing (disabled, zero intensity, out of view, facing away, below half a
    step). ``Audit.visible_per_pixel``: how many lights visibly change each pixel (docs/audit.md)."""
    from ..footprints import audit as run

    validate(preset)
    return run(_renderer(), preset, _check_size(size))


def compare(a: np.ndarray | Reference, b: np.ndarray | Reference) -> Comparison:
    """Compare two images of the same size: each an (H, W, 3) uint8 array (:func:`render`)
    or a :class:`Reference` (:func:`render_reference`; then only its reliable pixels count
    towards ``max_error``, and the renderer is built to stay within 1 code of the
    reference there at the default budget)."""
    import numpy as np

    def unpack(x, name):
        if isinstance(x, Reference):
            return x.image, x.reliable
        arr = np.asarray(x)
        if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 3:
            raise ValueError(f"{name} must be a (height, width, 3) uint8 image or a Reference, "
                             f"got {arr.shape} {arr.dtype}")
        return arr, None

    ia, ma = unpack(a, "a")
    ib, mb = unpack(b, "b")
    if ia.shape != ib.shape:
        raise ValueError(f"images differ in size: {ia.shape[1]}x{ia.shape[0]} and "
                         f"{ib.shape[1]}x{ib.shape[0]}")
    mask = np.ones(ia.shape[:2], dtype=bool)
    for m in (ma, mb):
        if m is not None:
            mask &= m
    diff = np.abs(ia.astype(np.int16) - ib.astype(np.int16)).max(axis=2)
    max_error = int(diff[mask].max()) if mask.any() else 0
    mse = float(np.mean((ia.astype(np.float64) - ib.astype(np.float64)) ** 2))
    psnr = float("inf") if mse == 0 else float(10.0 * np.log10(255.0 ** 2 / mse))
    return Comparison(max_error=max_error, psnr=psnr, pixels=int(mask.sum()))


# ---- the Ogre table and colours ---------------------------------------------------------------
def ogre_row(distance: int) -> OgreRow:
    """The Ogre3D attenuation row for a nominal range in world units (7, 13, 20, 32, 50, 65,
    100, 160, 200, 325, 600 or 3250); KeyError names the valid ones.
    ``Attenuation.ogre(distance)`` makes a light's attenuation from it."""
    return row_for_distance(distance)


def ogre_match(attenuation: Attenuation | Sequence[float]) -> OgreRow | None:
    """The Ogre row with exactly these coefficients (an :class:`Attenuation` or
    (constant, linear, quadratic)), or None when they match no row ("custom")."""
    if isinstance(attenuation, Attenuation):
        c, lin, q = attenuation.constant, attenuation.linear, attenuation.quadratic
    else:
        c, lin, q = (float(v) for v in attenuation)
    return match_row(c, lin, q)


def kelvin_to_rgb(kelvin: float) -> tuple[float, float, float]:
    """Linear sRGB colour of a black body at ``kelvin`` (1000 K to 40000 K), largest
    component 1: Planck's law integrated against the CIE 1931 observer. Set a light's
    ``color`` to it (and ``temperature_k`` to ``kelvin`` to remember where it came from)."""
    return kelvin_to_linear_srgb(float(kelvin))


def srgb_to_linear(rgb: Sequence[float]) -> tuple[float, float, float]:
    """An sRGB-encoded colour (what colour pickers show, components in [0, 1]) as the linear
    RGB the lights and material store."""
    return to_linear3(rgb)


def linear_to_srgb(rgb: Sequence[float]) -> tuple[float, float, float]:
    """A linear RGB colour as sRGB-encoded components in [0, 1] (clamped)."""
    r, g, b = to_srgb3(rgb)
    return (r, g, b)


def place_light(preset: Preset, index: int, mode: str, at, size: tuple[int, int]) -> Preset:
    """A new preset with light ``index`` placed by its effect at pixel ``at`` of an image of
    ``size`` from the preset's camera: ``mode`` "target", "specular", "diffuse" or "shadow"
    (``at`` = (occluder pixel, shadow pixel)); docs/api.md, lighteditor/placement/tools.py."""
    from ..placement.tools import place_light as _place

    return _place(preset, index, mode, at, size)
