"""The suite: every strategy and budget on every scene (edit frames, a model's camera moves, a
light's drag), run time against error, as a table and a plot."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..gpu.context import RenderError
from ..gpu.renderer import Renderer, read_rgb8
from ..progress import ProgressBar
from ..scene.lights import Preset
from .drag import run_drag
from .errors import ErrorStats, error_stats
from .frames import median, nudge, nudge_camera, time_frames
from .scenes import drag_light_index, suite_scenes

__all__ = ['BUDGETS', 'Row', 'plot_suite', 'run_suite', 'table']


BUDGETS = (0.9, 2.0, 4.0, 8.0)


@dataclass
class Row:
    scene: str
    strategy: str
    budget: float | None
    lights: int
    ms: float
    speedup: float | None          # the seed's ms over this row's (None: the seed draws none of the scene)
    error: ErrorStats | None


def run_suite(ctx, size=(640, 360), frames: int = 5, repeats: int = 3, quick: bool = False,
              budgets=BUDGETS) -> list[Row]:
    """Every strategy and budget on every scene. Strategies take turns within each repeat,
    so that drift on a shared machine falls on all of them alike; medians of all frames."""
    scenes = suite_scenes(quick)
    plans = [("seed", None), ("exact", None)] + [("culled", b) for b in budgets] + [("windowed", None)]
    total = sum(1 + int(_model_casts(p)) for p in scenes) * repeats
    progress = ProgressBar(delay=0.0, unit="runs")
    rows: list[Row] = []
    done = 0
    for preset in scenes:
        drawable = _drawable(ctx, preset, plans)      # (the seed left out where it draws none of it)
        # a model's shadows keep their rays through a light's edit (gpu/shadow_cache.py): its
        # frames with a camera move, which traces every ray again, are timed too
        edits = [("", nudge)] + ([(": camera moved", nudge_camera)] if _model_casts(preset) else [])
        for suffix, edit in edits:
            renderers = [Renderer(ctx, s, b if b is not None else 0.9) for s, b in drawable]
            times: list[list[float]] = [[] for _ in renderers]
            for _ in range(repeats):
                progress(done, total, preset.name + suffix)
                for k, r in enumerate(renderers):
                    times[k] += time_frames(r, preset, size, frames, edit=edit)
                done += 1
            seed_ms = 1000 * median(times[0]) if renderers[0].strategy == "seed" else None
            for r, t in zip(renderers, times):
                ms = 1000 * median(t)
                image = read_rgb8(r.render_frame(preset, size))
                rows.append(Row(preset.name + suffix, r.strategy, r.budget if r.strategy == "culled" else None,
                                len(preset.lights), ms, None if seed_ms is None else seed_ms / ms,
                                error_stats(image, preset)))
        rows += _drag_rows(ctx, preset, drawable, size, frames, repeats)
    progress(done, total, "done")
    return rows


def _drawable(ctx, preset: Preset, plans):
    """``plans`` less the seed where the seed design draws none of ``preset`` (an IES profile,
    a light with a size: gpu/seed.py says which)."""
    try:
        Renderer(ctx, "seed").render_frame(preset, (8, 8))
    except RenderError:
        return [p for p in plans if p[0] != "seed"]
    return plans


def _model_casts(preset: Preset) -> bool:
    return preset.scene == "model" and any(getattr(x, "cast_shadows", False) for x in preset.lights)


def _drag_rows(ctx, preset: Preset, plans, size, frames: int, repeats: int) -> list[Row]:
    """The drag scenario: each strategy drags the same light along the same path (seed
    re-renders everything each frame, as it would); median drag frame, error of the last."""
    try:
        drag_light_index(preset)
    except ValueError:
        return []
    renderers = [Renderer(ctx, s, b if b is not None else 0.9) for s, b in plans]
    times: list[list[float]] = [[] for _ in renderers]
    last: list = [None] * len(renderers)
    for _ in range(repeats):
        for k, r in enumerate(renderers):
            _, t, image, moved = run_drag(r, preset, size, frames)
            times[k] += t
            last[k] = (image, moved)
    seed_ms = median(times[0]) if renderers[0].strategy == "seed" else None
    return [Row(f"{preset.name}: drag", r.strategy, r.budget if r.strategy == "culled" else None, len(preset.lights),
                median(t), None if seed_ms is None else seed_ms / median(t), error_stats(last[k][0], last[k][1]))
            for k, (r, t) in enumerate(zip(renderers, times))]


def table(rows: list[Row]) -> str:
    lines = ["| scene | lights | strategy | budget (steps) | ms/frame | speed-up vs seed | max error (steps) | PSNR (dB) | FLIP mean |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        e = r.error
        err = "-" if e is None else str(e.max_steps)
        psnr = "-" if e is None else ("inf" if math.isinf(e.psnr) else f"{e.psnr:.1f}")
        flip = "-" if e is None or e.flip is None else f"{e.flip:.5f}"
        budget = "-" if r.budget is None else f"{r.budget:g}"
        speedup = "- (no seed)" if r.speedup is None else f"{r.speedup:.2f}x"
        lines.append(f"| {r.scene} | {r.lights} | {r.strategy} | {budget} | {r.ms:.1f} | "
                     f"{speedup} | {err} | {psnr} | {flip} |")
    return "\n".join(lines)


def plot_suite(rows: list[Row], path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 9), dpi=110)
    markers = {"seed": "s", "exact": "o", "culled": "^", "windowed": "x"}
    scenes = [s for s in dict.fromkeys(r.scene for r in rows)]
    for k, scene in enumerate(scenes):
        pts = [r for r in rows if r.scene == scene and r.error is not None]
        if not pts:
            continue
        colour = plt.cm.tab10(k % 10)
        pts.sort(key=lambda r: r.ms)
        ax.plot([r.ms for r in pts], [r.error.max_steps for r in pts], "-", color=colour, alpha=0.5,
                label=scene)
        for r in pts:
            ax.plot(r.ms, r.error.max_steps, markers[r.strategy], color=colour, ms=7)
    for s, m in markers.items():
        ax.plot([], [], m, color="grey", label=s)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=1)
    ax.set_ylim(bottom=-0.3)                     # (errors are never negative)
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    ax.set_xlabel("ms per edit frame (median, log scale)")
    ax.set_ylabel("max error against the float64 reference (8-bit steps)")
    ax.set_title("Run time against error (culled: budgets 0.9, 2, 4, 8 steps)")
    # below the axes, in columns: thirty scenes inside them hid the points
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, frameon=False)
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
