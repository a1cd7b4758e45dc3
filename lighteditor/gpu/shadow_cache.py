"""The shadow cache: what each pixel's shadow rays found last frame, so that a frame whose
view and casting lights' geometry are unchanged (a colour, intensity, falloff or material
edit; another light moved) traces no ray it traced before.

Per pixel an RGBA32UI texel: x, the casting lights whose ray the last frame traced there;
y, those of them that were unblocked; z, w, which fragment showed there (its occluder id
and model face). Bit k is the light packed with shadow flag 1 + k
(gpu/packing.py: the casting lights in the preset's order, ``CACHE_BITS`` of them). A
frame reads last frame's texels and writes its own into the other texture of a pair (the
Phong pass's second target), so a bit is used only where it was traced, for a light whose
``shadow_key`` (kind, position, direction, cone) and the view (camera, size, scene, origin)
are what they were: the image is the one tracing every ray makes, bit for bit (tests
compare). In an unchanged view the same fragment shows at each pixel, so a fragment that is
not the one stored there is hidden: it traces nothing (its colour is overwritten by the
depth test), and every ray the frame traces belongs to a fragment that shows. Only the pass at pixel centres without the deep
framebuffer uses it (anti-aliasing's jittered passes and relighting trace as before)."""

from __future__ import annotations

import moderngl

from .packing import CACHE_BITS

__all__ = ["ShadowCache"]

UNIT = 9          # the texture unit of u_vis_in


class ShadowCache:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._pair: list[moderngl.Texture] | None = None
        self._fbos: dict = {}
        self._read = 0                     # which of the pair holds the last frame's bits
        self._view = None
        self._keys: tuple = ()
        self.hits = 0                      # frames that used some bits (tests, benchmarks)

    def _textures(self, size) -> list[moderngl.Texture]:
        if self._pair is None or self._pair[0].size != tuple(size):
            self.release()
            self._pair = []
            for _ in range(2):
                t = self.ctx.texture(tuple(size), 4, dtype="u4")
                t.filter = (moderngl.NEAREST, moderngl.NEAREST)
                self._pair.append(t)
            self._view, self._keys = None, ()
        return self._pair

    def begin(self, size, radiance: moderngl.Texture, depth, view, keys: tuple):
        """(framebuffer to draw into: radiance + this frame's bits, last frame's bits, the
        valid-bit mask) for a frame of ``view`` with casting lights ``keys`` (by bit)."""
        pair = self._textures(size)
        write = pair[1 - self._read]
        key = (radiance.glo, write.glo)
        fbo = self._fbos.get(key)
        if fbo is None:
            fbo = self.ctx.framebuffer(color_attachments=[radiance, write], depth_attachment=depth)
            self._fbos[key] = fbo
        valid = 0
        if view == self._view:
            for k, (old, new) in enumerate(zip(self._keys, keys[:CACHE_BITS])):
                if old == new:
                    valid |= 1 << k
        self.hits += int(valid != 0)
        self._pending = (view, tuple(keys))
        return fbo, pair[self._read], valid

    def end(self) -> None:
        """The frame was drawn: its bits are the last frame's now."""
        self._read = 1 - self._read
        self._view, self._keys = self._pending

    def forget(self) -> None:
        self._view, self._keys = None, ()

    def release(self) -> None:
        for fbo in self._fbos.values():
            fbo.release()
        self._fbos = {}
        for t in self._pair or []:
            t.release()
        self._pair = None
