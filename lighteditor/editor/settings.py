"""Per-user settings: window geometry, recent files, screenshot folder, ImGui layout.

Stored under ``$LIGHTEDITOR_CONFIG_DIR`` or ``$XDG_CONFIG_HOME/lighteditor``
(``~/.config/lighteditor``). A broken settings file is ignored, never fatal.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

from ..io.writes import atomic_write


def config_dir() -> Path:
    env = os.environ.get("LIGHTEDITOR_CONFIG_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "lighteditor"


@dataclass
class Settings:
    window_size: tuple[int, int] = (1280, 800)
    window_position: tuple[int, int] | None = None
    recent: list[str] = field(default_factory=list)
    screenshot_dir: str = ""
    last_folder: str = ""        # where the last file dialog picked a file: the next one starts there
    panel_width: float | None = None   # the panel's width at 100 % (the user's; editor/layout.py)
    screenshot_size: tuple[int, int] | None = None
    budget: float = 0.9          # culling error budget, steps of 8 bits
    footprints: bool = True      # the light list's footprints, measured at rest (editor/footprint_view.py)
    complexity: str = "off"     # View > Light complexity: "off", "shaded" (per pixel, after culling), "visible"
    shadows: bool = True         # View > Shadows: off draws every light through geometry (faster)
    samples: int = 4             # anti-aliasing samples of the viewport at rest (1: off)
    screenshot_samples: int = 4  # anti-aliasing samples of screenshots
    screenshot_format: str = "png"   # "png" (8-bit, as shown) or "exr" (linear radiance)
    screenshot_passes: bool = False  # EXR: a layer per light group beside the beauty
    clipping: bool = False       # View > Clipping: mark the pixels an 8-bit output clips
    frame_budget_ms: float = 33.0  # View > Navigation: while the view moves, hold frames to this
    adaptive: bool = True        # ... by drawing at reduced resolution (off: always full)
    ocio_config: str = ""        # a config.ocio a preset's default view config means (before $OCIO): color/config.py
    ui_scale: str | float = "auto"   # View > Interface size: "auto" (the display's) or a scale (editor/ui_scale.py)
    gizmos: dict[str, bool] = field(default_factory=lambda: {
        "icons": True, "cones": True, "directions": True, "ranges": False, "all": False})

    @property
    def user_presets(self) -> Path:
        return config_dir() / "presets"

    @property
    def imgui_ini(self) -> Path:
        return config_dir() / "imgui.ini"

    def add_recent(self, path: Path) -> None:
        p = str(Path(path).resolve())
        self.recent = [p] + [r for r in self.recent if r != p][:9]

    @classmethod
    def load(cls) -> Settings:
        s = cls()
        s.saved = set()          # the keys the file had (not a field: not written back)
        try:
            data = json.loads((config_dir() / "settings.json").read_text(encoding="utf-8"))
            if isinstance(data, dict):
                s.saved = set(data)
                for key, value in data.items():
                    if hasattr(s, key) and value is not None:
                        default = getattr(s, key)
                        if isinstance(default, tuple):
                            value = tuple(int(v) for v in value)
                        setattr(s, key, value)
        except (OSError, ValueError, TypeError):
            pass
        return s

    def keep_window(self, wnd, screenshot_size) -> None:
        """Remember the window's size and place (where its backend says), and the screenshot
        size (None: the viewport's), for the next run."""
        try:
            self.window_size = tuple(wnd.size)
            if hasattr(wnd, "position"):
                self.window_position = tuple(wnd.position)
        except Exception:  # noqa: BLE001, S110 - a backend without them: the last ones stay
            pass
        self.screenshot_size = tuple(screenshot_size) if all(screenshot_size) else None

    def save(self) -> None:
        d = config_dir()
        try:
            d.mkdir(parents=True, exist_ok=True)
            atomic_write(d / "settings.json", json.dumps(asdict(self), indent=2))
        except OSError:
            pass
