"""The editor's file actions: new, open, save and save as (asking first when there are
unsaved changes), the user's model, glTF lights in and out, and quitting. A mixin of
:class:`lighteditor.editor.app.Editor`: it uses the editor's state, renderer and dialogs."""

from __future__ import annotations

import time
from pathlib import Path

from ..io.gltf.lights import GROUND_NOT_EXPORTED, GltfError, export_lights, import_lights
from ..io.models import MODEL_SUFFIXES
from ..io.usd.stage import USD_SUFFIXES

__all__ = ["FileActions"]


class FileActions:
    """Menu and shortcut actions on files; every failure lands in the Status section."""

    def guarded(self, label: str, action) -> None:
        if self.state.dirty:
            self.confirm.ask(label, action)
        else:
            action()

    def new(self) -> None:
        self.guarded("start a new preset", self.state.new)

    def open_path(self, path: Path) -> None:
        self.guarded(f"open {Path(path).name}", lambda: self.state.open(path))

    def open_dialog(self) -> None:
        folder = self._folder()
        self.guarded("open another file",
                     lambda: self.file_dialog("open", self.state.open, folder,
                                              suffixes=(".json", ".gltf", ".glb", *USD_SUFFIXES),
                                              title="Open a preset, a glTF scene or a USD stage"))

    def save(self) -> bool:
        """Save in place; untitled documents and shipped presets go to Save As."""
        if self.state.path is None or self.state.is_shipped:
            self.save_as_dialog()
            return False
        return self.state.save()

    def save_as_dialog(self) -> None:
        st = self.state
        folder = st.path.parent if st.path and not st.is_shipped else self._last_folder() or st.settings.user_presets
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            folder = Path.cwd()
        name = self.state.path.name if self.state.path else "my_preset.json"
        self.file_dialog("save", self.state.save, folder, name)

    def file_dialog(self, mode: str, on_done, folder: Path, name: str = "",
                    suffixes: tuple[str, ...] = (".json",), title: str = "") -> None:
        """The native dialog where the system has one, else the ImGui browser; the folder
        of what it picks is where the next one starts."""
        settings = self.state.settings

        def picked(path: Path):
            if mode != "folder":                  # (a screenshot folder is not where files open)
                settings.last_folder = str(Path(path).resolve().parent)
            return on_done(path)

        dialog = self.native if self.native is not None else self.browser
        dialog.start(mode, picked, folder, name, suffixes, title)

    def _last_folder(self) -> Path | None:
        last = Path(self.state.settings.last_folder) if self.state.settings.last_folder else None
        return last if last is not None and last.is_dir() else None

    def _folder(self) -> Path:
        """Where an Open dialog starts: the folder the last dialog picked from, else the
        document's own (not the shipped presets'), else the working folder."""
        st = self.state
        return self._last_folder() or (st.path.parent if st.path and not st.is_shipped else Path.cwd())

    def open_model_dialog(self) -> None:
        self.file_dialog("open", self.open_model, self._folder(), suffixes=MODEL_SUFFIXES,
                         title="Open model")

    def open_model(self, path: Path) -> bool:
        """Light the user's model; a model that fails to load leaves the scene as it was."""
        st = self.state
        trial = st.preset.copy()
        trial.scene, trial.model, trial.ground = "model", str(Path(path).resolve()), True
        try:
            parts = self.renderer.scene_parts(trial)
        except Exception as e:  # noqa: BLE001 - RenderError with the file and the reason
            st.last_error = str(e)
            return False
        p = st.edit("open model")
        p.scene, p.model, p.ground = "model", trial.model, True     # on a ground (scene/ground.py)
        if st.path is not None:
            p.base_dir = st.path.resolve().parent
        self.frame_scene(parts, record=False)
        st.last_error = ""
        st.message = "\n".join([f"lighting {Path(path).name}"] + (parts.mesh.notes if parts.mesh else []))
        return True

    def import_gltf_dialog(self) -> None:
        self.file_dialog("open", self.import_gltf, self._folder(), suffixes=(".gltf", ".glb"),
                         title="Import glTF lights")

    def import_gltf(self, path: Path) -> bool:
        """Add the lights of a glTF file (one undo step); the messages say what was mapped."""
        try:
            lights, messages = import_lights(path)
        except GltfError as e:
            self.state.last_error = str(e)
            return False
        if lights:
            self.state.edit(f"import {len(lights)} glTF lights").lights.extend(lights)
            self.state.selected = len(self.state.preset.lights) - 1
        self.state.message = "\n".join([f"imported {len(lights)} lights from {Path(path).name}"] + messages)
        return True

    def export_gltf_dialog(self) -> None:
        name = (self.state.path.stem if self.state.path else "lights") + ".gltf"
        self.file_dialog("save", self.export_gltf, self._folder(), name, suffixes=(".gltf", ".glb"),
                         title="Export glTF lights")

    def export_into_dialog(self) -> None:
        """File > Export lights into...: a copy of the model's glTF with these lights, or
        for a USD stage a layer over it holding only the lighting (io/usd/layer.py)."""
        p = self.state.preset
        src = p.model_path() if p.scene == "model" else None
        suffix = src.suffix.lower() if src is not None else ""
        if suffix not in (".gltf", ".glb", *USD_SUFFIXES):
            self.state.last_error = ("Export lights into: the scene must be a glTF model or a USD stage "
                                     "(File > Open a .glb/.gltf/.usd*)")
            return
        usd = suffix in USD_SUFFIXES
        self.file_dialog("save", lambda path: self.export_into(src, path), src.parent,
                         f"{src.stem}_lights.usda" if usd else f"{src.stem}_lit{suffix}",
                         suffixes=(".usda",) if usd else (suffix,),
                         title=f"Export lights {'as a layer over' if usd else 'into a copy of'} {src.name}")

    def export_into(self, src: Path, path: Path) -> bool:
        from ..io.gltf.into import write_lights_into
        from ..io.usd.layer import write_usd_lights
        from ..io.usd.stage import UsdError

        try:
            if src.suffix.lower() in USD_SUFFIXES:
                report = write_usd_lights(self.state.preset, path, into=src)
            else:
                report = write_lights_into(self.state.preset.lights, src, path, in_place=True)
        except (GltfError, UsdError) as e:
            self.state.last_error = str(e)
            return False
        self.state.message = "\n".join([f"wrote the lights into {path}"] + report[-1:])
        return True

    def export_gltf(self, path: Path) -> bool:
        try:
            export_lights(self.state.preset.lights, path)
        except GltfError as e:
            self.state.last_error = str(e)
            return False
        p = self.state.preset
        self.state.message = f"exported the lights to {path}" + (
            f"\n{GROUND_NOT_EXPORTED}" if p.scene == "model" and p.ground else "")
        return True

    def request_quit(self) -> None:
        self.guarded("quit", self._quit)

    def _quit(self) -> None:
        self.quit_requested = True
        self.wnd.is_closing = True

    def on_window_close(self) -> None:
        """The window's close button: with unsaved changes, ask first."""
        if self.state.dirty and not self.quit_requested:
            self._veto_close = True
            self.confirm.ask("close the window", self._quit)
            self._last_input = time.monotonic()

    def _keep_open(self) -> None:
        """Undo the close that the window library already flagged (pyglet sets has_exit)."""
        if self._veto_close:
            self._veto_close = False
            inner = getattr(self.wnd, "_window", None)
            if inner is not None and hasattr(inner, "has_exit"):
                inner.has_exit = False
            self.wnd.is_closing = False
