"""The view transform on the GPU: OCIO's own GLSL for the preset's view (color/view.py),
compiled into the encode pass (shaders/encode.glsl, VIEW) with the textures it samples
(OCIO's 1D LUTs as 2D textures, its 3D LUTs), baked once per view and kept until the view
changes. "standard" needs none of this: the pass clamps and encodes sRGB itself.

A view that cannot be resolved (a missing or broken config, a view the config lacks) is
drawn as standard, and ``note`` says why in one line (the editor's status, the CLI's
stderr)."""

from __future__ import annotations

import os

import moderngl
import numpy as np

from ..color import View, ViewError, resolve, spec_of
from ..color.config import user_config
from .context import activate

__all__ = ["ViewStage", "ViewTextures"]

FIRST_UNIT = 1          # unit 0 is the radiance the encode pass reads


class ViewTextures:
    """The GLSL text of one view and its textures, bound to units FIRST_UNIT.. by ``bind``."""

    def __init__(self, ctx: moderngl.Context, view: View) -> None:
        import PyOpenColorIO as OCIO
        desc = view.gpu_shader()
        self.view = view
        activate(ctx)               # its textures in ctx, not in whichever context is current
        self.text = desc.getShaderText()
        self._textures: list[tuple[str, moderngl.Texture]] = []
        for t in desc.getTextures():
            values = np.ascontiguousarray(t.getValues(), dtype=np.float32)
            comps = 1 if t.channel == OCIO.GpuShaderDesc.TEXTURE_RED_CHANNEL else 3
            tex = ctx.texture((t.width, t.height), comps, values.tobytes(), dtype="f4")
            self._filter(tex, t.interpolation)
            tex.repeat_x = tex.repeat_y = False
            self._textures.append((t.samplerName, tex))
        for t in desc.get3DTextures():
            values = np.ascontiguousarray(t.getValues(), dtype=np.float32)
            n = t.edgeLen
            tex = ctx.texture3d((n, n, n), 3, values.tobytes(), dtype="f4")
            self._filter(tex, t.interpolation)
            tex.repeat_x = tex.repeat_y = tex.repeat_z = False
            self._textures.append((t.samplerName, tex))
        if list(desc.getUniforms()):
            self.release()
            raise ViewError(f"output.view: {view.spec.label()}: OCIO asks for dynamic uniforms, which the encode "
                            "pass does not set")

    @staticmethod
    def _filter(tex, interpolation) -> None:
        import PyOpenColorIO as OCIO
        nearest = interpolation == OCIO.INTERP_NEAREST
        f = moderngl.NEAREST if nearest else moderngl.LINEAR
        tex.filter = (f, f)

    def bind(self, prog: moderngl.Program) -> None:
        for k, (name, tex) in enumerate(self._textures):
            tex.use(FIRST_UNIT + k)
            if name in prog:
                prog[name].value = FIRST_UNIT + k

    def release(self) -> None:
        for _, tex in self._textures:
            tex.release()
        self._textures = []


class ViewStage:
    """The view the renderer draws through now (``use`` per frame: cheap when it has not
    changed); ``textures`` its GPU side (None: standard), ``note`` why a view asked for
    is drawn as standard ("" when it is not)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._spec = None
        self.view: View | None = None
        self.textures: ViewTextures | None = None
        self.note = ""

    def use(self, preset) -> View | None:
        spec = (spec_of(preset), user_config(), os.environ.get("OCIO"))   # what "" means may change
        if spec == self._spec:
            return self.view
        self._spec = spec
        if self.textures is not None:
            self.textures.release()
        self.view, self.textures, self.note = None, None, ""
        try:
            view = resolve(spec[0])
            if view is not None:
                self.textures = ViewTextures(self.ctx, view)
                self.view = view
        except ViewError as e:
            self.note = f"{e}; drawn as standard"
        return self.view
