"""The viewport's 8 bits, kept for frames that redraw only the interface.

A window's back buffer holds nothing after a swap, so every editor frame draws the viewport
again; an encode pass over it costs about 14 ns a pixel on llvmpipe (10 ms at 900x780: a
third of a frame where only a hover changed). ``ScreenCache`` encodes a window's viewport
once into an RGBA8 target of its own and copies that in (``glBlitFramebuffer``, pixel for
pixel: 0.1 ms) for as long as the request is the same: the same image and draw (the
renderer's ``show`` serial), exposure, encoding, viewport, clipping marks and view. After a
relit light (the next draw, which says where it changed the image) only that rectangle is
encoded into the kept bits before they are copied in (``patch``)."""

from __future__ import annotations

import moderngl

__all__ = ["ScreenCache", "blit", "blit_rects"]


class ScreenCache:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._fbo: moderngl.Framebuffer | None = None
        self._key = None
        self.hits = 0            # frames served by a copy (tests read it)
        self.patches = 0         # ... by a copy after encoding only what changed

    def serve(self, key, fbo: moderngl.Framebuffer, viewport) -> bool:
        """Copy the kept 8 bits into ``viewport`` of ``fbo`` if they were made for ``key``."""
        if not self.holds(key) or not self._blit(fbo, viewport):
            return False
        self.hits += 1
        return True

    @property
    def key(self):
        """The key of the image kept (None: none is)."""
        return self._key

    @property
    def image(self) -> moderngl.Framebuffer | None:
        """The kept 8 bits, where an image is kept."""
        return self._fbo if self._key is not None else None

    def holds(self, key) -> bool:
        """Whether the kept 8 bits are ``key``'s."""
        return self._fbo is not None and key == self._key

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

    def patchable(self, key, serial: int, change, size) -> bool:
        """Whether the kept 8 bits are those of draw ``serial - 1`` of the same request, and
        draw ``serial`` changed only ``change`` of them (a rectangle, or nothing: a relit light,
        gpu/relight.py), at the target's size (no upscaling)."""
        return (self._fbo is not None and change is not None and self._key is not None
                and self._key == (key, serial - 1) and tuple(self._fbo.size) == tuple(size))

    def patch(self, encode, key, change, fbo: moderngl.Framebuffer, viewport) -> None:
        """``encode(target, rect)`` the changed rectangle into the kept bits, which are then
        ``key``'s, and copy them into ``viewport`` of ``fbo``."""
        if change:
            encode(self._fbo, tuple(change))
        self.patches += 1
        self.kept(key, fbo, viewport)

    def forget(self) -> None:
        self._key = None

    def _blit(self, fbo: moderngl.Framebuffer, viewport) -> bool:
        return blit(self._fbo, fbo, viewport)


def blit(src: moderngl.Framebuffer, fbo: moderngl.Framebuffer, viewport) -> bool:
    """Copy ``src`` (whole, pixel for pixel) into ``viewport`` of ``fbo``; False where it
    cannot be copied (another size, no GL entry point): the caller draws instead."""
    x, y, w, h = (int(v) for v in viewport)
    if tuple(src.size) != (w, h):
        return False
    return _copy(src, fbo, [((0, 0, w, h), (x, y, w, h))])


def blit_rects(src, dst, rects) -> bool:
    """Copy ``rects`` (x, y, w, h) of ``src`` into the same places of ``dst``; False where it
    cannot (no source, no GL entry point)."""
    return src is not None and _copy(src, dst, [(r, r) for r in rects])


def _copy(src, dst, pairs) -> bool:
    """``glBlitFramebuffer`` each (source rectangle, destination rectangle) of ``pairs``."""
    try:
        from OpenGL import GL

        for _ in range(8):                 # (an error left by earlier calls is not this copy's)
            if GL.glGetError() == GL.GL_NO_ERROR:
                break
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, src.glo)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, dst.glo)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        for (sx, sy, sw, sh), (x, y, w, h) in pairs:
            GL.glBlitFramebuffer(sx, sy, sx + sw, sy + sh, x, y, x + w, y + h, GL.GL_COLOR_BUFFER_BIT,
                                 GL.GL_NEAREST)
        ok = GL.glGetError() == GL.GL_NO_ERROR
    except Exception:  # noqa: BLE001 - no PyOpenGL or no GL entry point here: the caller draws instead
        ok = False
    dst.use()                  # moderngl's idea of the bound framebuffer is the truth again
    return ok
