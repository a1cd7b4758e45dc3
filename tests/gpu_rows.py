"""Running a GLSL function over rows of inputs on the GPU, in float32: a fragment shader whose
pixel i reads texel column i of an input texture (one row per input vector) and writes its
results to one row per colour target. What the shader tests of area.glsl's pieces share
(test_shininess_bracket, test_area_certified)."""

from __future__ import annotations

import re

import moderngl
import numpy as np

FULL_SCREEN_VS = ("#version 330\nvoid main() { vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);"
                  " gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }")


def glsl_function(src: str, name: str) -> str:
    """The GLSL text of function ``name`` in ``src`` (its definition, to its closing brace at column 0)."""
    m = re.search(rf"^\w+ {name}\([^;]*?\{{.*?^\}}\n", src, re.DOTALL | re.MULTILINE)
    assert m, name
    return m.group(0)


def program(ctx: moderngl.Context, fragment_shader: str) -> moderngl.Program:
    return ctx.program(vertex_shader=FULL_SCREEN_VS, fragment_shader=fragment_shader)


def run_rows(ctx: moderngl.Context, prog: moderngl.Program, rows: np.ndarray, outputs: int = 1,
             sampler: str = "u_in", **uniforms) -> list[np.ndarray]:
    """Draw ``prog`` over ``rows`` ((k, n, 4): k input rows of n texels, bound as ``sampler``),
    its uniforms set from ``uniforms`` (bytes are written; anything else is a value); the
    ``outputs`` colour targets read back, each (n, 4) float64."""
    k, n, _ = rows.shape
    tex = ctx.texture((n, k), 4, np.ascontiguousarray(rows, np.float32).tobytes(), dtype="f4")
    outs = [ctx.texture((n, 1), 4, dtype="f4") for _ in range(outputs)]
    fbo = ctx.framebuffer(color_attachments=outs)
    vao = ctx.vertex_array(prog, [])
    try:
        fbo.use()
        fbo.viewport = (0, 0, n, 1)
        ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST)
        tex.use(0)
        prog[sampler].value = 0
        for name, value in uniforms.items():
            if isinstance(value, bytes):
                prog[name].write(value)
            else:
                prog[name].value = value
        vao.render(moderngl.TRIANGLES, vertices=3)
        return [np.frombuffer(o.read(), np.float32).reshape(n, 4).astype(np.float64) for o in outs]
    finally:
        for obj in (vao, fbo, tex, *outs):
            obj.release()
