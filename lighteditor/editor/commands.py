"""Undo/redo by snapshots of the preset, with merging of continuous edits.

Every edit goes through :meth:`History.record` *before* it changes the preset, so
undo, redo and the unsaved-changes marker come from one place. Edits with the same
merge key within ``merge_seconds`` of each other (a slider drag, a gizmo drag, an
orbit) become one step, as three.js's editor History merges edits of one attribute.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from ..scene.lights import Preset


@dataclass
class _Step:
    label: str
    before: Preset       # the preset before this step
    before_id: int
    id: int
    key: str | None
    time: float


class History:
    def __init__(self, merge_seconds: float = 0.5, limit: int = 500) -> None:
        self.merge_seconds = merge_seconds
        self.limit = limit
        self._undo: list[_Step] = []
        self._redo: list[tuple[_Step, Preset]] = []
        self._next_id = 1
        self.state_id = 0
        self.saved_id = 0
        self._open_key: str | None = None

    def record(self, preset: Preset, label: str, key: str | None = None,
               now: float | None = None) -> None:
        """Call before changing ``preset``; merges into the last step when ``key`` matches."""
        now = time.monotonic() if now is None else now
        last = self._undo[-1] if self._undo else None
        if (key is not None and last is not None and last.key == key and last.id == self.state_id
                and self.state_id != self.saved_id       # an edit after a save is a new step
                and (now - last.time <= self.merge_seconds or self._open_key == key)):
            last.time = now
            self._redo.clear()
            return
        step = _Step(label, preset.copy(), self.state_id, self._next_id, key, now)
        self._next_id += 1
        self._undo.append(step)
        del self._undo[: -self.limit]
        self._redo.clear()
        self.state_id = step.id

    def hold(self, key: str | None) -> None:
        """While a widget or drag with ``key`` is held, its edits merge regardless of time."""
        self._open_key = key

    @property
    def held(self) -> str | None:
        """The key of the widget or drag held now (None: none)."""
        return self._open_key

    def close(self) -> None:
        """End any merging: the next edit starts a new step."""
        self._open_key = None
        if self._undo:
            self._undo[-1].key = None

    def can_undo(self) -> bool:
        return bool(self._undo)

    def can_redo(self) -> bool:
        return bool(self._redo)

    def undo(self, current: Preset) -> Preset | None:
        if not self._undo:
            return None
        step = self._undo.pop()
        self._redo.append((step, current.copy()))
        self.state_id = step.before_id
        self._open_key = None
        return step.before.copy()

    def redo(self, current: Preset) -> Preset | None:
        if not self._redo:
            return None
        step, after = self._redo.pop()
        step.before = current.copy()
        step.key = None
        self._undo.append(step)
        self.state_id = step.id
        return after.copy()

    @property
    def undo_label(self) -> str:
        return self._undo[-1].label if self._undo else ""

    @property
    def redo_label(self) -> str:
        return self._redo[-1][0].label if self._redo else ""

    def drop_redo(self) -> None:
        """Forget what redo would bring back (an edit taken back that was never the user's)."""
        self._redo.clear()

    def mark_saved(self) -> None:
        self.saved_id = self.state_id

    @property
    def dirty(self) -> bool:
        return self.state_id != self.saved_id

    def reset(self) -> None:
        self.__init__(self.merge_seconds, self.limit)
