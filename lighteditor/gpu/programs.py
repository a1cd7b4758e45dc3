"""Shader programs: GLSL source from ``shaders/`` with its ``#include``s resolved and
``#define``s added, compiled into vertex and fragment stages of one file, and the uniform
setters every pass uses (uniforms the compiler optimised out are skipped)."""

from __future__ import annotations

import re

import moderngl
import numpy as np

from ..io.models import TEXEL_SHIFT, TEXEL_WIDTH
from ..io.resources import data_dir
from ..scene.builtin import MODEL_ID
from .context import RenderError

__all__ = ["BVH_BUFFERS", "BVH_TEXTURES", "PHONG_FLAGS", "TEX_SHIFT", "TEX_WIDTH", "make_program",
           "phong_program", "set_bytes", "set_uniform", "shader_source", "write_matrix"]

TEX_SHIFT = 10
TEX_WIDTH = 1 << TEX_SHIFT        # row length of the light-list textures

BVH_TEXTURES, BVH_BUFFERS = 1, 2  # MODEL_BVH: how the model's hierarchy reaches the shader

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.M)

# phong.glsl's switches, in the order of a program key after its three light capacities
PHONG_FLAGS = ("CULLED", "WINDOWED", "HEATMAP", "SHADOWS", "MODEL_BVH", "IMPOSTOR", "GBUFFER",
               "LIGHT_TEXTURES", "VERTEX_KD", "SHADOW_PASS", "NORMAL_MAP", "SURFACE_TEX",
               "ALPHA_MASK", "ALPHA_BLEND", "ENCODE_OUT", "IES", "AREA_CAP", "AREA_KINDS", "AREA_SPEC")


def shader_source(name: str, defines: dict[str, int] | None = None, inject: str = "") -> str:
    """Read ``shaders/name``, resolve ``#include "..."`` and add ``#define``s after #version;
    ``inject`` (generated GLSL: OCIO's view function) replaces the line ``#pragma inject``."""
    root = data_dir("shaders")

    def expand(path, seen: tuple[str, ...]) -> str:
        if path in seen:
            raise RenderError(f"shader include cycle: {' -> '.join(seen + (path,))}")
        text = (root / path).read_text(encoding="utf-8")
        return _INCLUDE.sub(lambda m: expand(m.group(1), seen + (path,)), text)

    src = expand(name, ())
    if inject:
        src = src.replace("#pragma inject\n", inject.rstrip("\n") + "\n", 1)
    lines = src.split("\n", 1)
    if (defines or {}).get("MODEL_BVH") == BVH_BUFFERS:   # shader storage buffers: GLSL 4.30
        lines[0] = lines[0].replace("#version 330", "#version 430")
    if inject:                                            # OCIO writes GLSL 4.0
        lines[0] = lines[0].replace("#version 330", "#version 400")
    defs = "".join(f"#define {k} {v}\n" for k, v in (defines or {}).items())
    return lines[0] + "\n" + defs + (lines[1] if len(lines) > 1 else "")


def make_program(ctx: moderngl.Context, name: str, defines: dict[str, int] | None = None, inject: str = ""):
    src = shader_source(name, defines, inject)
    d = dict(defines or {})
    try:
        return ctx.program(
            vertex_shader=src.replace("\n", "\n#define VERTEX_SHADER 1\n", 1),
            fragment_shader=src.replace("\n", "\n#define FRAGMENT_SHADER 1\n", 1),
        )
    except moderngl.Error as e:
        raise RenderError(f"shader {name} {d} failed to compile: {e}") from None


def phong_program(ctx: moderngl.Context, key: tuple[int, ...]) -> moderngl.Program:
    """phong.glsl for a program key: (directional, point, spot capacities, *PHONG_FLAGS; the
    area lights' capacity and their shapes, AREA_KINDS, the last flags), its light blocks bound to 0, 1, 2, 3."""
    defines = {"DIR_CAP": key[0], "POINT_CAP": key[1], "SPOT_CAP": key[2]}
    defines.update(zip(PHONG_FLAGS, key[3:]))
    shadow_pass = defines.pop("SHADOW_PASS")     # gpu/shadow_cache.py: 1 shade from bits, 2 ids, 3 rays
    defines.update({"SHADOW_BITS": int(shadow_pass == 1), "ID_PASS": int(shadow_pass == 2),
                    "VIS_PASS": int(shadow_pass == 3)})
    defines.update({"MODEL_ID": MODEL_ID, "TEX_WIDTH": TEX_WIDTH, "TEX_SHIFT": TEX_SHIFT,
                    "TEXEL_WIDTH": TEXEL_WIDTH, "TEXEL_SHIFT": TEXEL_SHIFT})
    prog = make_program(ctx, "phong.glsl", defines)
    defines.setdefault("AREA_CAP", 0)
    defines.setdefault("AREA_KINDS", 0)
    defines.setdefault("AREA_SPEC", 1)
    for binding, block in enumerate(("DirBlock", "PointBlock", "SpotBlock", "AreaBlock")):
        if block in prog:
            prog[block].binding = binding
    return prog


def set_uniform(prog: moderngl.Program, name: str, value) -> None:
    """Set a uniform the compiler may have optimised out (e.g. u_ks with no direct lights)."""
    if name in prog:
        prog[name].value = value


def set_bytes(prog: moderngl.Program, name: str, data: bytes) -> None:
    if name in prog:
        prog[name].write(data)


def write_matrix(prog: moderngl.Program, name: str, matrix: np.ndarray) -> None:
    """Write a float64 matrix (pyrr layout) as float32, if the uniform is active."""
    if name in prog:
        prog[name].write(np.ascontiguousarray(matrix, dtype="f4").tobytes())
