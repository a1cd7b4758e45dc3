"""Lights shaded per pixel against lights visible per pixel (issue 33), per scene: what
"skip what a scene does not need" leaves to skip.

Shaded: the lights the culled renderer (budget 0.9 steps) evaluates at each pixel after
culling, counted by its own program (gpu/complexity.py); exact: every light everywhere.
Visible: the lights whose removal alone moves the pixel by half an 8-bit step or more
(lighteditor.footprints). Both are means over every pixel of the view, background included."""

from __future__ import annotations

import time

from ..footprints.footprint import audit
from ..gpu.complexity import lights_shaded
from ..gpu.renderer import Renderer
from ..scene.lights import Preset

__all__ = ["complexity_fields", "complexity_table", "run_complexity"]


def run_complexity(ctx, scenes: list[Preset], size=(640, 360)) -> list[dict]:
    rows = []
    for preset in scenes:
        culled = lights_shaded(Renderer(ctx, "culled", 0.9), preset, size)
        exact = lights_shaded(Renderer(ctx, "exact"), preset, size)
        t0 = time.perf_counter()
        a = audit(Renderer(ctx), preset, size)
        seconds = time.perf_counter() - t0
        rows.append({"scene": preset.name, "lights": len(preset.lights), "exact": float(exact.mean()),
                     "shaded": float(culled.mean()), "shaded_max": float(culled.max(initial=0.0)),
                     "visible": a.visible_mean, "visible_max": a.visible_max, "silent": len(a.silent),
                     "drawn": sum(1 for x in a.lights if x.drawn), "audit_s": seconds})
    return rows


def complexity_table(rows: list[dict]) -> str:
    lines = [("| scene | lights | shaded per pixel, exact | shaded per pixel, culled (max) | visible per pixel (max) "
              "| culling could still skip | lights with no visible effect | audit: lights drawn alone, s |"),
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['lights']} | {r['exact']:.2f} | {r['shaded']:.2f} ({r['shaded_max']:.0f}) | "
                     f"{r['visible']:.2f} ({r['visible_max']}) | {max(0.0, r['shaded'] - r['visible']):.2f} | "
                     f"{r['silent']} | {r['drawn']}, {r['audit_s']:.1f} |")
    return "\n".join(lines)


def complexity_fields(renderer: Renderer, preset: Preset, size) -> dict:
    """``bench PRESET``'s fields: the lights ``renderer`` (its strategy and budget) shades per
    pixel, against the lights visible per pixel, both means over the view."""
    shaded = lights_shaded(renderer, preset, size)
    a = audit(Renderer(renderer.ctx), preset, size)
    return {"lights_shaded_per_pixel": round(float(shaded.mean()), 3),
            "lights_visible_per_pixel": round(a.visible_mean, 3),
            "lights_with_no_visible_effect": len(a.silent)}
