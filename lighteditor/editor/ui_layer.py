"""ImGui's draw data onto the screen, the part beside the viewport kept while it is the same.

A window's back buffer holds nothing after a swap, so every frame draws the interface again.
On llvmpipe its pixels are most of that (hundred_short at 1280x800: about 5 of the 6.5 ms the
backend takes; with every draw scissored to one pixel, 1.1 ms), and in a frame where only the
viewport changes (a hover, a drag, the exact image coming in bands) the panel, the menu bar
and the Status are the same triangles as the last frame's. ``UiLayer`` sorts each draw
command by where its pixels can fall: its vertices' box, within its clip rectangle, a pixel
wider. Where every command lies either wholly beside the viewport or wholly inside it (the
two sets touch no pixel in common, so their order does not matter), and the commands beside it
are byte for byte the last frame's (vertices, indices, clip rectangles, textures; the screen
and viewport the same), the screen beside the viewport is copied in from the pixels kept last
time (``glBlitFramebuffer``) and only the commands inside the viewport are drawn. Otherwise
everything is drawn, and the screen beside the viewport kept. A command over both (a menu
opened over the viewport, a tooltip across its edge) draws the frame whole.

Where some windows' commands beside the viewport changed (a draw list per window: the Status's
frame plot, refreshed four times a second, is a child window of its own; the light list's
hovered row), only the rectangle around them (their last frame's commands and this one's) is
drawn anew: the rest is copied in, the rectangle cleared, and every command that reaches into
it drawn again in order, scissored to it, so its pixels are those of the frame drawn whole.
A rectangle that touches the viewport, or covers most of the screen beside it, draws the
interface whole."""

from __future__ import annotations

import ctypes
import math

import numpy as np
from imgui_bundle import imgui

from ..gpu.screen_cache import blit_rects

__all__ = ["BACKDROP", "UiLayer"]

BACKDROP = (0.1, 0.1, 0.11, 1.0)   # the screen's clear colour, under the interface


def _array(address: int, count: int, ctype) -> np.ndarray:
    return np.ctypeslib.as_array((ctype * count).from_address(address)) if count else np.zeros(0, np.uint8)


class UiLayer:
    """Draws ImGui's draw data through imgui-bundle's python_backends renderer."""

    def __init__(self, ctx) -> None:
        from imgui_bundle.python_backends.opengl_backend_programmable import ProgrammablePipelineRenderer

        self.ctx, self.backend = ctx, ProgrammablePipelineRenderer()
        self.on = True
        self._kept = None          # an RGBA8 framebuffer of the screen's size
        self._lists = None         # the kept frame's commands beside the viewport: {list: (key, box)}
        self._geometry = None      # ... and its screen, viewport and scale
        self.hits = 0              # frames whose interface beside the viewport was copied in (tests)
        self.damaged = 0           # ... copied in, but for a rectangle drawn anew (tests)

    def plan(self, draw_data, viewport, fb_size, fb_scale):
        """Sort this frame's commands (before ``render``) for the ``viewport`` (x, y, w, h, GL's y
        up) of a framebuffer of ``fb_size`` (``fb_scale`` framebuffer pixels per window unit).
        Its ``whole`` is the key of the whole draw data (None where it cannot be sorted: a
        command over the viewport's edge, a texture not uploaded): two frames of the same key
        draw the same pixels (editor/still_frame.py)."""
        W, H = (int(v) for v in fb_size)
        vx, vy, vw, vh = (int(v) for v in viewport)
        sx, sy = float(fb_scale[0]), float(fb_scale[1])
        inside = (vx / sx, (H - vy - vh) / sy, (vx + vw) / sx, (H - vy) / sy)    # window units, y down
        sorted_ = self._plan(draw_data, inside, 0.49 / max(sx, sy)) if self.on else None
        return _Plan(draw_data, (W, H), (vx, vy, vw, vh), sorted_, (W, H, vx, vy, vw, vh, sx, sy))

    def render(self, plan, screen) -> None:
        """Draw ``plan``'s draw data onto ``screen``."""
        draw_data, (W, H) = plan.draw_data, plan.size
        if plan.sorted is None:
            self._lists = None
            self.backend.render(draw_data)
            return
        beside, _, lists = plan.sorted
        rects = _beside((W, H), plan.viewport)
        damage = self._damage(lists, plan) if plan.geometry == self._geometry else None
        if damage is not None and blit_rects(self._kept, screen, rects):
            if damage:                      # only where some window's commands changed: drawn anew there
                (x, y, w, h), clip = damage
                screen.clear(*BACKDROP, viewport=(x, y, w, h))
                for cmd, (lo, hi) in beside:
                    c = cmd.clip_rect
                    c = (max(c.x, clip[0]), max(c.y, clip[1]), min(c.z, clip[2]), min(c.w, clip[3]))
                    if hi[0] <= c[0] or lo[0] >= c[2] or hi[1] <= c[1] or lo[1] >= c[3]:
                        cmd.elem_count = 0
                    else:
                        cmd.clip_rect = imgui.ImVec4(*c)
                self.damaged += 1
            else:
                for cmd, _ in beside:
                    cmd.elem_count = 0      # (the draw data is ImGui's own for this frame only)
                self.hits += 1
            self.backend.render(draw_data)
            self._lists = lists if not damage or blit_rects(screen, self._kept, [damage[0]]) else None
            screen.use()
            return
        self.backend.render(draw_data)
        if self._kept is None or tuple(self._kept.size) != (W, H):
            if self._kept is not None:
                self._kept.color_attachments[0].release()
                self._kept.release()
            self._kept = self.ctx.framebuffer(color_attachments=[self.ctx.texture((W, H), 4)])
        ok = blit_rects(screen, self._kept, rects)
        self._lists, self._geometry = (lists, plan.geometry) if ok else (None, None)
        screen.use()

    def _damage(self, lists, plan):
        """Where the commands beside the viewport changed since the frame kept: () nowhere; else
        (that rectangle in framebuffer pixels, GL's y up; the same in window units, y down),
        one around every window whose commands changed (its last frame's and this one's);
        None where that rectangle touches the viewport or is most of the screen beside it."""
        old = self._lists
        if old is None:
            return None
        changed = [li for li in set(old) | set(lists) if old.get(li, (None,))[0] != lists.get(li, (None,))[0]]
        if not changed:
            return ()
        boxes = [d[li][1] for d in (old, lists) for li in changed if li in d]
        W, H, vx, vy, vw, vh, sx, sy = plan.geometry
        x0 = max(0, math.floor(min(b[0] for b in boxes) * sx) - 1)
        x1 = min(W, math.ceil(max(b[2] for b in boxes) * sx) + 1)
        top = max(0, math.floor(min(b[1] for b in boxes) * sy) - 1)            # framebuffer rows, y down
        bottom = min(H, math.ceil(max(b[3] for b in boxes) * sy) + 1)
        if x1 <= x0 or bottom <= top:
            return ()
        gl = (x0, H - bottom, x1 - x0, bottom - top)
        over = x0 < vx + vw and x1 > vx and H - bottom < vy + vh and H - top > vy
        if over or gl[2] * gl[3] > 0.5 * (W * H - vw * vh):
            return None
        return gl, (x0 / sx, top / sy, x1 / sx, bottom / sy)

    @staticmethod
    def _plan(draw_data, inside, m: float):
        """(the commands beside the viewport with their boxes, the key of every command, {list:
        (the key of its commands beside, their box)}), or None where a command may fall on both
        sides. ``m``: just under half a framebuffer pixel."""
        x0, y0, x1, y1 = inside
        beside, whole, lists = [], [], {}
        for li, cl in enumerate(draw_data.cmd_lists):
            nv, ni = cl.vtx_buffer.size(), cl.idx_buffer.size()
            vtx = _array(cl.vtx_buffer.data_address(), nv * imgui.VERTEX_SIZE, ctypes.c_uint8)
            pos = vtx.reshape(nv, imgui.VERTEX_SIZE)[:, :8].copy().view(np.float32) if nv else np.zeros((0, 2))
            idx = _array(cl.idx_buffer.data_address(), ni,
                         ctypes.c_uint16 if imgui.INDEX_SIZE == 2 else ctypes.c_uint32)
            mine, every, box = [], [], [np.inf, np.inf, -np.inf, -np.inf]
            cmds = cl.cmd_buffer
            for ci in range(cmds.size()):
                cmd = cmds[ci]                        # (by index: the command itself, not a copy)
                n = cmd.elem_count
                if not n:
                    continue
                c = cmd.clip_rect
                used = pos[idx[cmd.idx_offset:cmd.idx_offset + n].astype(np.int64) + cmd.vtx_offset]
                lo = np.maximum(used.min(axis=0), (c.x, c.y))
                hi = np.minimum(used.max(axis=0), (c.z, c.w))
                if (hi <= lo).any():
                    continue                          # clipped away: no pixels
                # (a triangle covers the pixels whose centres it holds: the viewport's edges are
                # on pixel edges, so a box short of a pixel's centre leaves that pixel alone)
                try:
                    tex = int(cmd.get_tex_id())
                except RuntimeError:                  # a texture not uploaded yet (the first frame)
                    return None
                this = (cmd.idx_offset, n, cmd.vtx_offset, c.x, c.y, c.z, c.w, tex)
                if hi[0] <= x0 + m or lo[0] >= x1 - m or hi[1] <= y0 + m or lo[1] >= y1 - m:
                    mine.append(this)
                    beside.append((cmd, (lo, hi)))
                    box = [min(box[0], lo[0]), min(box[1], lo[1]), max(box[2], hi[0]), max(box[3], hi[1])]
                elif not (lo[0] >= x0 - m and hi[0] <= x1 + m and lo[1] >= y0 - m and hi[1] <= y1 + m):
                    return None                       # over the viewport's edge
                every.append(this)
            if every:
                data = (li, vtx.tobytes(), idx.tobytes())
                whole.append((*data, tuple(every)))
                if mine:
                    lists[li] = ((*data, tuple(mine)), tuple(float(v) for v in box))
        return beside, tuple(whole), lists


class _Plan:
    """A frame's draw data sorted by UiLayer.plan."""

    def __init__(self, draw_data, size, viewport, sorted_, geometry) -> None:
        self.draw_data, self.size, self.viewport, self.sorted, self.geometry = draw_data, size, viewport, sorted_, geometry

    @property
    def whole(self):
        return None if self.sorted is None else (self.sorted[1], self.geometry)


def _beside(size, viewport) -> list[tuple[int, int, int, int]]:
    """The screen less the viewport, as rectangles (x, y, w, h, GL's y up)."""
    W, H = size
    vx, vy, vw, vh = viewport
    out = [(0, 0, vx, H), (vx + vw, 0, W - vx - vw, H), (vx, 0, vw, vy), (vx, vy + vh, vw, H - vy - vh)]
    return [r for r in out if r[2] > 0 and r[3] > 0]
