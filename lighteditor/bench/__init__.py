"""Benchmarks: run time against error for every rendering strategy.

Every figure comes from running: frames are timed with a wall clock around
``ctx.finish()`` (GL timer queries read wrong on llvmpipe), after a warm-up, with
several repeats, and reported as medians. Each timed frame does what the editor does
after an edit: one light changes, then re-pack (and re-cull), upload, draw, encode.
``model`` times opening a user's model; ``orbit`` navigating with adaptive resolution.

May import: ``scene``, ``io``, ``gpu``, ``reference`` (the error fields) and ``placement``;
never ``editor`` or ``api`` (``orbit`` moves the camera as editor/navigation.py does, with
its own few lines).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import reference as ref
from ..gpu.renderer import STRATEGIES, Renderer, read_rgb8
from ..io.progress import ProgressBar
from ..scene.lights import AmbientLight, Attenuation, Camera, Material, PointLight, Preset, SpotLight
from .scenes import drag_light_index, few_lights, generated_scene, only_light, suite_scenes

__all__ = ["drag_light_index", "few_lights", "generated_scene", "only_light", "run_drag", "run_suite",
           "suite_scenes", "time_frames"]

BUDGETS = (0.9, 2.0, 4.0, 8.0)


def nudge(preset: Preset, frame: int) -> None:
    """An edit that changes one light (alternately up and down by a hair), as a slider does."""
    if preset.lights:
        light = preset.lights[frame % len(preset.lights)]
        light.intensity = light.intensity * (1.0 + (1e-7 if frame % 2 else -1e-7))


def nudge_camera(preset: Preset, frame: int) -> None:
    """A camera move (a hair sideways, alternately): every view-dependent result is new."""
    c = preset.camera
    c.position = (c.position[0] + (1e-4 if frame % 2 else -1e-4), c.position[1], c.position[2])


def time_frames(renderer: Renderer, preset: Preset, size, frames: int, warmup: int = 1,
                samples: int = 1, edit=nudge) -> list[float]:
    """Wall-clock seconds of ``frames`` edit frames (after ``warmup`` untimed ones); ``edit``
    changes the preset before each (default: one light's intensity by a hair). Each frame is
    opened and closed on the renderer's pass clock (gpu/timing.py: nothing unless it is on)."""
    preset = preset.copy()
    times = []
    for i in range(warmup + frames):
        t0 = time.perf_counter()
        renderer.clock.begin()
        edit(preset, i)
        renderer.mark_dirty()
        renderer.render_frame(preset, size, samples)
        renderer.finish()
        renderer.clock.end()
        if i >= warmup:
            times.append(time.perf_counter() - t0)
    return times


def median(values) -> float:
    return float(np.median(np.asarray(values))) if len(values) else float("nan")


@dataclass
class ErrorStats:
    max_steps: int
    psnr: float
    flip: float | None
    reference_ms: float = 0.0     # what the float64 reference took (wall clock)


_REFERENCE: list = [None, None, 0.0]     # the last reference: (key, image, ms)


def error_stats(image: np.ndarray, preset: Preset, samples: int = 1, shadows: bool = True) -> ErrorStats:
    """Against the float64 reference of the whole scene (ray-cast, with shadows), over the
    pixels it can check (away from outlines, shadow boundaries and hard spot edges). A
    reference that takes more than 2 s shows a progress bar on stderr."""

    from ..scene.presets import dumps

    h, w = image.shape[:2]
    key = (dumps(preset), str(preset.model_path()), w, h, samples, shadows)
    if _REFERENCE[0] != key:            # every strategy's image of one scene: one reference
        t0 = time.perf_counter()
        expected = ref.render_scene(preset, w, h, samples=samples, shadows=shadows,
                                    progress=ProgressBar(f"reference of {preset.name}"))
        _REFERENCE[:] = [key, expected, 1000 * (time.perf_counter() - t0)]
    expected, reference_ms = _REFERENCE[1], _REFERENCE[2]
    diff = np.abs(image.astype(int) - expected.image8.astype(int)).max(axis=2)
    mask = expected.reliable
    max_steps = int(diff[mask].max()) if mask.any() else 0
    mse = float(np.mean((image.astype(float) - expected.image8.astype(float)) ** 2))
    psnr = float("inf") if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)
    flip = None
    try:
        import flip_evaluator

        _, flip, _ = flip_evaluator.evaluate(expected.image8.astype(np.float32) / 255.0,
                                             image.astype(np.float32) / 255.0, "LDR")
        flip = float(flip)
    except ImportError:
        pass
    return ErrorStats(max_steps, psnr, flip, reference_ms)


# ---- runs -----------------------------------------------------------------------------------
@dataclass
class Row:
    scene: str
    strategy: str
    budget: float | None
    lights: int
    ms: float
    speedup: float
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
        # a model's shadows keep their rays through a light's edit (gpu/shadow_cache.py): its
        # frames with a camera move, which traces every ray again, are timed too
        edits = [("", nudge)] + ([(": camera moved", nudge_camera)] if _model_casts(preset) else [])
        for suffix, edit in edits:
            renderers = [Renderer(ctx, s, b if b is not None else 0.9) for s, b in plans]
            times: list[list[float]] = [[] for _ in plans]
            for _ in range(repeats):
                progress(done, total, preset.name + suffix)
                for k, r in enumerate(renderers):
                    times[k] += time_frames(r, preset, size, frames, edit=edit)
                done += 1
            seed_ms = 1000 * median(times[0])
            for (strategy, budget), r, t in zip(plans, renderers, times):
                ms = 1000 * median(t)
                image = read_rgb8(r.render_frame(preset, size))
                rows.append(Row(preset.name + suffix, strategy, budget, len(preset.lights), ms, seed_ms / ms,
                                error_stats(image, preset)))
        rows += _drag_rows(ctx, preset, plans, size, frames, repeats)
    progress(done, total, "done")
    return rows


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
    times: list[list[float]] = [[] for _ in plans]
    last: list = [None] * len(plans)
    for _ in range(repeats):
        for k, r in enumerate(renderers):
            _, t, image, moved = run_drag(r, preset, size, frames)
            times[k] += t
            last[k] = (image, moved)
    seed_ms = median(times[0])
    return [Row(f"{preset.name}: drag", strategy, budget, len(preset.lights), median(t), seed_ms / median(t),
                error_stats(last[k][0], last[k][1]))
            for k, ((strategy, budget), t) in enumerate(zip(plans, times))]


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


# ---- output -------------------------------------------------------------------------------
def table(rows: list[Row]) -> str:
    lines = ["| scene | lights | strategy | budget (steps) | ms/frame | speed-up vs seed | max error (steps) | PSNR (dB) | FLIP mean |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        e = r.error
        err = "-" if e is None else str(e.max_steps)
        psnr = "-" if e is None else ("inf" if math.isinf(e.psnr) else f"{e.psnr:.1f}")
        flip = "-" if e is None or e.flip is None else f"{e.flip:.5f}"
        budget = "-" if r.budget is None else f"{r.budget:g}"
        lines.append(f"| {r.scene} | {r.lights} | {r.strategy} | {budget} | {r.ms:.1f} | "
                     f"{r.speedup:.2f}x | {err} | {psnr} | {flip} |")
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


def run_upload_cost(ctx, n: int = 100, repeats: int = 50) -> dict[str, float]:
    """CPU milliseconds to get n edited lights to the GPU: our pack + one write per array
    (exact and culled: the latter with its light lists) against the seed design's
    setting of every field by name."""
    preset = generated_scene(n)
    out = {}
    for strategy in ("exact", "culled"):
        r = Renderer(ctx, strategy)
        r.render_frame(preset, (64, 36))
        r._aspect = 64 / 36
        ts = []
        for i in range(repeats):
            nudge(preset, i)
            t0 = time.perf_counter()
            r.mark_dirty()
            r._update(preset)
            ts.append(time.perf_counter() - t0)
        out[strategy] = 1000 * median(ts)
    seed = Renderer(ctx, "seed")._seed_renderer()
    prog = seed.program(n)
    ts = []
    for i in range(repeats):
        nudge(preset, i)
        t0 = time.perf_counter()
        seed.set_uniforms(prog, preset)
        ts.append(time.perf_counter() - t0)
    out["seed"] = 1000 * median(ts)
    return out


def precision_scene(distance: float) -> Preset:
    """The plane seen from ``distance`` away, zoomed so that it fills the view, with a
    short-range point light and a spot light half a unit to a few units above it."""
    fov = math.degrees(2 * math.atan(45.0 / distance))
    return Preset(scene="plane", name=f"camera {distance:g} away",
                  camera=Camera(position=(0.0, 0.8 * distance, 0.6 * distance), fov_y_deg=fov,
                                near=max(1e-3, distance - 200), far=distance + 200),
                  material=Material(specular=(0.5, 0.5, 0.5), shininess=64),
                  lights=[PointLight(color=(1, 0.7, 0.4), position=(3, 0.5, 2), attenuation=Attenuation.ogre(7)),
                          SpotLight(color=(0.4, 0.7, 1), position=(-5, 3, 0), direction=(0.2, -1, 0),
                                    attenuation=Attenuation.ogre(20), inner_cone_deg=30, outer_cone_deg=50),
                          AmbientLight(color=(0.02, 0.02, 0.02))])


def run_precision(ctx, size=(320, 180), distances=(10, 100, 1e3, 1e4, 1e5, 1e6)) -> list[tuple]:
    """Max error (8-bit steps, pixels where the reference is smooth at float32 scale and
    where it is merely continuous) against the camera's distance, per strategy."""
    rows = []
    for d in distances:
        preset = precision_scene(d)
        expected = ref.render_plane(preset, *size)
        smooth = ref.smooth_mask(preset, *size)
        for strategy in ("culled", "seed"):
            image = Renderer(ctx, strategy).render_image(preset, size)
            diff = np.abs(image.astype(int) - expected.image8.astype(int)).max(axis=2)
            rows.append((d, strategy, int(diff[expected.reliable].max()),
                         int(diff[smooth].max()) if smooth.any() else 0, float(smooth.mean())))
    return rows


# ---- anti-aliasing: jittered passes against hardware MSAA -------------------------------------
def run_aa(ctx, preset: Preset, size=(640, 360), frames: int = 5, repeats: int = 3) -> list[dict]:
    """Frame time and outline quality of the shipped anti-aliasing (the mean of N jittered
    passes) against hardware MSAA with N samples (draw into a multisampled float target,
    resolve). Quality: the mean error in steps at object outlines against the reference
    averaged over N samples; MSAA's coverage cannot see the impostor spheres' outlines
    (their fragments are discarded whole), so it measures what MSAA would give here."""
    r = Renderer(ctx)
    rows = []
    for n in (1, 4, 8):
        expected = ref.render_scene(preset, *size, samples=n) if n > 1 else ref.render_scene(preset, *size)
        outline = ref._edges(ref.primary_hits(preset, ref.Geometry.of(preset), *size).obj[..., None])
        plans = [("jittered passes", n)] + ([("hardware MSAA", n)] if 1 < n <= ctx.max_samples else [])
        times = {p: [] for p in plans}
        images = {}
        for _ in range(repeats):
            for plan in plans:
                for i in range(frames + 1):
                    t0 = time.perf_counter()
                    nudge(preset, i)
                    r.mark_dirty()
                    fbo = (_msaa_frame(r, preset, size, n) if plan[0] == "hardware MSAA"
                           else r.render_frame(preset, size, n))
                    r.finish()
                    if i:
                        times[plan].append(time.perf_counter() - t0)
                images[plan] = read_rgb8(fbo)
        for plan in plans:
            diff = np.abs(images[plan].astype(int) - expected.image8.astype(int)).max(axis=2)
            rows.append({"method": plan[0], "samples": n, "ms": 1000 * median(times[plan]),
                         "outline_mean_steps": float(diff[outline].mean()),
                         "outline_max_steps": int(diff[outline].max())})
    return rows


def _msaa_frame(r: Renderer, preset: Preset, size, samples: int):
    """One frame through a multisampled float target (measurement only)."""
    key = (size, samples)
    if getattr(r, "_msaa_key", None) != key:
        colour = r.ctx.renderbuffer(size, 4, samples=samples, dtype="f4")
        depth = r.ctx.depth_renderbuffer(size, samples=samples)
        r._msaa = r.ctx.framebuffer(color_attachments=[colour], depth_attachment=depth)
        r._msaa_key = key
    tex, _, single = r._radiance_target(size)
    r._aspect = size[0] / size[1]
    r.draw_pass(preset, r._update(preset), size, r._msaa, tex)     # the usual pass, multisampled
    r.ctx.copy_framebuffer(single, r._msaa)                         # resolve into the float target
    out = r.offscreen_target(size)
    r.encode_to(out, preset.encoding, exposure_ev=preset.exposure_ev)
    return out


# ---- dragging one light ------------------------------------------------------------------------
def drag_step(preset: Preset, index: int, frame: int, start) -> None:
    """Light ``index`` at frame ``frame`` of a gizmo drag: a small circle (radius 0.4 world
    units, 64 frames a turn) around where it started."""
    a = 2.0 * math.pi * frame / 64.0
    x0, y0, z0 = start
    preset.lights[index].position = (x0 + 0.4 * math.sin(a), y0, z0 + 0.4 * (1.0 - math.cos(a)))


def run_drag(renderer: Renderer, preset: Preset, size, frames: int = 30, light: int | None = None,
             samples: int = 1):
    """Time ``frames`` drag frames of one light: each moves it a step, then does what the
    editor does for that edit (relight or re-render, encode, ``ctx.finish()``). The preset is
    opened first (one untimed frame). Returns (first frame ms, per-frame ms list, the last
    frame's RGB image, the preset as it was for that frame)."""
    preset = preset.copy()
    index = drag_light_index(preset, light)
    start = tuple(preset.lights[index].position)
    out = renderer.offscreen_target(size)

    def frame():
        renderer.clock.begin()
        if samples > 1:
            renderer.draw_samples(preset, size, samples)
        else:
            renderer.draw_edit(preset, size, {index})      # the editor's commands say which light
        renderer.encode_to(out, preset.encoding, exposure_ev=preset.exposure_ev)
        renderer.finish()
        renderer.clock.end()

    frame()                                    # the preset as opened
    times = []
    for i in range(frames + 1):
        t0 = time.perf_counter()
        drag_step(preset, index, i + 1, start)
        frame()
        times.append(time.perf_counter() - t0)
    return 1000 * times[0], [1000 * t for t in times[1:]], read_rgb8(out), preset
