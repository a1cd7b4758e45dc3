"""The editor's state: the preset being edited, the selection, files, history.

No GL handles here. Every change to the preset goes through :meth:`EditorState.edit`
(which records an undo step first) so the renderer re-packs only when something changed.
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..io import preset_files
from ..io.resources import data_dir, default_preset
from ..io.usd.stage import USD_SUFFIXES
from ..scene import presets
from ..scene.lights import LIGHT_CLASSES, AmbientLight, DirectionalLight, Light, PointLight, Preset, SpotLight
from .commands import History

_LIGHT_KEY = re.compile(r"light(\d+)\.")    # an edit's merge key naming one light's field
from .settings import Settings


def light_label(light: Light, index: int) -> str:
    return light.name or f"{light.type} {index + 1}"


@dataclass
class EditorState:
    preset: Preset
    path: Path | None = None
    selected: int | None = None
    solo: int | None = None
    look_through: int | None = None   # the light the viewport looks through (editor/look_through.py)
    hovered: int | None = None        # the light under the mouse (its row, or its gizmo): drawn whole
    hovered_row: int | None = None    # the light list's row under the mouse, last frame
    listed: int | None = None         # the selection the light list last scrolled to (editor/panel.py)
    view_before: bool = False          # show the picture through standard, not the preset's view (editor/view_panel.py)
    history: History = field(default_factory=History)
    settings: Settings = field(default_factory=Settings)
    last_error: str = ""
    message: str = ""
    version: int = 0            # bumps on every change the renderer must see
    changed: set[int] | None = field(default_factory=set)   # lights edited since the last frame
    check_scene: Callable[[Preset], object] | None = None   # raises if a preset's model cannot load
    marked: set[int] = field(default_factory=set)   # lights selected together (Edit > Select lights with no
                                                    # visible effect): Delete removes them; any edit unmarks
    footprints: object = None   # the editor's FootprintMonitor (editor/footprint_view.py), if it has one

    # ---- edits -------------------------------------------------------------------
    def edit(self, label: str, key: str | None = None) -> Preset:
        """Record an undo step (merged by ``key``) and return the preset to change."""
        self.history.record(self.preset, label, key)
        self.version += 1
        self.marked = set()
        m = _LIGHT_KEY.match(key or "")
        if m and self.changed is not None:
            self.changed.add(int(m.group(1)))      # the renderer re-reads only this light
        elif not (key or "").startswith("camera"):  # (a camera move: the renderer sees it by itself)
            self.changed = None
        return self.preset

    def take_changed(self) -> set[int] | None:
        """The lights edited (by index) since the last call; None when something else changed
        too (undo, add, delete, reorder, solo, files): then the renderer finds out itself."""
        out, self.changed = self.changed, set()
        return out

    def changed_view(self) -> None:
        """Something that is not in the file changed (solo): redraw only."""
        self.version += 1
        self.changed = None

    def undo(self) -> None:
        p = self.history.undo(self.preset)
        if p is not None:
            self._replace(p)
            self.message = "undo"

    def redo(self) -> None:
        p = self.history.redo(self.preset)
        if p is not None:
            self._replace(p)
            self.message = "redo"

    def _replace(self, preset: Preset) -> None:
        self.preset = preset
        self.changed = None
        self.marked = set()
        n = len(preset.lights)
        if self.selected is not None and self.selected >= n:
            self.selected = n - 1 if n else None
        if self.solo is not None and self.solo >= n:
            self.solo = None
        if self.look_through is not None and self.look_through >= n:
            self.look_through = None
        self.version += 1

    @property
    def is_shipped(self) -> bool:
        """A preset shipped with lighteditor: a template, never overwritten in place."""
        if self.path is None:
            return False
        try:
            return self.path.resolve().parent == data_dir("presets").resolve()
        except OSError:
            return False

    @property
    def dirty(self) -> bool:
        return self.history.dirty

    @property
    def title(self) -> str:
        name = self.path.name if self.path else "untitled"
        return f"{'* ' if self.dirty else ''}{name} - lighteditor"

    # ---- the light list ---------------------------------------------------------
    def add_light(self, kind: str) -> None:
        light = LIGHT_CLASSES[kind]()
        p = self.edit(f"add {kind} light")
        existing = {x.name for x in p.lights}
        n = 1
        while f"{kind} {n}" in existing:
            n += 1
        light.name = f"{kind} {n}"
        if isinstance(light, AmbientLight):
            light.color = (0.05, 0.05, 0.05)
        p.lights.append(light)
        self.selected = len(p.lights) - 1

    def remove_light(self, index: int) -> None:
        p = self.edit("delete light")
        del p.lights[index]
        if self.solo is not None:
            self.solo = None if self.solo == index else self.solo - (self.solo > index)
        self.look_through = None
        n = len(p.lights)
        self.selected = None if n == 0 else min(index, n - 1)

    def remove_lights(self, indices) -> None:
        """Delete several lights in one undo step."""
        gone = set(indices)
        if not gone:
            return
        p = self.edit(f"delete {len(gone)} light{'s' if len(gone) > 1 else ''}")
        p.lights = [x for i, x in enumerate(p.lights) if i not in gone]
        self.solo = self.look_through = None
        n = len(p.lights)
        self.selected = None if n == 0 else min(min(gone), n - 1)
        self.message = f"deleted {len(gone)} light{'s' if len(gone) > 1 else ''} (Ctrl+Z brings them back)"

    def delete_selection(self) -> None:
        """Delete: the marked lights (one undo step), else the selected one."""
        if self.marked:
            self.remove_lights(self.marked)
        elif self.selected is not None and self.selected < len(self.preset.lights):
            self.remove_light(self.selected)

    def duplicate_light(self, index: int) -> None:
        p = self.edit("duplicate light")
        light = copy.deepcopy(p.lights[index])
        light.name = (light.name or light.type) + " copy"
        p.lights.insert(index + 1, light)
        self.selected = index + 1

    def move_light(self, index: int, offset: int) -> None:
        j = index + offset
        if not (0 <= j < len(self.preset.lights)):
            return
        p = self.edit("reorder lights")
        p.lights[index], p.lights[j] = p.lights[j], p.lights[index]
        if self.selected == index:
            self.selected = j
        if self.solo in (index, j):
            self.solo = j if self.solo == index else index
        self.look_through = None

    def toggle_solo(self, index: int) -> None:
        self.solo = None if self.solo == index else index
        self.changed_view()

    def render_preset(self) -> Preset:
        """What the viewport shows: the preset, or only the solo light; through standard while
        the view panel's "before" is on."""
        if self.solo is None and not (self.view_before and self.preset.view != "standard"):
            return self.preset
        view = copy.copy(self.preset)
        if self.solo is not None:
            view.lights = [x for i, x in enumerate(self.preset.lights) if i == self.solo]
        if self.view_before:
            view.view = "standard"
        return view

    # ---- files ---------------------------------------------------------------------
    def open(self, path: str | Path, camera: str | None = None) -> bool:
        """Load ``path`` (a preset, or a glTF scene or USD stage whole: io/gltf/scene.py,
        io/usd/scene.py, as a new and unsaved preset, ``camera`` naming the file's camera);
        on error keep everything as it was and show the message."""
        suffix = Path(path).suffix.lower()
        scene = suffix in (".gltf", ".glb", *USD_SUFFIXES)
        try:
            if suffix in USD_SUFFIXES:
                from ..io.usd.scene import open_usd_scene

                preset, notes = open_usd_scene(path, camera)
            elif scene:
                from ..io.gltf.scene import open_scene

                preset, notes = open_scene(path, camera)
            else:
                preset, notes = preset_files.load(path), []
            if self.check_scene is not None and preset.scene == "model":
                self.check_scene(preset)
        except (presets.PresetError, ValueError) as e:          # GltfError, UsdError are ValueErrors
            self.last_error = str(e)
            return False
        except Exception as e:  # noqa: BLE001 - the renderer's error naming the model file
            self.last_error = f"{path}: {e}"
            return False
        self.preset = preset
        self.path = None if scene else Path(path)   # a scene is saved as a preset with Save As
        self.selected = 0 if preset.lights else None
        self.solo = None
        self.look_through = None
        self.marked = set()
        self.history.reset()
        self.last_error = ""
        if scene:
            self.history.state_id, self.history.saved_id = -1, 0     # unsaved until written
            self.message = "\n".join([f"opened the scene {Path(path).name}"] + notes)
        else:
            self.message = "\n".join([f"opened {self.path}"] + model_notes(preset))
            self.settings.add_recent(self.path)
        self.version += 1
        return True

    def new(self) -> None:
        try:
            self.preset = preset_files.load(default_preset())
        except presets.PresetError:
            self.preset = Preset()
        self.preset.name = "Untitled"
        self.path = None
        self.selected = 0 if self.preset.lights else None
        self.solo = None
        self.look_through = None
        self.marked = set()
        self.history.reset()       # untouched, it has nothing to save (no "Save changes?" for it)
        self.version += 1

    def save(self, path: str | Path | None = None) -> bool:
        target = Path(path) if path is not None else self.path
        if target is None:
            self.last_error = "no file name: use Save As"
            return False
        renamed = self._name_after(target)
        try:
            written = preset_files.save(self.preset, target)
        except presets.PresetError as e:
            if renamed:                     # the preset as it was: its name too
                self.undo()
                self.history.drop_redo()
            self.last_error = str(e)
            return False
        self.path = target
        self.history.mark_saved()
        self.last_error = ""
        self.message = f"saved {written.describe()}"      # says so when through a symlink
        self.settings.add_recent(target)
        return True


    def _name_after(self, target: Path) -> bool:
        """Save As a new file: a preset still named as its template (a shipped preset, an
        untitled one, an opened scene) or as the file it came from takes the new file's name
        (one undo step, saved with it)."""
        if self.path is not None and target.resolve() == self.path.resolve():
            return False
        old = self.preset.name
        inherited = self.path is None or self.is_shipped or old in ("", "Untitled", self.path.stem)
        if not inherited or old == target.stem:
            return False
        self.edit(f"name the preset {target.stem}").name = target.stem
        return True


def yaw_pitch(direction) -> tuple[float, float]:
    """Degrees: yaw about +y from +z towards +x, pitch above the horizon."""
    x, y, z = direction
    n = math.sqrt(x * x + y * y + z * z)
    return math.degrees(math.atan2(x, z)), math.degrees(math.asin(max(-1.0, min(1.0, y / n))))


def from_yaw_pitch(yaw: float, pitch: float) -> tuple[float, float, float]:
    y, p = math.radians(yaw), math.radians(pitch)
    return (math.cos(p) * math.sin(y), math.sin(p), math.cos(p) * math.cos(y))


def order_cones(inner: float, outer: float, moved: str) -> tuple[float, float]:
    """Keep 0 <= inner <= outer <= 180, outer > 0, pushing the other slider along."""
    inner = min(max(inner, 0.0), 180.0)
    outer = min(max(outer, 0.01), 180.0)
    if inner > outer:
        if moved == "inner":
            outer = inner if inner > 0 else 0.01
        else:
            inner = outer
    return inner, outer


__all__ = ["EditorState", "light_label", "yaw_pitch", "from_yaw_pitch", "order_cones",
           "DirectionalLight", "PointLight", "SpotLight"]


def model_notes(preset) -> list[str]:
    """What the reader noted about the preset's model (normals replaced, features not drawn)."""
    if preset.scene != "model" or preset.model_path() is None:
        return []
    from ..io.models import ModelError, load_mesh

    try:
        return list(load_mesh(preset.model_path()).notes)
    except ModelError:
        return []
