"""The 8-bit image straight from the Phong pass: a single-sample frame that nothing reads
the radiance of before it is shown needs no encode pass.

On llvmpipe any full-screen pass costs about 14 ns a pixel (3.2 ms at 640x360, a quarter
of a few-light frame; the seed design pays it too). So where a frame is one pass at pixel
centres, without blended meshes or the shadow cache's bits (their passes draw elsewhere),
the Phong pass writes a second target, RGBA8, with encode.glsl's arithmetic (phong.glsl
``ENCODE_OUT``: 1 linear, 2 sRGB) beside the float radiance; ``encode_to`` then copies that
target (a blit: 0.06 ms) instead of encoding, where the request is the one it was made for
(the same image, exposure and encoding, the whole target, no clipping marks). Anything
else, or any other image shown since (samples accumulated, a relit frame), encodes as
before. The radiance is written either way (picking, EXR, relighting read it)."""

from __future__ import annotations

import moderngl
import numpy as np

from .culling import encode_output

__all__ = ["DirectEncode"]


def encoded_background(bg, scale: float, encoding: str) -> tuple[float, float, float]:
    """The background as the encode pass writes it (clamped, then sRGB's curve)."""
    c = np.asarray(bg[:3], dtype=np.float32) * np.float32(scale)
    return tuple(float(x) for x in encode_output(c.astype(np.float64), encoding))


class DirectEncode:
    """The RGBA8 target beside the radiance one, and what it holds."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._target = None          # (radiance texture, RGBA8 texture, both-attachment fbo, RGBA8-only fbo)
        self.holds = None            # (radiance texture, Renderer.show serial, scale, encoding) it was made for
        self._last = None            # (key, serial) of the last encode (change_since)

    def mode(self, encoding: str) -> int:
        return 2 if encoding == "srgb" else 1

    def begin(self, radiance: tuple, preset, scale: float) -> moderngl.Framebuffer:
        """The framebuffer the pass draws into (radiance and the 8 bits), both cleared to
        the background (the 8 bits: encoded), depth cleared."""
        tex, depth, fbo = radiance
        cur = self._target
        if cur is None or cur[0] is not tex:
            if cur is not None:
                cur[1].release()
                cur[2].release()
                cur[3].release()
            tex8 = self.ctx.texture(tex.size, 4)
            both = self.ctx.framebuffer(color_attachments=[tex, tex8], depth_attachment=depth)
            self._target = cur = (tex, tex8, both, self.ctx.framebuffer(color_attachments=[tex8]))
        bg = preset.background
        fbo.use()
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        e = encoded_background(bg, scale, preset.encoding)
        cur[3].use()
        cur[3].clear(e[0], e[1], e[2], 1.0)
        cur[2].use()
        self.holds = None
        return cur[2]

    def made(self, tex: moderngl.Texture, serial: int, scale: float, encoding: str) -> None:
        self.holds = (tex, serial, scale, encoding)

    def serve(self, shown, serial: int, scale: float, encoding: str, fbo: moderngl.Framebuffer,
              viewport, clipping: bool, passes) -> bool:
        """Copy the 8 bits into ``fbo`` where they are what an encode pass would write now;
        enlarge them into a larger viewport (a moving view at reduced resolution)."""
        h = self.holds
        if h is None or h[0] is not shown or h[1] != serial or h[2] != scale or h[3] != encoding or clipping:
            return False
        vp = tuple(viewport) if viewport is not None else (0, 0, *shown.size)
        if vp[2:] != tuple(shown.size):
            passes.enlarge(self._target[1], fbo, vp)
            return True
        if tuple(fbo.size) != tuple(shown.size) or vp[:2] != (0, 0):
            return False
        self.ctx.copy_framebuffer(fbo, self._target[3])
        return True

    # ---- what a target the renderer owns holds: a relit frame re-encodes its change alone ----
    def change_since(self, key, serial: int, change, owned: bool):
        """What of the target in ``key`` (fbo, image, (scale, encoding, viewport, clipping))
        must be encoded for the image shown now (draw ``serial``, which changed ``change``
        of it): () nothing, (x, y, w, h), or None (all). Only a target nothing else draws
        into (the offscreen one) keeps what was encoded there."""
        last = self._last
        if (owned and last is not None and change is not None and last[1] == serial - 1
                and last[0][0] is key[0] and last[0][1] is key[1] and last[0][2] == key[2]):
            return change
        return None

    def encoded(self, key, serial: int) -> None:
        self._last = (key, serial)
