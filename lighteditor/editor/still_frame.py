"""A frame that would put on the screen what is on it already draws nothing and swaps nothing.

Most frames of a hover are the last one again: the mouse moves over the viewport and nothing
under it changes (no gizmo, no tooltip), and after any input the editor draws for half a second
more so that ImGui settles. Such a frame cost what a changed one costs: the viewport copied in
(gpu/screen_cache.py), the gizmos, the interface (editor/ui_layer.py) and the swap, which on
llvmpipe under X is a copy of the whole window (3-6 ms at 1280x800). ``StillFrame`` tells such
a frame apart and leaves the screen as it is: the interface is built (input is answered as
ever), nothing is drawn and nothing swapped; the frame log says ``still``.

- ``begin`` (before the interface is built): the scene was not drawn this frame, the viewport
  would be the screen cache's kept 8 bits under the key the last frame shown had, and the
  gizmos' lines, their projection, the viewport, the screen and the interface scale are that
  frame's. Then the viewport and gizmos wait until the interface is built.
- ``end`` (after): the interface's draw data is byte for byte that frame's (UiLayer.plan's
  key, over the whole screen) and no texture waits for an upload: the frame is still.
- Otherwise the frame is composed: it draws the screen whole: the clear, the viewport's image (a waiting one
  from the screen cache, whatever the interface did meanwhile to the renderer: a screenshot
  draws through it) and the gizmos, then the interface goes over them."""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui

from .complexity_view import show_viewport, shows_heatmap
from .ui_layer import BACKDROP

__all__ = ["StillFrame"]


class StillFrame:
    def __init__(self) -> None:
        self.on = True
        self.still = 0            # frames not drawn (tests read it)
        self.waited = 0           # frames whose composing waited for the interface (tests)
        self._shown = None        # the last frame drawn: (its viewport's key, its interface's key)
        self._waiting = None      # this frame's viewport key, while its composing waits (``begin``)
        self._composed = None     # the key of the screen composed this frame
        self._frame = None        # this frame's (preset, screen, viewport, gizmo lines, projection, size)

    def _key(self, editor, preset, screen, rect, lines, view_proj, size):
        """What decides the viewport and gizmos on the screen (None: not only the kept 8 bits)."""
        r = editor.renderer
        if r.radiance_texture is None or shows_heatmap(editor):
            return None
        r.clipping = editor.state.settings.clipping
        kept = r.kept_key(screen, preset.encoding, rect, preset.exposure_ev)
        if kept is None:
            return None
        return (kept, tuple(rect), tuple(size), lines.tobytes(), np.asarray(view_proj, np.float64).tobytes(),
                editor.ui_scale.scale)

    def begin(self, editor, preset, screen, rect, lines, view_proj, size) -> None:
        """Before the interface is built: compose the screen under it, unless the frame drew
        nothing of the scene and its viewport and gizmos are the last frame's (then composing
        waits for ``end``)."""
        self._waiting, self._frame = None, (preset, screen, tuple(rect), lines, view_proj, tuple(size))
        if self.on and editor.frame_clock.kind == "ui" and self._shown is not None:
            key = self._key(editor, preset, screen, rect, lines, view_proj, size)
            if key is not None and key == self._shown[0]:
                self._waiting = key
                self.waited += 1
                return
        self._compose(editor)

    def end(self, editor, draw_data, fb_scale) -> bool:
        """After the interface is built: draw it (over the screen composed now, if it waited)
        and return True, or, where the whole frame is the last one drawn, draw nothing, call
        the frame ``still`` and return False (no swap)."""
        _, screen, rect, _, _, size = self._frame
        plan = editor.ui.plan(draw_data, rect, size, fb_scale)
        if self._waiting is not None and plan.whole is not None and plan.whole == self._shown[1] \
                and all(t.status == imgui.ImTextureStatus.ok for t in imgui.get_platform_io().textures):
            self.still += 1
            editor.frame_clock.kind = "still"
            self._frame = None
            return False
        if self._waiting is not None:
            self._compose(editor)
        screen.use()
        editor.ui.render(plan, screen)
        self._shown = None if self._composed is None or plan.whole is None else (self._composed, plan.whole)
        self._waiting, self._frame = None, None
        return True

    def _compose(self, editor) -> None:
        """The screen under the interface: cleared, the viewport's image (a waiting frame's from
        the screen cache, whatever the interface did to the renderer meanwhile: a screenshot
        draws through it), the gizmos."""
        preset, screen, rect, lines, view_proj, size = self._frame
        clock = editor.frame_clock
        screen.use()
        screen.viewport = (0, 0, *size)
        screen.clear(*BACKDROP)
        if self._waiting is None or not editor.renderer.screen_cache.serve(self._waiting[0], screen, rect):
            show_viewport(editor, screen, preset, rect)          # (or View > Light complexity)
        clock.mark("viewport")
        editor.gizmo_drawer.draw(screen, lines, view_proj, rect, editor.ui_scale.scale)
        clock.mark("gizmos")
        screen.viewport = (0, 0, *size)
        self._composed = self._waiting or self._key(editor, preset, screen, rect, lines, view_proj, size)
