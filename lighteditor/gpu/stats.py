"""The renderer's counters (what packed, culled, uploaded, compiled, relit): tests and
benchmarks read them to check that work was or was not done."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Stats"]


@dataclass
class Stats:
    """Counters that tests and benchmarks read."""

    packs: int = 0
    culls: int = 0
    uploads: int = 0
    compiles: int = 0
    frames: int = 0
    shadow_builds: int = 0
    full_frames: int = 0        # relighting: whole frames (a camera, material or scene change)
    rebuilds: int = 0           # relighting: B drawn again (another light edited)
    relights: int = 0           # relighting: the active light shaded on its own
    relit_pixels: int = 0       # relighting: pixels inside the relights' scissors
    unchanged: int = 0          # relighting: nothing that shows changed
    path: str = ""              # the last edit frame's path: "relight" or "full" (gpu/chooser.py)
    chosen_full: int = 0        # edit frames the chooser drew whole (relighting was possible)
    program_keys: list = field(default_factory=list)
