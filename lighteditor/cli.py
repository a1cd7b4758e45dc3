"""Command line: open the editor, render, check and bench presets."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from . import __version__

EXAMPLES = """\
examples:
  lighteditor                                 open the editor on the default preset
  lighteditor my_scene.json                   open the editor on a preset
  lighteditor render presets/three_lights.json -o out.png --size 1280x720
  lighteditor render presets/*.json -o renders/          several presets into a folder
  lighteditor render presets/spot_stage.json -o turn/ --turntable 36
  lighteditor export-gltf presets/spot_stage.json -o lights.gltf
  lighteditor import-gltf scene.glb -o imported.json
  lighteditor check presets/*.json
  lighteditor bench presets/many_lights.json --size 640x360 --frames 30
"""


BENCH_EXAMPLES = """\
examples:
  lighteditor bench presets/hundred_short.json --strategy seed
  lighteditor bench presets/hundred_short.json --strategy culled --budget 2
  lighteditor bench --suite --out-dir docs/bench
  lighteditor bench --scaling --out-dir docs/bench
"""
STRATEGY_NAMES = ("culled", "exact", "windowed", "seed")


class CliError(Exception):
    pass


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 640x360, got {text!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"size must be between 1x1 and 16384x16384, got {text!r}")
    return w, h


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="lighteditor",
        description="Edit and render ambient, directional, point and spot lights over a Phong scene.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"lighteditor {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    e = sub.add_parser("edit", help="open the editor (the default command)")
    e.add_argument("preset", nargs="?", help="preset file to open (default: the shipped one)")
    r = sub.add_parser("render", help="render presets headless to PNGs",
                       epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("presets", nargs="+", metavar="PRESET")
    r.add_argument("-o", "--output", required=True,
                   help="PNG file to write (one preset), or an existing folder (several, or --turntable)")
    r.add_argument("--size", type=_size, default=(1280, 720), help="WxH (default 1280x720)")
    r.add_argument("--samples", type=int, metavar="N", default=None,
                   help="anti-aliasing samples per pixel (default 4; 1: the exact single-sample image)")
    r.add_argument("--turntable", type=int, metavar="N",
                   help="N views around the camera's target (same distance and height)")
    g = sub.add_parser("export-gltf", help="write a preset's lights as glTF (KHR_lights_punctual)")
    g.add_argument("preset")
    g.add_argument("-o", "--output", required=True, help=".gltf or .glb file")
    gi = sub.add_parser("import-gltf", help="read the lights of a .gltf/.glb into a preset")
    gi.add_argument("gltf")
    gi.add_argument("-o", "--output", required=True, help="preset file to write")
    gi.add_argument("--into", help="add the lights to this preset (default: a new preset)")
    c = sub.add_parser("check", help="validate preset files")
    c.add_argument("presets", nargs="+")
    b = sub.add_parser("bench", help="time frames after an edit (re-pack, upload, draw, encode)",
                       epilog=BENCH_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    b.add_argument("preset", nargs="?", help="preset to time (not with --suite / --scaling)")
    b.add_argument("--size", type=_size, default=(640, 360))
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
    b.add_argument("--model", metavar="FILE", help="open a model (glTF, GLB or OBJ): load, BVH and first "
                   "frames without and with shadows, one JSON line (--write-sphere N writes FILE first)")
    b.add_argument("--write-sphere", type=int, metavar="N", help="--model: first write FILE as a GLB sphere "
                   "of about N triangles with authored normals")
    b.add_argument("--quick", action="store_true", help="a small suite (for tests)")
    b.add_argument("--repeats", type=int, default=3, help="suite: repeats of --frames (default 3)")
    b.add_argument("--out-dir", default=".", help="suite/scaling: folder for the table and plots")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = {"edit", "render", "check", "bench", "export-gltf", "import-gltf"}
    if not argv or (argv[0] not in commands and not argv[0].startswith("-")):
        argv = ["edit", *argv]
    args = _parser().parse_args(argv)
    try:
        if args.command == "render":
            return _render(args)
        if args.command == "check":
            return _check(args)
        if args.command == "bench":
            return _bench(args)
        if args.command == "export-gltf":
            return _export_gltf(args)
        if args.command == "import-gltf":
            return _import_gltf(args)
        if args.command == "edit":
            from .editor.app import run_editor

            return run_editor(args.preset)
        _parser().print_help()
        return 2
    except CliError as e:
        print(f"lighteditor: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


def _load(path: str):
    from .api import PresetError, load

    try:
        return load(path)
    except PresetError as e:
        raise CliError(str(e)) from None


def _renderer():
    """A renderer of its own (bench sets its strategy) on the API's shared headless context."""
    from .api import NoContextError, _context
    from .gpu.renderer import Renderer, RenderError

    try:
        return Renderer(_context())
    except (NoContextError, RenderError) as e:
        raise CliError(str(e)) from None


def _error_fields(stats) -> dict:
    """The JSON fields of an image's error against the reference (bench.ErrorStats)."""
    out = {"max_error_steps": stats.max_steps,
           "psnr_db": None if stats.psnr == float("inf") else round(stats.psnr, 2)}
    if stats.flip is not None:
        out["flip_mean"] = round(stats.flip, 6)
    return out


def _bench_drag(args) -> int:
    from . import bench
    from .gpu.renderer import RenderError
    from .io.images import save_png
    from .io.preset_files import save

    if args.preset is None:
        raise CliError("bench --drag needs a PRESET")
    for path in (args.out, args.out_preset):
        if path and not Path(path).parent.is_dir():
            raise CliError(f"{path}: output folder {Path(path).parent} does not exist")
    preset = _load(args.preset)
    r = _renderer()
    r.strategy, r.budget = args.strategy, args.budget
    before = (r.stats.rebuilds, r.stats.relights, r.stats.relit_pixels)    # the renderer is shared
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
    result.update({"rebuilds": rebuilds, "relights": relights,
                   "relit_fraction": round(pixels / max(1, relights * args.size[0] * args.size[1]), 4)})
    result.update(_error_fields(bench.error_stats(image, last, args.samples)))
    print(json.dumps(result))
    try:
        if args.out:
            save_png(image, args.out)
        if args.out_preset:
            save(last, args.out_preset)
    except OSError as e:
        raise CliError(str(e)) from None
    return 0


def _bench_aa(args) -> int:
    from . import bench
    from .io.resources import default_preset

    preset = _load(args.preset or str(default_preset()))
    ctx = _renderer().ctx
    print(f"GL: {ctx.info['GL_RENDERER']} (GL_MAX_SAMPLES {ctx.max_samples}), {args.size[0]}x{args.size[1]}")
    print("| method | samples | ms/frame (median) | mean error at outlines (steps) | max |")
    print("|---|---:|---:|---:|---:|")
    for row in bench.run_aa(ctx, preset, args.size, args.frames, args.repeats):
        print(f"| {row['method']} | {row['samples']} | {row['ms']:.1f} | {row['outline_mean_steps']:.3f} "
              f"| {row['outline_max_steps']} |")
    return 0


def _bench_suite(args) -> int:
    import platform

    from . import bench

    out = Path(args.out_dir)
    if not out.is_dir():
        raise CliError(f"{out}: output folder does not exist")
    r = _renderer()
    ctx = r.ctx
    machine = (f"{platform.machine()}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}; "
               f"GL: {ctx.info['GL_RENDERER']}, {ctx.info['GL_VERSION']}")
    md = [f"Machine: {machine}", f"Size: {args.size[0]}x{args.size[1]}", ""]
    if args.suite:
        rows = bench.run_suite(ctx, args.size, args.frames, args.repeats, args.quick)
        md += ["## Suite: run time against error", "", bench.table(rows), ""]
        bench.plot_suite(rows, out / "error_vs_time.png")
        md += ["![error against time](error_vs_time.png)", ""]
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
        md += ["## Frame time against the number of lights (ms per edit frame, median)", "",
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
    from .io.writes import WriteError, atomic_write

    try:
        atomic_write(out / "results.md", text + "\n")
    except WriteError as e:
        raise CliError(str(e)) from None
    print(text)
    return 0


def _render(args) -> int:
    from . import api
    from .bench import progress
    from .io.images import save_png

    out = Path(args.output)
    many = len(args.presets) > 1 or args.turntable is not None
    if args.turntable is not None and not (1 <= args.turntable <= 3600):
        raise CliError(f"--turntable must be between 1 and 3600, got {args.turntable}")
    if many and not out.is_dir():
        raise CliError(f"{out}: with several presets or --turntable, -o must be an existing folder")
    if not many:
        if out.is_dir():
            raise CliError(f"{out}: is a folder; give a .png file name")
        if not out.parent.is_dir():
            raise CliError(f"{out}: output folder {out.parent} does not exist")
    presets = [(path, _load(path)) for path in args.presets]     # all valid before any output
    jobs = []
    for path, preset in presets:
        views = turntable(preset, args.turntable) if args.turntable else [preset]
        stem = Path(path).stem
        for k, view in enumerate(views):
            if not many:
                target = out
            elif args.turntable:
                target = out / f"{stem}_{k:03d}.png"
            else:
                target = out / f"{stem}.png"
            jobs.append((path, view, target))
    _check_models(presets)
    try:
        api._context()                     # no GL: one message before any image
    except api.NoContextError as e:
        raise CliError(str(e)) from None
    for n, (path, view, target) in enumerate(jobs):
        if len(jobs) > 1:
            progress(n, len(jobs), Path(path).name)
        try:
            image = api.render(view, args.size, samples=getattr(args, "samples", None))
        except (api.RenderError, ValueError) as e:
            raise CliError(f"{path}: {e}") from None
        try:
            save_png(image, target)
        except OSError as e:
            raise CliError(str(e)) from None
    if len(jobs) > 1:
        progress(len(jobs), len(jobs), "done")
    print(f"wrote {len(jobs)} image{'s' if len(jobs) > 1 else ''} ({args.size[0]}x{args.size[1]})"
          + ("" if many else f": {out}"))
    return 0


def _check_models(presets) -> None:
    """Load each preset's model once before any output: a broken one writes nothing."""
    from .io.models import ModelError, load_mesh

    seen = set()
    for path, preset in presets:
        model = preset.model_path()
        if model is None or model in seen:
            continue
        seen.add(model)
        try:
            mesh = load_mesh(model)
        except ModelError as e:
            raise CliError(f"{path}: scene.model: {e}") from None
        for note in mesh.notes:
            print(f"lighteditor: note: {model}: {note}", file=sys.stderr)


def turntable(preset, n: int) -> list:
    """n copies of the preset with the camera turned about the vertical through its target."""
    import math

    import numpy as np

    c = preset.camera
    t = np.asarray(c.target, dtype=np.float64)
    off = np.asarray(c.position, dtype=np.float64) - t
    views = []
    for k in range(n):
        a = 2 * math.pi * k / n
        rot = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
        view = preset.copy()
        view.camera.position = tuple(float(v) for v in t + rot @ off)
        views.append(view)
    return views


def _export_gltf(args) -> int:
    from .api import export_gltf
    from .io.gltf_lights import GltfError

    preset = _load(args.preset)
    try:
        path = export_gltf(preset, args.output)
    except GltfError as e:
        raise CliError(str(e)) from None
    skipped = sum(1 for x in preset.lights if x.type == "ambient")
    print(f"wrote {path}: {len(preset.lights) - skipped} lights"
          + (f" ({skipped} ambient kept in extras: glTF has no ambient lights)" if skipped else ""))
    from .io.gltf_lights import export_report

    for line in export_report(preset.lights):      # the fit of each light (docs/interop.md)
        print(f"  {line}", file=sys.stderr)
    return 0


def _import_gltf(args) -> int:
    from .io.gltf_lights import GltfError, import_lights
    from .io.preset_files import save
    from .scene.lights import Preset
    from .scene.presets import PresetError

    try:
        lights, messages = import_lights(args.gltf)
    except GltfError as e:
        raise CliError(str(e)) from None
    for m in messages:
        print(f"  {m}", file=sys.stderr)
    preset = _load(args.into) if args.into else Preset(name=Path(args.gltf).stem)
    preset.lights += lights
    try:
        written = save(preset, args.output)
    except PresetError as e:
        raise CliError(str(e)) from None
    print(f"wrote {written.describe()}: {len(lights)} lights from {args.gltf}")
    return 0


def _check(args) -> int:
    from .api import PresetError, load
    from .io.models import ModelError, load_mesh

    bad = 0
    for path in args.presets:
        try:
            p = load(path)
            extra = ""
            if p.scene == "model":
                mesh = load_mesh(p.model_path())
                extra = f", model {p.model}: {len(mesh.indices) // 3} triangles"
            print(f"{path}: ok ({len(p.lights)} lights{extra})")
            for note in mesh.notes if p.scene == "model" else ():
                print(f"{path}: note: {p.model}: {note}")
        except PresetError as e:
            print(f"lighteditor: {e}", file=sys.stderr)
            bad += 1
        except ModelError as e:
            print(f"lighteditor: {path}: scene.model: {e}", file=sys.stderr)
            bad += 1
    return 1 if bad else 0


def _bench_model(args) -> int:
    from . import bench_model
    from .io.models import ModelError

    if args.write_sphere:
        bench_model.sphere_glb(args.model, args.write_sphere)
    try:
        print(json.dumps(bench_model.model_bench(_renderer().ctx, args.model, args.size)))
    except ModelError as e:
        raise CliError(str(e)) from None
    return 0


def _bench(args) -> int:
    from . import bench
    from .gpu.renderer import MAX_SAMPLES, RenderError, read_rgb8
    from .io.images import save_png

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
    if args.drag:
        return _bench_drag(args)
    if args.suite or args.scaling or args.precision:
        return _bench_suite(args)
    if args.preset is None:
        raise CliError("bench needs a PRESET (or --suite / --scaling)")
    if args.out and not Path(args.out).parent.is_dir():
        raise CliError(f"{args.out}: output folder {Path(args.out).parent} does not exist")
    preset = _load(args.preset)
    r = _renderer()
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
    result.update(_error_fields(bench.error_stats(read_rgb8(fbo), preset, args.samples)))
    print(json.dumps(result))
    if args.out:
        try:
            save_png(read_rgb8(fbo), args.out)
        except OSError as e:
            raise CliError(str(e)) from None
    return 0

