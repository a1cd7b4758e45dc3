"""A model's shadow rays in their own pass, kept while nothing they depend on changes.

With a model's hierarchy the shadow test is a large function; compiled into the Phong
program it costs llvmpipe about three times a shadowless frame even where no ray is
traced (measured). So a frame at pixel centres draws three passes instead
(shaders/phong.glsl):

1. the **id pass** (only when the view changed): depth test as the plain pass, writing per
   pixel which fragment shows, (item + 1, primitive), into an RG32UI target;
2. the **vis pass**: for the fragment that shows (depth equal and its id), the shadow ray of
   each casting light that pixel evaluates and has not traced yet, into an RG32UI target
   (bit k of x: the light with shadow flag 1 + k was traced here; of y: it is unblocked);
   bits traced before for a light whose ``shadow_key`` (kind, position, direction, cone) is
   unchanged are kept. Skipped when no piece evaluates a casting light it has not traced;
3. the **shading pass**: the plain Phong pass of the fragment that shows, reading its bits
   instead of tracing (no ray code in that program).

The image is the one the traced pass makes, bit for bit (same positions and normals, the
same fragment kept, the same rays: tests compare through edits). Used where the model's
hierarchy casts, for at most ``CACHE_BITS`` casting lights, without impostors; relighting's
deep framebuffer, anti-aliasing's jittered passes and navigation (each of their frames has a
new view, so these passes would trace every ray anyway) trace in the Phong pass as before.
"""

from __future__ import annotations

import moderngl
import numpy as np

from .bands import band_scissor
from .frame_setup import bind_frame
from .packing import CACHE_BITS

__all__ = ["ID_PASS", "SHADE_PASS", "VIS_PASS", "ShadowCache"]

SHADE_PASS, ID_PASS, VIS_PASS = 1, 2, 3     # phong.glsl's SHADOW_PASS (programs.py)
IDS_UNIT, VIS_UNIT = 10, 11                  # texture units of u_ids and u_vis


def _light_bits(flags: np.ndarray) -> np.ndarray:
    """Per packed light, its bit (flag 1 + k: 1 << k), 0 where it casts none or has no bit."""
    f = np.rint(np.asarray(flags, dtype=np.float64)).astype(np.int64)
    ok = (f >= 1) & (f <= CACHE_BITS)
    return np.where(ok, np.left_shift(1, np.clip(f - 1, 0, 31)), 0).astype(np.uint64)


def needed_bits(packed, lists, pieces: int) -> np.ndarray:
    """Per piece, the bits of the casting lights its pixels evaluate (uint64, (pieces,))."""
    dirs = int(np.bitwise_or.reduce(_light_bits(packed.directional["L"][:, 3]), initial=0))
    pb = _light_bits(packed.point["position"][:, 3])
    sb = _light_bits(packed.spot["position"][:, 3])
    if lists is None:
        every = dirs | int(np.bitwise_or.reduce(pb, initial=0)) | int(np.bitwise_or.reduce(sb, initial=0))
        return np.full(pieces, every, np.uint64)
    out = np.full(len(lists.keep_point), dirs, np.uint64)
    for keep, bits in ((lists.keep_point, pb), (lists.keep_spot, sb)):
        if keep.shape[1] and bits.any():
            out |= np.bitwise_or.reduce(np.where(keep, bits[None, :], np.uint64(0)), axis=1)
    return out


class ShadowCache:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._size: tuple[int, int] | None = None
        self._depth = None
        self._ids = None            # (texture, framebuffer)
        self._vis: list = []        # two (texture, framebuffer), read one, write the other
        self._shade: dict = {}      # radiance texture's glo -> framebuffer with our depth
        self._view = None
        self._keys: tuple = ()
        self._covered: np.ndarray | None = None    # per piece, bits traced at all its pixels
        self.hits = 0               # frames whose rays were all known (no vis pass)
        self.traces = 0             # vis passes drawn

    @staticmethod
    def usable(parts, packed) -> bool:
        """Whether a frame of ``parts`` with ``packed`` lights can shade from bits."""
        return (0 < len(packed.casting) <= CACHE_BITS and packed.all_cached
                and all(item.sphere is None for item in parts.items))

    def _targets(self, size: tuple[int, int]) -> None:
        if self._size == size:
            return
        self.release()
        ctx = self.ctx
        self._depth = ctx.depth_renderbuffer(size)
        ids = ctx.texture(size, 2, dtype="u4")
        self._ids = (ids, ctx.framebuffer(color_attachments=[ids], depth_attachment=self._depth))
        for _ in range(2):
            tex = ctx.texture(size, 2, dtype="u4")
            fbo = ctx.framebuffer(color_attachments=[tex], depth_attachment=self._depth)
            fbo.depth_mask = False
            self._vis.append((tex, fbo))
        self._size = size
        self._view = None

    def shading_target(self, renderer, preset, packed, parts, size, radiance: moderngl.Texture):
        """Run the id and vis passes this frame needs; returns the framebuffer the shading
        pass draws into (``radiance`` with the id pass's depth, tested for equality)."""
        from .geometry import scene_key

        size = tuple(size)
        self._targets(size)
        c = preset.camera
        view = ((c.position, c.target, c.up, c.fov_y_deg, c.near, c.far), size, scene_key(preset),
                tuple(parts.origin), renderer.region)
        keys = tuple(packed.casting)
        valid = 0
        if view == self._view:
            for k, (old, new) in enumerate(zip(self._keys, keys)):
                if old == new:
                    valid |= 1 << k
        else:
            self._draw_ids(renderer, preset, packed, parts, size)
            self._covered = None
        needed = needed_bits(packed, renderer.lists if renderer.uses_lists(packed.counts) else None,
                             len(parts.pieces))
        covered = (np.zeros_like(needed) if self._covered is None or len(self._covered) != len(needed)
                   else self._covered & np.uint64(valid))
        if (needed & ~covered).any():
            self._draw_vis(renderer, preset, packed, parts, size, valid)
            covered = covered | needed
            self.traces += 1
        else:
            self.hits += 1
        self._covered, self._view, self._keys = covered, view, keys
        fbo = self._shade.get(radiance.glo)
        if fbo is None:
            fbo = self.ctx.framebuffer(color_attachments=[radiance], depth_attachment=self._depth)
            fbo.depth_mask = False
            self._shade[radiance.glo] = fbo
        return fbo

    def bind(self, prog) -> None:
        """The id and vis targets, for the vis and shading programs."""
        from .programs import set_uniform

        self._ids[0].use(IDS_UNIT)
        self._vis[0][0].use(VIS_UNIT)
        set_uniform(prog, "u_ids", IDS_UNIT)
        set_uniform(prog, "u_vis", VIS_UNIT)

    def _draw_ids(self, renderer, preset, packed, parts, size) -> None:
        fbo = self._ids[1]
        band_scissor(renderer, fbo)      # (a frame in bands: this band's rows, gpu/bands.py)
        fbo.use()
        fbo.clear(depth=1.0)          # (the ids are read only where a fragment wrote them)
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        self.ctx.depth_func = "<"
        from .surfaces import surface_flags

        prog = renderer.program_for({"directional": 0, "point": 0, "spot": 0}, shadow_pass=ID_PASS,
                                    surface=(0, 0, surface_flags(preset, parts)[2], 0))      # cut-outs
        bind_frame(renderer, prog, preset, packed, parts, size, (0.0, 0.0), False)
        renderer.draw_items(prog, parts, culled=False)
        band_scissor(renderer, fbo, on=False)

    def _draw_vis(self, renderer, preset, packed, parts, size, valid: int) -> None:
        from .programs import set_uniform
        from .shadows import model_storage
        from .surfaces import surface_flags

        self._vis.reverse()               # the new bits go to [0] (what bind() shows), read from the old [0]
        read, write = self._vis[1], self._vis[0]
        band_scissor(renderer, write[1])
        write[1].use()
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        self.ctx.depth_func = "=="
        normal_map, _, mask, _ = surface_flags(preset, parts)     # N.L with the mapped normal; cut-outs
        prog = renderer.program_for(packed.counts, True, model_storage(self.ctx, parts), shadow_pass=VIS_PASS,
                                    surface=(normal_map, 0, mask, 0))
        bind_frame(renderer, prog, preset, packed, parts, size, (0.0, 0.0), True)
        self._ids[0].use(IDS_UNIT)
        read[0].use(VIS_UNIT)
        set_uniform(prog, "u_ids", IDS_UNIT)
        set_uniform(prog, "u_vis", VIS_UNIT)
        set_uniform(prog, "u_vis_valid", valid)
        renderer.draw_items(prog, parts, culled=renderer.uses_lists(packed.counts))
        band_scissor(renderer, write[1], on=False)
        self.ctx.depth_func = "<"

    def release(self) -> None:
        for fbo in self._shade.values():
            fbo.release()
        self._shade = {}
        for pair in ([self._ids] if self._ids else []) + self._vis:
            pair[1].release()
            pair[0].release()
        self._ids, self._vis = None, []
        if self._depth is not None:
            self._depth.release()
        self._depth = None
        self._size = None
        self._view = None
