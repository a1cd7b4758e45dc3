"""The viewport's 8 bits, kept for frames that redraw only the interface.

A window's back buffer holds nothing after a swap, so every editor frame draws the viewport
again; an encode pass over it costs about 14 ns a pixel on llvmpipe (10 ms at 900x780: a
third of a frame where only a hover changed). ``ScreenCache`` encodes a window's viewport
once into an RGBA8 target of its own and copies that in (``glBlitFramebuffer``, pixel for
pixel: 0.1 ms) for as long as the request is the same: the same image and draw (the
renderer's ``show`` serial), exposure, encoding, viewport, clipping marks and view."""

from __future__ import annotations

import moderngl

__all__ = ["ScreenCache"]


class ScreenCache:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._fbo: moderngl.Framebuffer | None = None
        self._key = None
        self.hits = 0            # frames served by a copy (tests read it)

    def serve(self, key, fbo: moderngl.Framebuffer, viewport) -> bool:
        """Copy the kept 8 bits into ``viewport`` of ``fbo`` if they were made for ``key``."""
        if self._fbo is None or key != self._key or not self._blit(fbo, viewport):
            return False
        self.hits += 1
        return True

    def target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        """The RGBA8 target to encode a viewport of ``size`` into (what it held is forgotten)."""
        self._key = None
        if self._fbo is None or tuple(self._fbo.size) != tuple(size):
            if self._fbo is not None:
                for t in self._fbo.color_attachments:
                    t.release()
                self._fbo.release()
            self._fbo = self.ctx.framebuffer(color_attachments=[self.ctx.texture(tuple(size), 4)])
        return self._fbo

    def kept(self, key, fbo: moderngl.Framebuffer, viewport) -> None:
        """The target now holds ``key``'s encoding: copy it in, keep it for the next frames
        (or, where the copy cannot be made, forget it: the caller encodes each frame)."""
        self._key = key if self._blit(fbo, viewport) else None

    def forget(self) -> None:
        self._key = None

    def _blit(self, fbo: moderngl.Framebuffer, viewport) -> bool:
        try:
            from OpenGL import GL
        except ImportError:
            return False
        x, y, w, h = (int(v) for v in viewport)
        src = self._fbo
        if tuple(src.size) != (w, h):
            return False
        try:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, src.glo)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, fbo.glo)
            GL.glDisable(GL.GL_SCISSOR_TEST)
            GL.glBlitFramebuffer(0, 0, w, h, x, y, x + w, y + h, GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)
            ok = GL.glGetError() == GL.GL_NO_ERROR
        except Exception:  # noqa: BLE001 - no GL entry point here: the caller encodes
            ok = False
        fbo.use()                  # moderngl's idea of the bound framebuffer is the truth again
        return ok
