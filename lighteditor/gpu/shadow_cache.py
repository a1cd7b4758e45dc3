"""The shadow cache: what each pixel's shadow rays found last frame, so that a frame whose
view and casting lights' geometry are unchanged (a colour, intensity, falloff or material
edit; another light moved) traces no ray it traced before.

It rides in the alpha of the radiance target, which nothing else reads (an integer below
2^24, exact in float32; shaders/include/shadows.glsl): per pixel, the casting lights whose
ray was traced there, those of them that were unblocked, and a hash of the fragment that
showed. Bit k is the light packed with shadow flag 1 + k (gpu/packing.py: the first
``CACHE_BITS`` casting lights in the preset's order; the others are always traced). After a
frame its radiance is copied here (one blit: a second render target costs llvmpipe far
more); the next frame reads the copy. A bit is used only where it was traced, for a light
whose ``shadow_key`` (kind, position, direction, cone) and the view (camera, size, scene,
origin) are what they were, so the image is the one tracing every ray makes, bit for bit
(tests compare through edits). In an unchanged view the same fragment shows at each
pixel: a fragment whose hash is not the stored one is hidden and traces nothing. Only a
model's shadows use it (the built-in scenes' analytic tests cost less than keeping their
results: measured), in the pass at pixel centres without the deep framebuffer, at rest (anti-aliasing's
jittered passes, relighting and navigation trace as before)."""

from __future__ import annotations

import moderngl

from .packing import CACHE_BITS

__all__ = ["ShadowCache"]

UNIT = 9          # the texture unit of u_vis_in


class ShadowCache:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._copy: tuple | None = None       # (texture, framebuffer): last frame's radiance
        self._view = None
        self._keys: tuple = ()
        self._valid = 0
        self.hits = 0                      # frames that used some bits (tests, benchmarks)

    def begin(self, preset, size, origin, keys: tuple) -> None:
        """Ready a frame of ``preset`` at ``size`` (shaded relative to ``origin``) whose
        casting lights have the shadow keys ``keys`` (by bit): which of last frame's bits hold."""
        from .geometry import scene_key
        from .passes import float_texture

        c = preset.camera
        view = ((c.position, c.target, c.up, c.fov_y_deg, c.near, c.far), tuple(size), scene_key(preset),
                tuple(origin))
        if self._copy is None or self._copy[0].size != tuple(size):
            self.release()
            tex = float_texture(self.ctx, tuple(size))
            self._copy = (tex, self.ctx.framebuffer(color_attachments=[tex]))
            self._view, self._keys = None, ()
        valid = 0
        if view == self._view:
            for k, (old, new) in enumerate(zip(self._keys, keys[:CACHE_BITS])):
                if old == new:
                    valid |= 1 << k
        self.hits += int(valid != 0)
        self._pending = (view, tuple(keys))
        self._valid = valid

    def bind(self, prog) -> None:
        """Last frame's radiance and the valid bits, for the Phong program of this frame."""
        from .programs import set_uniform

        self._copy[0].use(UNIT)
        set_uniform(prog, "u_vis_in", UNIT)
        set_uniform(prog, "u_vis_valid", self._valid)

    def end(self, radiance_fbo: moderngl.Framebuffer) -> None:
        """The frame was drawn: keep its radiance (and so its bits) for the next."""
        self.ctx.copy_framebuffer(self._copy[1], radiance_fbo)
        self._view, self._keys = self._pending

    def release(self) -> None:
        if self._copy is not None:
            self._copy[1].release()
            self._copy[0].release()
        self._copy = None
