"""Frame time against the number of lights (1 to 10,000), per strategy, with the culled drag
frame and the float64 reference's time of each scene."""

from __future__ import annotations

import math
import time

from .. import reference as ref
from ..gpu.renderer import STRATEGIES, Renderer
from ..progress import ProgressBar
from .drag import run_drag
from .frames import median, time_frames
from .scenes import generated_scene

__all__ = ['EVERYWHERE_MOST', 'SCALING_COUNTS', 'plot_scaling', 'run_scaling', 'seed_max_lights']


SCALING_COUNTS = [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 10_000]
EVERYWHERE_MOST = 2048    # exact and windowed shade every light on every pixel: timed up to here


def run_scaling(ctx, size=(640, 360), frames: int = 3, counts=None, repeats: int = 2, reference: bool = True
                ) -> dict[str, list[tuple[int, float]]]:
    """Frame time against the number of lights, per strategy (strategies take turns within
    each repeat), and the drag frame of the culled renderer with relighting ("culled drag").
    Lights beyond a uniform block's capacity live in textures, so culled goes to 10,000;
    seed stops at what its uniform array holds, exact and windowed at EVERYWHERE_MOST.
    With ``reference``, the float64 reference's time of each scene too ("reference")."""
    seed_most = seed_max_lights(ctx)
    counts = SCALING_COUNTS if counts is None else counts
    limits = {"culled": max(counts), "exact": EVERYWHERE_MOST, "windowed": EVERYWHERE_MOST, "seed": seed_most}
    renderers = {s: Renderer(ctx, s) for s in STRATEGIES}
    out: dict[str, list[tuple[int, float]]] = {s: [] for s in STRATEGIES}
    out["culled drag"] = []
    if reference:
        out["reference"] = []
    total = len(counts) * repeats
    progress = ProgressBar(delay=0.0, unit="runs")
    done = 0
    for n in counts:
        preset = generated_scene(n, (7, 13, 20), area=max(10.0, 4 * math.sqrt(n)), seed=n)
        times: dict[str, list[float]] = {s: [] for s in out}
        for _ in range(repeats):
            progress(done, total, f"{n} lights")
            for s, r in renderers.items():
                if n <= limits[s]:
                    times[s] += time_frames(r, preset, size, frames)
            _, drag, _, _ = run_drag(Renderer(ctx, "culled"), preset, size, max(frames, 5))
            times["culled drag"] += [t / 1000.0 for t in drag]
            done += 1
        for s, t in times.items():
            if t:
                out[s].append((n, 1000 * median(t)))
        if reference:                 # the float64 reference of the same scene, once
            t0 = time.perf_counter()
            ref.render_scene(preset, size[0], size[1])
            out["reference"].append((n, 1000 * (time.perf_counter() - t0)))
    progress(done, total, "done")
    return out


def seed_max_lights(ctx) -> int:
    from ..gpu.seed import SeedRenderer

    return SeedRenderer.max_lights(ctx)


def plot_scaling(data: dict[str, list[tuple[int, float]]], path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for strategy, pts in data.items():
        ax.plot([n for n, _ in pts], [ms for _, ms in pts], "o-", label=strategy)
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("lights")
    ax.set_ylabel("ms per edit frame (median); the reference: once")
    ax.set_title("Frame time against the number of lights")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
