"""A preset's view transform resolved in its OCIO config: ``output.view`` (a view of the
display, or "standard": our own clip and sRGB encoding, no OCIO), ``output.look`` (applied
as the view's look override, OCIO's LegacyViewingPipeline, as Blender applies its looks) and
``output.display`` (the config's default display where empty). The input is our radiance
times 2^exposure_ev (scene-linear, linear sRGB primaries); the output the display's encoded
values, which the 8-bit image rounds."""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .config import ConfigSource, ViewError, input_space, load_config, source_of, user_config

STANDARD = "standard"


@dataclass(frozen=True)
class ViewSpec:
    """What a preset asks for: the view, its look ("" none), display ("" the default) and
    config (``output.config``), and the folder relative paths start from."""

    view: str = STANDARD
    look: str = ""
    display: str = ""
    config: str = ""
    base_dir: Path | None = None

    @property
    def standard(self) -> bool:
        return self.view == STANDARD

    def label(self) -> str:
        return self.view + (f" / {self.look}" if self.look else "")


def spec_of(preset) -> ViewSpec:
    """The view transform ``preset`` asks for."""
    return ViewSpec(getattr(preset, "view", STANDARD), getattr(preset, "look", ""),
                    getattr(preset, "display", ""), getattr(preset, "color_config", ""),
                    getattr(preset, "base_dir", None))


class View:
    """A resolved view: its OCIO processor (``processor``), applied on the CPU by ``apply``;
    ``key`` identifies it (config, display, view, look) for caches of its GPU program."""

    def __init__(self, spec: ViewSpec, source: ConfigSource, processor, display: str, space: str):
        self.spec = spec
        self.source = source
        self.processor = processor
        self.display = display
        self.space = space
        self.key = (source.kind, source.where, display, spec.view, spec.look)
        self._cpu = processor.getDefaultCPUProcessor()

    def describe(self) -> str:
        return f"view {self.spec.label()} on {self.display}, {self.source.label}"

    def apply(self, linear: np.ndarray) -> np.ndarray:
        """The view of ``linear`` ((..., 3) scene-linear, exposure applied; finite and >= 0,
        else ValueError): the display's values, clamped to [0, 1] (float64). OCIO's CPU
        processor, in float32 as OCIO computes."""
        a = np.asarray(linear, dtype=np.float64)
        if a.shape[-1:] != (3,):
            raise ValueError(f"a view transform takes (..., 3) colours, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("a view transform takes finite radiance (NaN or infinity given)")
        if a.size and a.min() < 0.0:
            raise ValueError(f"a view transform takes radiance >= 0 ({a.min():g} given)")
        flat = np.ascontiguousarray(a.reshape(-1, 3), dtype=np.float32).copy()
        if flat.size:
            self._cpu.applyRGB(flat)
        return np.clip(flat.astype(np.float64), 0.0, 1.0).reshape(a.shape)

    def black_step(self) -> float:
        """The smallest grey radiance (exposure applied) whose view is one 8-bit code away from
        black's, by bisection in log2 between 2^-30 and 2^10 (the view's counterpart of
        scene/attenuation.py's one_step_linear: where a light's reach ends)."""
        if getattr(self, "_black_step", None) is None:
            black = self.apply(np.zeros((1, 3)))[0]
            lo, hi = -30.0, 10.0
            for _ in range(48):
                mid = 0.5 * (lo + hi)
                moved = np.abs(self.apply(np.full((1, 3), 2.0 ** mid))[0] - black).max() * 255.0
                lo, hi = (mid, hi) if moved < 1.0 else (lo, mid)
            self._black_step = 2.0 ** hi
        return self._black_step

    def gpu_shader(self, function: str = "ocio_view", prefix: str = "ocio_"):
        """OCIO's GLSL for this view (GLSL 4.0, no 1D textures) as its GpuShaderDesc: the
        text defines ``vec4 function(vec4)`` and the samplers its textures fill."""
        import PyOpenColorIO as OCIO
        desc = OCIO.GpuShaderDesc.CreateShaderDesc(language=OCIO.GPU_LANGUAGE_GLSL_4_0, functionName=function,
                                                   resourcePrefix=prefix)
        desc.setAllowTexture1D(False)
        self.processor.getDefaultGPUProcessor().extractGpuShaderInfo(desc)
        return desc


def resolve(spec: ViewSpec) -> View | None:
    """``spec`` in its config (None for "standard"); ViewError naming the field otherwise:
    a config that is missing or broken, a display, view or look it does not have."""
    if spec.standard:
        return None
    import PyOpenColorIO as OCIO
    source = source_of(spec.config, spec.base_dir)
    cfg = load_config(source)
    displays = list(cfg.getDisplays())
    display = spec.display or cfg.getDefaultDisplay()
    if display not in displays:
        raise ViewError(f"output.display: {display!r} is not a display of {source.label} "
                        f"(it has {', '.join(displays)})")
    views = list(cfg.getViews(display))
    if spec.view not in views:
        raise ViewError(f"output.view: {spec.view!r} is not a view of {display!r} in {source.label} "
                        f"(it has {', '.join(views)}; or \"standard\")")
    looks = [lk.getName() for lk in cfg.getLooks()]
    if spec.look and spec.look not in looks:
        raise ViewError(f"output.look: {spec.look!r} is not a look of {source.label}"
                        + (f" (it has {', '.join(looks)})" if looks else " (it has none)"))
    space = input_space(cfg)
    pipe = OCIO.LegacyViewingPipeline()
    pipe.setDisplayViewTransform(OCIO.DisplayViewTransform(src=space, display=display, view=spec.view))
    if spec.look:
        pipe.setLooksOverrideEnabled(True)
        pipe.setLooksOverride(spec.look)
    try:
        processor = pipe.getProcessor(cfg)
    except Exception as e:
        raise ViewError(f"output.view: {spec.label()} in {source.label}: {str(e).strip().splitlines()[0]}") from None
    return View(spec, source, processor, display, space)


def resolved(spec: ViewSpec) -> View | None:
    """:func:`resolve`, kept per spec (and what a default config means now) for what asks every
    frame (the gizmos' reach); None also where the view cannot be applied (it is drawn as
    standard then)."""
    return _resolved(spec, user_config(), os.environ.get("OCIO"))


@lru_cache(maxsize=16)
def _resolved(spec: ViewSpec, user: str, env: str | None) -> View | None:
    try:
        return resolve(spec)
    except ViewError:
        return None


def view_choices(config: str = "", base_dir: Path | None = None, display: str = "") -> tuple[list[str], list[str], str]:
    """(views, looks, display) a config offers for the panel: "standard" first, then the
    display's views; ViewError where the config does not load."""
    source = source_of(config, base_dir)
    cfg = load_config(source)
    display = display or cfg.getDefaultDisplay()
    views = list(cfg.getViews(display)) if display in cfg.getDisplays() else []
    return [STANDARD, *views], [lk.getName() for lk in cfg.getLooks()], display
