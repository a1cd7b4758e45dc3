"""The full-screen passes after the Phong pass and their targets: accumulating clamped
jittered samples (anti-aliasing) into a float target, and encoding linear radiance into
8 bits (sRGB or linear) in an RGBA8 target or the window; reading an RGBA8 target back."""

from __future__ import annotations

import moderngl
import numpy as np

from .context import activate
from .programs import make_program

__all__ = ["FullScreenPasses", "float_texture", "read_rgb8"]


def float_texture(ctx: moderngl.Context, size: tuple[int, int]) -> moderngl.Texture:
    """An RGBA32F target read texel by texel (nearest)."""
    tex = ctx.texture(size, 4, dtype="f4")
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return tex


def read_rgb8(fbo: moderngl.Framebuffer) -> np.ndarray:
    """(H, W, 3) uint8 of an RGBA8 framebuffer, top row first."""
    w, h = fbo.size
    data = fbo.read(components=3, alignment=1)
    return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()


def read_float(tex: moderngl.Texture) -> np.ndarray:
    """(H, W, 4) float32 of an RGBA32F texture, top row first (a view of the bytes read)."""
    w, h = tex.size
    return np.frombuffer(tex.read(), np.float32).reshape(h, w, 4)[::-1]


def _release(fbo: moderngl.Framebuffer) -> None:
    for a in fbo.color_attachments:
        a.release()
    fbo.release()


class FullScreenPasses:
    """encode.glsl and accumulate.glsl with the accumulation and offscreen targets."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._encoders: dict[tuple[int, int, int], tuple[moderngl.Program, moderngl.VertexArray]] = {}
        self._accumulate = make_program(ctx, "accumulate.glsl")
        self._accumulate_vao = ctx.vertex_array(self._accumulate, [])
        self._accum: tuple[moderngl.Texture, moderngl.Framebuffer] | None = None
        self._out: moderngl.Framebuffer | None = None

    def accumulate(self, tex: moderngl.Texture, clear: bool, clamp_max: float = 1.0) -> moderngl.Texture:
        """Add ``clamp(tex, 0, clamp_max)`` into the accumulation target (cleared first with
        ``clear``); returns the target (its sum)."""
        activate(self.ctx)            # (another context may be current: ours, not it, gets the objects)
        acc_tex, acc_fbo = self._accum_target(tex.size)
        acc_fbo.use()
        if clear:
            acc_fbo.clear(0.0, 0.0, 0.0, 0.0)
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        tex.use(0)
        self._accumulate["u_radiance"].value = 0
        self._accumulate["u_clamp_max"].value = float(clamp_max)
        self._accumulate_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.disable(moderngl.BLEND)
        return acc_tex

    def _accum_target(self, size: tuple[int, int]):
        if self._accum is None or self._accum[0].size != size:
            if self._accum is not None:
                for obj in self._accum:
                    obj.release()
            tex = float_texture(self.ctx, size)
            self._accum = (tex, self.ctx.framebuffer(color_attachments=[tex]))
        return self._accum

    @property
    def owned_target(self) -> moderngl.Framebuffer | None:
        """The offscreen target (only this module draws into it)."""
        return self._out

    def encode(self, tex: moderngl.Texture, scale: float, fbo: moderngl.Framebuffer, encoding: str,
               viewport: tuple[int, int, int, int] | None = None, clipping: bool = False,
               rect: tuple[int, int, int, int] | None = None, view=None) -> None:
        """``tex`` times ``scale`` (the exposure's 2^EV over the passes summed), clamped and
        encoded, into ``fbo`` (whole, or the viewport); a ``tex`` smaller than the viewport
        (reduced resolution) is upscaled bilinearly. ``clipping`` marks the pixels whose
        8-bit value clips in magenta and black stripes. ``rect``: only that part of the image
        (the rest of ``fbo`` holds its encoding already). ``view``: a view transform's GPU side
        (gpu/view_transform.ViewTextures) instead of the clamp and ``encoding``."""
        activate(self.ctx)            # (another context may be current: ours, not it, gets the objects)
        fbo.use()
        vp = viewport or (0, 0, tex.size[0], tex.size[1])
        fbo.viewport = vp
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        upscale = tuple(tex.size) != (vp[2], vp[3])
        prog, vao = self._encoder(int(upscale), int(bool(clipping)), int(encoding == "srgb"), view=view)
        prog["u_scale"].value = float(scale)
        if view is not None:
            view.bind(prog)
        if upscale:
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            prog["u_upscale"].value = (float(vp[2]), float(vp[3]))
        tex.use(0)
        prog["u_radiance"].value = 0
        if "u_offset" in prog:
            prog["u_offset"].value = (vp[0], vp[1])
        if rect is not None:                      # only there (x, y, w, h of the image)
            self.ctx.scissor = (vp[0] + rect[0], vp[1] + rect[1], rect[2], rect[3])
        try:
            vao.render(moderngl.TRIANGLES, vertices=3)
        finally:
            self.ctx.scissor = None
        if upscale:
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)

    def _encoder(self, upscale: int, clipping: int, srgb: int, passthrough: int = 0, view=None):
        key = (upscale, clipping, srgb, passthrough, None if view is None else view.view.key)
        if key not in self._encoders:
            prog = make_program(self.ctx, "encode.glsl", {"UPSCALE": upscale, "CLIPPING": clipping, "SRGB": srgb,
                                                          "PASSTHROUGH": passthrough, "VIEW": int(view is not None)},
                                "" if view is None else view.text)
            self._encoders[key] = (prog, self.ctx.vertex_array(prog, []))
        return self._encoders[key]

    def enlarge(self, tex8: moderngl.Texture, fbo: moderngl.Framebuffer, viewport) -> None:
        """An 8-bit image (already encoded) filtered up into ``viewport`` of ``fbo``: a moving
        view's frame at reduced resolution, at the cost of a read of 8 bits, not 32-bit floats."""
        activate(self.ctx)            # (another context may be current: ours, not it, gets the objects)
        fbo.use()
        fbo.viewport = viewport
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        prog, vao = self._encoder(1, 0, 0, 1)
        tex8.filter = (moderngl.LINEAR, moderngl.LINEAR)
        tex8.use(0)
        prog["u_radiance"].value = 0
        prog["u_upscale"].value = (float(viewport[2]), float(viewport[3]))
        if "u_offset" in prog:
            prog["u_offset"].value = (viewport[0], viewport[1])
        vao.render(moderngl.TRIANGLES, vertices=3)
        tex8.filter = (moderngl.NEAREST, moderngl.NEAREST)

    def offscreen_target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        """The RGBA8 target images are encoded into before they are read back."""
        activate(self.ctx)            # (another context may be current: ours, not it, gets the objects)
        cur = self._out
        if cur is None or cur.size != size:
            if cur is not None:
                _release(cur)
            cur = self.ctx.framebuffer(color_attachments=[self.ctx.texture(size, 4)])
            self._out = cur
        return cur
