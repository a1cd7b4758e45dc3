"""``lighteditor bench``: its arguments and its modes (a preset's edit frames, --drag,
--aa, --suite / --scaling / --precision, --model, --orbit), each printing one JSON line or
writing the suite's tables and plots."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from .common import CliError, load_preset, renderer, size_arg

__all__ = ["STRATEGY_NAMES", "add_bench_parser", "run_bench"]

BENCH_EXAMPLES = """\
examples:
  lighteditor bench presets/hundred_short.json --strategy seed
  lighteditor bench presets/hundred_short.json --strategy culled --budget 2
  lighteditor bench --suite --out-dir docs/bench
  lighteditor bench --scaling --out-dir docs/bench
"""
STRATEGY_NAMES = ("culled", "exact", "windowed", "seed")


def add_bench_parser(sub) -> None:
    b = sub.add_parser("bench", help="time frames after an edit (re-pack, upload, draw, encode)",
                       epilog=BENCH_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    b.add_argument("preset", nargs="?", help="preset to time (not with --suite / --scaling)")
    b.add_argument("--size", type=size_arg, default=(640, 360))
    b.add_argument("--frames", type=int, default=30)
    b.add_argument("--out", help="save the last timed frame as PNG")
    b.add_argument("--samples", type=int, default=1, metavar="N",
                   help="anti-aliasing samples per pixel (default 1: as the seed design)")
    b.add_argument("--strategy", choices=STRATEGY_NAMES, default="culled",
                   help="culled (default, exact within the budget), exact (no culling), "
                        "windowed (inexact fast end), seed (the course's design, the baseline)")
    b.add_argument("--budget", type=float, default=0.9,
                   help="culling error budget in steps of 8 bits (default 0.9: within 1 step)")
    b.add_argument("--suite", action="store_true",
                   help="every strategy over a set of scenes and budgets: table and plot")
    b.add_argument("--scaling", action="store_true", help="frame time against the number of lights")
    b.add_argument("--precision", action="store_true",
                   help="error against the camera's distance (float32 range)")
    b.add_argument("--drag", action="store_true",
                   help="drag one light (--light K, default the first enabled point or spot light): "
                        "every frame moves it a step and relights, as the editor does")
    b.add_argument("--light", type=int, metavar="K", help="--drag: the light to move (index in the preset)")
    b.add_argument("--out-preset", metavar="JSON", help="--drag: save the preset as it was for the last frame")
    b.add_argument("--aa", action="store_true",
                   help="anti-aliasing: jittered passes against hardware MSAA, time and outline error "
                        "(PRESET, default the shipped three_lights)")
    b.add_argument("--model", metavar="FILE", help="open a model (glTF, GLB, OBJ or a USD stage): load, BVH and first "
                   "frames without and with shadows, one JSON line (--write-sphere N writes FILE first)")
    b.add_argument("--write-sphere", type=int, metavar="N", help="--model: first write FILE as a GLB sphere "
                   "of about N triangles with authored normals")
    b.add_argument("--orbit", action="store_true",
                   help="orbit the camera a little each frame at the resolution that holds "
                        "--frame-budget, then the frame at rest (exact); beside a --drag of one light")
    b.add_argument("--no-error", action="store_true",
                   help="time only: skip the float64 reference behind the error fields (says so in the JSON)")
    b.add_argument("--frame-budget", type=float, default=33.0, metavar="MS",
                   help="--orbit: the frame budget in ms (default 33, the editor's)")
    b.add_argument("--move", choices=("orbit", "pan", "zoom"), default="orbit",
                   help="--orbit: how the camera moves each frame (default orbit)")
    b.add_argument("--passes-timing", action="store_true",
                   help="PRESET or --drag: where the time goes, pass by pass (ctx.finish() around each, in "
                        "frames of their own after the timed ones): passes_ms, medians")
    b.add_argument("--path", choices=("auto", "relight", "full"), default="auto",
                   help="--drag: relight or draw whole each edit frame (default auto: the cheaper, measured)")
    b.add_argument("--profiles", action="store_true",
                   help="the preset with its IES profiles and with them cleared, side by side (medians, ratio)")
    b.add_argument("--audit", action="store_true",
                   help="PRESET: also the lights shaded per pixel against the lights visible per pixel and "
                   "those with no visible effect (docs/audit.md: each light drawn alone over its footprint)")
    b.add_argument("--quick", action="store_true", help="a small suite (for tests)")
    b.add_argument("--repeats", type=int, default=3, help="suite: repeats of --frames (default 3)")
    b.add_argument("--out-dir", default=".", help="suite/scaling: folder for the table and plots")


def _error_fields(stats) -> dict:
    """The JSON fields of an image's error against the reference (bench.ErrorStats)."""
    out = {"max_error_steps": stats.max_steps,
           "psnr_db": None if stats.psnr == float("inf") else round(stats.psnr, 2),
           "reference_ms": round(stats.reference_ms, 1)}
    if stats.flip is not None:
        out["flip_mean"] = round(stats.flip, 6)
    return out


def _errors(args, stats) -> dict:
    """The error fields, or (--no-error) a field saying they were not computed."""
    if getattr(args, "no_error", False):
        return {"error_fields": "not computed (--no-error)"}
    return _error_fields(stats())


def _check_outputs(args) -> None:
    """--out and --out-preset name files in folders that exist (checked before any frame)."""
    for path in (args.out, args.out_preset):
        if path and not Path(path).parent.is_dir():
            raise CliError(f"{path}: output folder {Path(path).parent} does not exist")


def _report(result: dict, image, last, samples: int, args) -> int:
    """Print the JSON line with the image's error fields; write --out and --out-preset."""
    from .. import bench
    from ..io.images import save_png
    from ..io.preset_files import save

    result.update(_errors(args, lambda: bench.error_stats(image, last, samples)))
    print(json.dumps(result))
    try:
        if args.out:
            save_png(image, args.out)
        if args.out_preset:
            save(last, args.out_preset)
    except OSError as e:
        raise CliError(str(e)) from None
    return 0


def _preset_and_renderer(args, mode: str):
    """The preset a ``mode`` run needs (one line when it is missing), its --out and
    --out-preset folders checked before any frame, and the renderer."""
    if args.preset is None:
        raise CliError(f"bench {mode} needs a PRESET")
    _check_outputs(args)
    return load_preset(args.preset), renderer()


def _bench_drag(args) -> int:
    from .. import bench
    from ..gpu.renderer import RenderError

    preset, r = _preset_and_renderer(args, "--drag")
    r.strategy, r.budget = args.strategy, args.budget
    before = (r.stats.rebuilds, r.stats.relights, r.stats.relit_pixels)    # the renderer is shared
    chosen = r.stats.chosen_full
    r.chooser.force = None if args.path == "auto" else args.path
    try:
        first, times, image, last = bench.run_drag(r, preset, args.size, args.frames, args.light, args.samples)
    except ValueError as e:
        raise CliError(f"{args.preset}: {e}") from None
    except RenderError as e:
        raise CliError(f"{args.preset}: {e}") from None
    index = bench.drag_light_index(preset, args.light)
    result = {"ms_per_frame": round(bench.median(times), 4), "first_frame_ms": round(first, 4),
              "mean_ms": round(sum(times) / len(times), 4), "frames": args.frames, "size": list(args.size),
              "strategy": args.strategy, "budget": args.budget, "samples": args.samples, "light": index,
              "lights": len(preset.lights), "renderer": r.ctx.info["GL_RENDERER"]}
    rebuilds, relights, pixels = (now - then for now, then in
                                  zip((r.stats.rebuilds, r.stats.relights, r.stats.relit_pixels), before))
    result.update({"rebuilds": rebuilds, "relights": relights, "full_frames_chosen": r.stats.chosen_full - chosen,
                   "path": args.path,
                   "relit_fraction": round(pixels / max(1, relights * args.size[0] * args.size[1]), 4)})
    if args.passes_timing:
        result["passes_ms"] = _passes(r, lambda: bench.run_drag(r, preset, args.size, args.frames, args.light,
                                                                args.samples))
    return _report(result, image, last, args.samples, args)


def _passes(r, run) -> dict:
    """Medians of each pass's ms over the frames ``run`` draws with the clock on."""
    r.clock.on = True
    r.clock.frames.clear()
    try:
        run()
    finally:
        r.clock.on = False
    return r.clock.medians()


def _bench_aa(args) -> int:
    from .. import bench
    from ..io.resources import default_preset

    preset = load_preset(args.preset or str(default_preset()))
    ctx = renderer().ctx
    print(f"GL: {ctx.info['GL_RENDERER']} (GL_MAX_SAMPLES {ctx.max_samples}), {args.size[0]}x{args.size[1]}")
    print("| method | samples | ms/frame (median) | mean error at outlines (steps) | max |")
    print("|---|---:|---:|---:|---:|")
    for row in bench.run_aa(ctx, preset, args.size, args.frames, args.repeats):
        print(f"| {row['method']} | {row['samples']} | {row['ms']:.1f} | {row['outline_mean_steps']:.3f} "
              f"| {row['outline_max_steps']} |")
    return 0


def _bench_suite(args) -> int:
    import platform

    from .. import bench

    out = Path(args.out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)     # (as `render -o` makes its folder)
    except OSError as e:
        raise CliError(f"{out}: cannot make the output folder: {e.strerror or e}") from None
    if not out.is_dir():
        raise CliError(f"{out}: not a folder")
    r = renderer()
    ctx = r.ctx
    machine = (f"{platform.machine()}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}; "
               f"GL: {ctx.info['GL_RENDERER']}, {ctx.info['GL_VERSION']}")
    md = [f"Machine: {machine}", f"Size: {args.size[0]}x{args.size[1]}", ""]
    if args.suite:
        rows = bench.run_suite(ctx, args.size, args.frames, args.repeats, args.quick)
        md += ["## Suite: run time against error", "", bench.table(rows), ""]
        bench.plot_suite(rows, out / "error_vs_time.png")
        md += ["![error against time](error_vs_time.png)", ""]
        from ..bench.complexity import complexity_table, run_complexity

        md += ["## Lights shaded per pixel against lights visible per pixel (docs/audit.md)", "",
               complexity_table(run_complexity(ctx, bench.suite_scenes(args.quick), args.size)), ""]
        from ..bench import orbit

        orbits = orbit.run_orbit_rows(ctx, bench.suite_scenes(args.quick), args.size, max(args.frames, 30))
        md += ["## Orbiting the camera (culled, adaptive resolution) at three budgets, beside dragging one light",
               "", orbit.orbit_table(orbits), ""]
        cost = bench.run_upload_cost(ctx, n=12 if args.quick else 100)
        md += ["## CPU cost of getting the lights to the GPU after an edit", "",
               f"{12 if args.quick else 100} lights, median of 50: seed design (every field by name) "
               f"{cost['seed']:.3f} ms; ours, exact (pack + one write per array) {cost['exact']:.3f} ms "
               f"({cost['seed'] / cost['exact']:.1f}x less); culled (pack, cull, upload lists) "
               f"{cost['culled']:.3f} ms.", ""]
    if args.scaling:
        data = bench.run_scaling(ctx, args.size, frames=max(1, min(args.frames, 3)),
                                 counts=[1, 2, 4, 8, 16] if args.quick else None)
        bench.plot_scaling(data, out / "scaling.png")
        strategies = list(data)
        md += ["## Frame time against the number of lights (ms per edit frame, median; \"reference\": "
               "the float64 reference of the same scene, once, wall clock)", "",
               "| lights | " + " | ".join(strategies) + " |", "|---:|" + "---:|" * len(strategies)]
        counts = sorted({n for pts in data.values() for n, _ in pts})
        cell = {(s, n): ms for s, pts in data.items() for n, ms in pts}
        for n in counts:
            md.append(f"| {n} | " + " | ".join(f"{cell[(s, n)]:.1f}" if (s, n) in cell else "-"
                                                for s in strategies) + " |")
        md += ["", "![scaling](scaling.png)", ""]
    if args.precision:
        rows = bench.run_precision(ctx, distances=(10, 1e3, 1e6) if args.quick else
                                   (10, 100, 1e3, 1e4, 1e5, 1e6))
        md += ["## Precision: max error against the camera's distance", "",
               "| camera distance | strategy | max error, all continuous pixels | max error, float32-smooth pixels | smooth share |",
               "|---:|---|---:|---:|---:|"]
        md += [f"| {d:g} | {s} | {a} | {b} | {f:.1%} |" for d, s, a, b, f in rows]
        md += [""]
    text = "\n".join(md)
    from ..io.writes import WriteError, atomic_write

    try:
        atomic_write(out / "results.md", text + "\n")
    except WriteError as e:
        raise CliError(str(e)) from None
    print(text)
    return 0


def _bench_orbit(args) -> int:
    from .. import bench
    from ..bench import orbit
    from ..gpu.renderer import RenderError

    preset, r = _preset_and_renderer(args, "--orbit")
    try:
        _, drag, _, _ = bench.run_drag(r, preset, args.size, args.frames)
        times, scales, rest, image, last = orbit.run_orbit(r, preset, args.size, args.frames, args.frame_budget,
                                                           args.move)
    except RenderError as e:
        raise CliError(f"{args.preset}: {e}") from None
    result = orbit.summary(times, scales, rest, args.frame_budget)
    result["move"] = args.move
    drag_ms = bench.median(drag)
    result.update({"drag_ms_per_frame": round(drag_ms, 4), "orbit_over_drag": round(result["ms_per_frame"] / drag_ms, 3),
                   "frames": args.frames, "size": list(args.size), "frame_budget_ms": args.frame_budget,
                   "renderer": r.ctx.info["GL_RENDERER"]})
    return _report(result, image, last, 1, args)


def _bench_profiles(args) -> int:
    from ..bench.profiles import run_profiles
    from ..gpu.renderer import RenderError

    preset, r = _preset_and_renderer(args, "--profiles")
    r.strategy, r.budget = args.strategy, args.budget
    try:
        result = run_profiles(r, preset, args.size, args.frames, args.repeats)
    except (RenderError, ValueError) as e:
        raise CliError(f"{args.preset}: {e}") from None
    result.update({"strategy": args.strategy, "frames": args.frames, "repeats": args.repeats,
                   "size": list(args.size), "renderer": r.ctx.info["GL_RENDERER"]})
    print(json.dumps(result))
    return 0


def _bench_model(args) -> int:
    from ..bench import model as bench_model
    from ..io.models import ModelError

    if args.write_sphere is not None:
        if args.write_sphere < 1:
            raise CliError(f"--write-sphere must be at least 1 triangle, got {args.write_sphere}")
        try:
            bench_model.sphere_glb(args.model, args.write_sphere)
        except OSError as e:
            raise CliError(f"{args.model}: cannot write: {e.strerror or e}") from None
    try:
        print(json.dumps(bench_model.model_bench(renderer().ctx, args.model, args.size)))
    except ModelError as e:
        raise CliError(str(e)) from None
    return 0


def run_bench(args) -> int:
    from .. import bench
    from ..gpu.renderer import MAX_SAMPLES, RenderError, read_rgb8
    from ..io.images import save_png

    if args.frames < 1:
        raise CliError(f"--frames must be >= 1, got {args.frames}")
    if not args.budget > 0:
        raise CliError(f"--budget must be > 0 steps, got {args.budget}")
    if not 1 <= args.samples <= MAX_SAMPLES:
        raise CliError(f"--samples must be between 1 and {MAX_SAMPLES}, got {args.samples}")
    if args.aa:
        return _bench_aa(args)
    if args.model:
        return _bench_model(args)
    if args.orbit:
        return _bench_orbit(args)
    if args.drag:
        return _bench_drag(args)
    if args.profiles:
        return _bench_profiles(args)
    if args.suite or args.scaling or args.precision:
        return _bench_suite(args)
    if args.preset is None:
        raise CliError("bench needs a PRESET (or --suite / --scaling)")
    if args.out and not Path(args.out).parent.is_dir():
        raise CliError(f"{args.out}: output folder {Path(args.out).parent} does not exist")
    preset = load_preset(args.preset)
    r = renderer()
    r.strategy, r.budget = args.strategy, args.budget
    try:
        times = bench.time_frames(r, preset, args.size, args.frames, warmup=1, samples=args.samples)
        fbo = r.render_frame(preset, args.size, args.samples)
    except RenderError as e:
        raise CliError(f"{args.preset}: {e}") from None
    result = {"ms_per_frame": round(1000 * sum(times) / len(times), 4),
              "median_ms": round(1000 * bench.median(times), 4), "frames": args.frames,
              "size": list(args.size), "strategy": args.strategy, "budget": args.budget,
              "samples": args.samples,
              "shadows": sum(1 for x in preset.lights if getattr(x, "cast_shadows", False) and x.enabled),
              "lights": len(preset.lights), "renderer": r.ctx.info["GL_RENDERER"]}
    if args.passes_timing:
        result["passes_ms"] = _passes(r, lambda: bench.time_frames(r, preset, args.size, args.frames, warmup=0,
                                                                   samples=args.samples))
    result.update(_errors(args, lambda: bench.error_stats(read_rgb8(fbo), preset, args.samples)))
    if args.audit:
        from ..bench.complexity import complexity_fields

        result.update(complexity_fields(r, preset, args.size))  # what it shades against what shows (docs/audit.md)
    print(json.dumps(result))
    if args.out:
        try:
            save_png(read_rgb8(fbo), args.out)
        except OSError as e:
            raise CliError(str(e)) from None
    return 0
