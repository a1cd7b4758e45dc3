"""``lighteditor bench PRESET --orbit``: navigating a scene as the editor does while the
camera is dragged: each frame orbits the camera a little about its target, draws at the
resolution scale that holds the frame budget (gpu/resolution.py, as the editor's
viewport), upscales into the full-size target and finishes; then the frame at rest, full
resolution and one sample (exactly ``render_image``). A drag of one light in the same run
is the yardstick."""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from ..gpu.renderer import Renderer, read_rgb8
from ..gpu.resolution import ResolutionScaler, scaled_size
from ..scene import camera as cam
from ..scene.lights import Preset

__all__ = ["orbit_step", "run_orbit"]

DEGREES_PER_FRAME = 1.2      # about 3 pixels of mouse at the editor's 0.4 degrees a pixel


def orbit_step(preset: Preset, degrees: float = DEGREES_PER_FRAME) -> None:
    """Turn the camera about its target by ``degrees`` of yaw (the editor's orbit)."""
    c = preset.camera
    off = np.asarray(c.position, dtype=np.float64) - np.asarray(c.target, dtype=np.float64)
    dist = float(np.linalg.norm(off))
    yaw = math.degrees(math.atan2(off[0], off[2])) - degrees
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, off[1] / dist))))
    c.position = tuple(float(x) for x in cam.orbit_position(c.target, yaw, pitch, dist))


def pan_step(preset: Preset, frame: int) -> None:
    """Slide the camera and its target sideways (the editor's pan), 1 % of the distance a
    frame, back and forth every 40 frames."""
    c = preset.camera
    eye, target = np.asarray(c.position, dtype=np.float64), np.asarray(c.target, dtype=np.float64)
    right = cam.basis(c)[0]
    d = 0.01 * float(np.linalg.norm(eye - target)) * (1.0 if (frame // 40) % 2 == 0 else -1.0)
    c.position, c.target = tuple(float(x) for x in eye + d * right), tuple(float(x) for x in target + d * right)


def zoom_step(preset: Preset, frame: int) -> None:
    """Dolly the camera 2 % toward its target a frame (the wheel), then back, every 20 frames."""
    c = preset.camera
    eye, target = np.asarray(c.position, dtype=np.float64), np.asarray(c.target, dtype=np.float64)
    f = 0.98 if (frame // 20) % 2 == 0 else 1.0 / 0.98
    c.position = tuple(float(x) for x in target + f * (eye - target))


MOVES = {"orbit": lambda preset, frame: orbit_step(preset), "pan": pan_step, "zoom": zoom_step}


def run_orbit(renderer: Renderer, preset: Preset, size, frames: int = 30, budget_ms: float = 33.0,
              move: str = "orbit"):
    """(per-frame ms, the scales used, ms of the frame at rest, its RGB image, the preset as
    it was then). ``move``: orbit, pan or zoom (``MOVES``). The first frame is at full
    resolution (nothing is measured yet), as in the editor, and is not timed."""
    preset = preset.copy()
    scaler = ResolutionScaler(budget_ms)
    out = renderer.offscreen_target(size)

    def frame() -> float:
        t0 = time.perf_counter()
        scale = scaler.choose(size)
        drawn = scaled_size(size, scale) if scale < 1.0 else tuple(size)
        renderer.draw_edit(preset, drawn, changed=set())    # only the camera moved
        renderer.encode_to(out, preset.encoding, (0, 0, size[0], size[1]), preset.exposure_ev)
        renderer.finish()
        ms = 1000 * (time.perf_counter() - t0)
        scaler.record(ms, drawn)
        return ms

    frame()
    times, scales = [], []
    renderer.navigating = True
    try:
        for i in range(frames):
            MOVES[move](preset, i)
            times.append(frame())
            scales.append(scaler.scale)
    finally:
        renderer.navigating = False
    t0 = time.perf_counter()
    renderer.mark_dirty()                                  # at rest: a whole frame, full resolution, exact
    renderer.draw_radiance(preset, tuple(size))            # (as render_image: not the last moving frame reused)
    renderer.encode_to(out, preset.encoding, exposure_ev=preset.exposure_ev)
    renderer.finish()
    rest = 1000 * (time.perf_counter() - t0)
    return times, scales, rest, read_rgb8(out), preset


def summary(times, scales, rest, budget_ms: float | None = None) -> dict:
    """Medians of the moving frames (the first ten, while the scale settles, left out where
    there are more than twenty), and the frame at rest."""
    if len(times) > 20:
        times, scales = times[10:], scales[10:]
    out = {"ms_per_frame": round(statistics.median(times), 4), "scale": round(statistics.median(scales), 4),
           "rest_ms": round(rest, 4)}
    if budget_ms is not None:
        out["budget_ms"] = budget_ms
    return out


SUITE_BUDGETS = (10.0, 33.0, 100.0)     # the suite's orbit rows: ms


def run_orbit_rows(ctx, scenes, size, frames: int = 20, budgets=SUITE_BUDGETS) -> list[dict]:
    """The suite's orbit rows: per scene with a light to drag, the culled renderer drags
    one light, then orbits at the resolution that holds each of ``budgets`` (ms); the
    at-rest frame's error against the reference."""
    from .drag import run_drag
    from .errors import error_stats
    from .frames import median
    from .scenes import drag_light_index

    rows = []
    for preset in scenes:
        try:
            drag_light_index(preset)
        except ValueError:
            continue
        r = Renderer(ctx, "culled")
        _, drag, _, _ = run_drag(r, preset, size, frames)
        for budget in budgets:
            times, scales, rest, image, last = run_orbit(r, preset, size, frames, budget)
            row = summary(times, scales, rest, budget)
            row.update({"scene": preset.name, "drag_ms": median(drag), "error": error_stats(image, last)})
            rows.append(row)
    return rows


def orbit_table(rows: list[dict]) -> str:
    lines = ["| scene | budget_ms | ms_per_frame (median) | scale | within 10 % (or full size under it) | "
             "at rest ms | drag ms | at-rest max error (steps) |", "|---|---:|---:|---:|---|---:|---:|---:|"]
    for r in rows:
        held = (abs(r["ms_per_frame"] - r["budget_ms"]) <= 0.1 * r["budget_ms"]
                or (r["scale"] >= 1.0 and r["ms_per_frame"] <= r["budget_ms"]))
        lines.append(f"| {r['scene']} | {r['budget_ms']:g} | {r['ms_per_frame']:.1f} | {r['scale']:.3f} | "
                     f"{'yes' if held else 'no'} | {r['rest_ms']:.1f} | {r['drag_ms']:.1f} | "
                     f"{r['error'].max_steps} |")
    return "\n".join(lines + ["", "The orbit draws at the scale that holds the budget (1: full resolution), "
                              "upscaled; the medians leave out the first ten frames where there are more "
                              "than twenty (the scale settling); at rest full resolution, one sample."])
