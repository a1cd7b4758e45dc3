"""File dialogs: an ImGui file browser (used where no native dialog exists), the preset
browser (shipped presets and the user's folder) and the unsaved-changes question."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from imgui_bundle import imgui

from ..io.resources import shipped_presets
from .panel import RECTS, _rect
from .ui_scale import px


def begin_modal(owner, title: str, flags: int = imgui.WindowFlags_.always_auto_resize) -> bool:
    """Begin the modal ``title``, opening it the first time ``owner`` draws it since it was
    asked for (``owner._opened``); True while it shows (then call ``imgui.end_popup``)."""
    if not owner._opened:
        imgui.open_popup(title)
        owner._opened = True
    opened, _ = imgui.begin_popup_modal(title, None, flags)
    return opened


@dataclass
class FileBrowser:
    """A modal that picks a .json file to open or a name to save as."""

    mode: str = ""                       # "" (closed), "open", "save", "folder"
    folder: Path = field(default_factory=Path.cwd)
    name: str = ""
    suffixes: tuple[str, ...] = (".json",)
    title: str = ""
    on_done: Callable[[Path], None] | None = None
    error: str = ""
    _opened: bool = False
    _confirm_replace: Path | None = None

    def start(self, mode: str, on_done: Callable[[Path], None], folder: Path | None = None,
              name: str = "", suffixes: tuple[str, ...] = (".json",), title: str = "") -> None:
        self.mode, self.on_done, self.name, self.error = mode, on_done, name, ""
        self.suffixes = suffixes
        self.title = title or {"open": "Open preset", "save": "Save preset as", "folder": "Choose folder"}[mode]
        self._confirm_replace = None
        if folder is not None and folder.is_dir():
            self.folder = folder
        self.folder = self.folder.resolve()
        self._opened = False

    def draw(self) -> None:
        if not self.mode:
            return
        imgui.set_next_window_size(imgui.ImVec2(px(560), px(420)), imgui.Cond_.appearing)
        if not begin_modal(self, self.title, 0):
            return
        imgui.text(str(self.folder))
        if imgui.button("Up") and self.folder.parent != self.folder:
            self.folder = self.folder.parent
        imgui.same_line()
        if imgui.button("Home"):
            self.folder = Path.home()
        imgui.begin_child("entries", imgui.ImVec2(0, -px(70)), imgui.ChildFlags_.borders)
        try:
            entries = sorted(self.folder.iterdir(), key=lambda p: (not p.is_dir(), p.name.lower()))
        except OSError as e:
            entries = []
            imgui.text_disabled(f"cannot list: {e.strerror}")
        for entry in entries:
            if entry.name.startswith("."):
                continue
            if entry.is_dir():
                clicked, _ = imgui.selectable(f"[{entry.name}]", False,
                                              imgui.SelectableFlags_.no_auto_close_popups)
                if clicked:
                    self.folder = entry
            elif entry.suffix.lower() in self.suffixes and self.mode != "folder":
                flags = imgui.SelectableFlags_.no_auto_close_popups | imgui.SelectableFlags_.allow_double_click
                clicked, _ = imgui.selectable(entry.name, self.name == entry.name, flags)
                RECTS[f"browser.entry.{entry.name}"] = _rect()
                if clicked:
                    self.name, self._confirm_replace, self.error = entry.name, None, ""
                    if imgui.is_mouse_double_clicked(0):      # a double-click opens (or saves over) it
                        self._finish()
                        if not self.mode:
                            break
        imgui.end_child()
        if self.mode != "folder":
            imgui.set_next_item_width(-px(90))
            changed, self.name = imgui.input_text("file name", self.name)
            if changed:
                self._confirm_replace, self.error = None, ""
            RECTS["browser.name"] = _rect()
        if imgui.button("Open" if self.mode == "open" else "OK"):
            self._finish()
        RECTS["browser.ok"] = _rect()
        imgui.same_line()
        if imgui.button("Cancel") or imgui.is_key_pressed(imgui.Key.escape):
            self.close()
        if self.error:
            imgui.text_colored(imgui.ImVec4(1, 0.4, 0.35, 1), self.error)
        if not self.mode:
            imgui.close_current_popup()
        imgui.end_popup()

    def _finish(self) -> None:
        if self.mode == "folder":
            target = self.folder
        else:
            if not self.name.strip():
                self.error = "type a file name"
                return
            target = self.folder / self.name.strip()
            if self.mode == "save" and target.suffix.lower() not in self.suffixes:
                target = target.with_suffix(self.suffixes[0])
            if self.mode == "open" and not target.is_file():
                self.error = f"{target}: no such file"
                return
            if self.mode == "save" and target.exists() and self._confirm_replace != target:
                self._confirm_replace = target
                self.error = f"{target.name} exists: press OK again to replace it"
                return
        done = self.on_done
        self.close()
        if done is not None:
            done(target)

    def close(self) -> None:
        self.mode = ""
        self.on_done = None


@dataclass
class Confirm:
    """'Save changes?' before an action that would drop unsaved work."""

    action: Callable[[], None] | None = None
    label: str = ""
    _opened: bool = False

    def ask(self, label: str, action: Callable[[], None]) -> None:
        self.label, self.action, self._opened = label, action, False

    def draw(self, save: Callable[[], bool]) -> None:
        if self.action is None:
            return
        if not begin_modal(self, "Unsaved changes"):
            return
        imgui.text(f"Save your changes before you {self.label}?")
        if imgui.button("Save"):
            if save():
                self._run()
            else:
                self.action = None
        RECTS["confirm.save"] = _rect()
        imgui.same_line()
        if imgui.button("Discard"):
            self._run()
        RECTS["confirm.discard"] = _rect()
        imgui.same_line()
        if imgui.button("Cancel") or imgui.is_key_pressed(imgui.Key.escape):
            self.action = None
        RECTS["confirm.cancel"] = _rect()
        if self.action is None:
            imgui.close_current_popup()
        imgui.end_popup()

    def _run(self) -> None:
        action, self.action = self.action, None
        if action is not None:
            action()

    @property
    def open(self) -> bool:
        return self.action is not None


def preset_menu(user_folder: Path, open_path: Callable[[Path], None]) -> None:
    """Menu items for the shipped presets and the user's own preset folder."""
    if imgui.begin_menu("Shipped presets"):
        for p in shipped_presets():
            if imgui.menu_item_simple(p.stem):
                open_path(p)
        imgui.end_menu()
    if imgui.begin_menu("My presets"):
        files = sorted(user_folder.glob("*.json")) if user_folder.is_dir() else []
        if not files:
            imgui.text_disabled(f"none yet in {user_folder}")
        for p in files:
            if imgui.menu_item_simple(p.stem):
                open_path(p)
        imgui.end_menu()


def native_dialogs_available() -> bool:
    """portable_file_dialogs drives zenity, kdialog, matedialog or qarma on Linux; with none
    of them installed (or LIGHTEDITOR_DIALOGS=imgui) the ImGui browser is used instead."""
    import os
    import shutil
    import sys

    if os.environ.get("LIGHTEDITOR_DIALOGS", "").lower() == "imgui":
        return False
    if not sys.platform.startswith("linux"):
        return True
    return any(shutil.which(t) for t in ("zenity", "kdialog", "matedialog", "qarma"))


@dataclass
class NativeDialog:
    """A native dialog polled each frame, so the editor keeps drawing while it is open."""

    pending: object | None = None
    on_done: Callable[[Path], None] | None = None
    mode: str = ""

    def start(self, mode: str, on_done: Callable[[Path], None], folder: Path, name: str = "",
              suffixes: tuple[str, ...] = (".json",), title: str = "") -> None:
        from imgui_bundle import portable_file_dialogs as pfd

        pattern = " ".join(f"*{x}" for x in suffixes)
        filters = [f"{' '.join(x.upper()[1:] for x in suffixes)} ({pattern})", pattern, "All files", "*"]
        if mode == "open":
            self.pending = pfd.open_file(title or "Open preset", str(folder), filters)
        elif mode == "save":
            self.pending = pfd.save_file(title or "Save preset as", str(folder / name), filters)
        else:
            self.pending = pfd.select_folder(title or "Choose folder", str(folder))
        self.mode, self.on_done, self.suffixes = mode, on_done, suffixes

    @property
    def open(self) -> bool:
        return self.pending is not None

    def poll(self) -> None:
        if self.pending is None or not self.pending.ready(0):
            return
        result = self.pending.result()
        done, self.pending = self.on_done, None
        if isinstance(result, list):
            result = result[0] if result else ""
        if result and done is not None:
            target = Path(result)
            if self.mode == "save" and target.suffix.lower() not in self.suffixes:
                target = target.with_suffix(self.suffixes[0])
            done(target)
