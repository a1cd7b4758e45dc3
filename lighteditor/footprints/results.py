"""What an audit found (numpy only: the API's surface imports it without the GPU): each
light's footprint, and per pixel how many lights visibly change it."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

__all__ = ["HALF_STEP", "Audit", "LightFootprint"]

HALF_STEP = 0.5          # steps of 8 bits: a light whose removal moves a pixel this much is visible there


@dataclass
class LightFootprint:
    """One light's footprint: ``pixels`` where removing it moves the output by half a step or
    more, ``max_steps`` the largest move; ``reason`` why it moves nothing ("" when it does)."""

    index: int
    name: str
    type: str
    enabled: bool
    pixels: int = 0
    max_steps: float = 0.0
    reason: str = ""
    drawn: bool = False          # drawn alone (False: the bounds settled it, or it contributes nothing)
    shaded: int = 0              # ... over this many pixels (its rectangle: footprints/footprint.py)

    @property
    def visible(self) -> bool:
        return self.pixels > 0


@dataclass
class Audit:
    """Every light's footprint, and per pixel how many lights visibly change it."""

    lights: list[LightFootprint]
    size: tuple[int, int]
    visible_per_pixel: np.ndarray = field(repr=False, default=None)    # (h, w) int, top row first

    @property
    def silent(self) -> list[LightFootprint]:
        """The lights with no visible effect."""
        return [x for x in self.lights if not x.visible]

    @property
    def visible_mean(self) -> float:
        """Lights visibly changing a pixel, on average over the view."""
        return float(self.visible_per_pixel.mean())

    @property
    def visible_max(self) -> int:
        """The most lights visibly changing any one pixel."""
        return int(self.visible_per_pixel.max(initial=0))

    def to_dict(self) -> dict:
        return {"lights": [{k: v for k, v in asdict(x).items() if k not in ("drawn", "shaded")} for x in self.lights],
                "size": list(self.size)}

    def table(self) -> str:
        rows = [f"{'#':>3}  {'light':<24} {'type':<11} {'pixels':>8} {'max steps':>9}  note"]
        for x in self.lights:
            name = (x.name or "-")[:24]
            note = "no visible effect: " + x.reason if not x.visible else ""
            rows.append(f"{x.index:>3}  {name:<24} {x.type:<11} {x.pixels:>8} {x.max_steps:>9.2f}  {note}")
        rows.append(f"{len(self.lights)} lights, {len(self.silent)} with no visible effect; "
                    f"{self.visible_mean:.2f} visible per pixel on average")
        return "\n".join(rows)
