"""A panel's bug is a message, not a crash: each panel, window and tool of a frame is drawn
through :meth:`PanelGuard.run`, which keeps ImGui's window, ID and style stacks as they were
before it (Dear ImGui's error recovery) when the panel raises, shows the error once in the
panel's Status with where its traceback went, and appends the traceback to ``errors.log`` in
the config folder (editor/settings.py). The editor goes on; the autosave keeps the work."""

from __future__ import annotations

import time
import traceback
from pathlib import Path

from .settings import config_dir
from .widgets import RECTS, item_rect

__all__ = ["PanelGuard", "error_log"]


def error_log() -> Path:
    return config_dir() / "errors.log"


class PanelGuard:
    def __init__(self, imgui, state) -> None:
        self.imgui, self.state = imgui, state
        self.seen: set[tuple[str, str]] = set()      # (panel, error) already reported
        self.failures = 0                             # every failure, reported or not (tests read it)
        self.notice = ""                              # the error a small window shows until OK

    def run(self, name: str, draw, *args):
        """``draw(*args)``; if it raises, ImGui's stacks are unwound to where they were, the
        error reported (once per panel and message) and None returned."""
        imgui = self.imgui
        saved = imgui.internal.ErrorRecoveryState()
        imgui.internal.error_recovery_store_state(saved)
        try:
            return draw(*args)
        except Exception as e:  # noqa: BLE001 - any panel's bug: reported, the editor goes on
            self.failures += 1
            self._recover(saved)
            self._report(name, e)
            return None

    def call(self, name: str, action, *args):
        """``action(*args)`` outside ImGui's frame (a shortcut, a drag event): if it raises,
        the error is reported as a panel's is and None returned."""
        try:
            return action(*args)
        except Exception as e:  # noqa: BLE001 - reported, the editor goes on
            self.failures += 1
            self._report(name, e)
            return None

    def _recover(self, saved) -> None:
        """End what the panel began (windows, child windows, ID, style and font pushes) without
        ImGui's assertion for each (they are the error already caught)."""
        io = self.imgui.get_io()
        keep = io.config_error_recovery_enable_assert
        io.config_error_recovery_enable_assert = False
        try:
            self.imgui.internal.error_recovery_try_to_recover_state(saved)
        finally:
            io.config_error_recovery_enable_assert = keep

    def _report(self, name: str, e: Exception) -> None:
        what = f"{type(e).__name__}: {e}"
        if (name, what) in self.seen:
            return
        self.seen.add((name, what))
        log = error_log()
        try:
            log.parent.mkdir(parents=True, exist_ok=True)
            with log.open("a", encoding="utf-8") as f:
                f.write(f"---- {time.strftime('%Y-%m-%d %H:%M:%S')} in the {name}\n")
                f.write("".join(traceback.format_exception(e)))
            where = f"the traceback is in {log}"
        except OSError as err:
            where = f"its traceback could not be written to {log}: {err.strerror}"
        self.state.last_error = f"the {name} failed ({what}); {where}. The editor goes on; please report it."
        self.notice = self.state.last_error

    def draw_notice(self, width: float) -> None:
        """The last new error in a window of its own (the panel whose Status would show it may
        be the one failing), until OK or Esc."""
        if not self.notice:
            return
        imgui = self.imgui
        imgui.set_next_window_size(imgui.ImVec2(width, 0), imgui.Cond_.appearing)
        imgui.begin("Something went wrong", None, imgui.WindowFlags_.no_collapse)
        imgui.text_wrapped(self.notice)
        if imgui.button("OK") or (imgui.is_window_focused() and imgui.is_key_pressed(imgui.Key.escape)):
            self.notice = ""
        RECTS["error.ok"] = item_rect()
        imgui.end()
