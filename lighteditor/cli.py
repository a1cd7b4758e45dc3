"""Command line: open the editor, render, check and bench presets."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from . import __version__

EXAMPLES = """\
examples:
  lighteditor                                 open the editor on the default preset
  lighteditor my_scene.json                   open the editor on a preset
  lighteditor render presets/three_lights.json -o out.png --size 1280x720
  lighteditor check presets/*.json
  lighteditor bench presets/many_lights.json --size 640x360 --frames 30
"""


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
    r = sub.add_parser("render", help="render a preset headless to a PNG",
                       epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("preset")
    r.add_argument("-o", "--output", required=True, help="PNG file to write")
    r.add_argument("--size", type=_size, default=(1280, 720), help="WxH (default 1280x720)")
    c = sub.add_parser("check", help="validate preset files")
    c.add_argument("presets", nargs="+")
    b = sub.add_parser("bench", help="time frames after an edit (re-pack, upload, draw, encode)")
    b.add_argument("preset")
    b.add_argument("--size", type=_size, default=(640, 360))
    b.add_argument("--frames", type=int, default=30)
    b.add_argument("--out", help="save the last timed frame as PNG")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = {"edit", "render", "check", "bench"}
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
    from .presets import PresetError, load

    try:
        return load(path)
    except PresetError as e:
        raise CliError(str(e)) from None


def _renderer():
    from .renderer import RenderError, Renderer, create_headless_context

    try:
        return Renderer(create_headless_context())
    except RenderError as e:
        raise CliError(str(e)) from None


def _render(args) -> int:
    from .images import save_png
    from .renderer import RenderError

    out = Path(args.output)
    if not out.parent.is_dir():
        raise CliError(f"{out}: output folder {out.parent} does not exist")
    if out.is_dir():
        raise CliError(f"{out}: is a folder; give a .png file name")
    preset = _load(args.preset)
    try:
        image = _renderer().render_image(preset, args.size)
    except RenderError as e:
        raise CliError(f"{args.preset}: {e}") from None
    try:
        save_png(image, out)
    except OSError as e:
        raise CliError(f"{out}: cannot write: {e.strerror or e}") from None
    print(f"wrote {out} ({args.size[0]}x{args.size[1]})")
    return 0


def _check(args) -> int:
    from .presets import PresetError, load

    bad = 0
    for path in args.presets:
        try:
            p = load(path)
            print(f"{path}: ok ({len(p.lights)} lights)")
        except PresetError as e:
            print(f"lighteditor: {e}", file=sys.stderr)
            bad += 1
    return 1 if bad else 0


def _bench(args) -> int:
    from .images import save_png
    from .renderer import RenderError, read_rgb8

    if args.frames < 1:
        raise CliError(f"--frames must be >= 1, got {args.frames}")
    if args.out and not Path(args.out).parent.is_dir():
        raise CliError(f"{args.out}: output folder {Path(args.out).parent} does not exist")
    preset = _load(args.preset)
    r = _renderer()
    try:
        r.render_image(preset, args.size)  # warm-up: compile, allocate
        r.finish()
        times = []
        for _ in range(args.frames):
            t0 = time.perf_counter()
            r.mark_dirty()
            fbo = r.render_frame(preset, args.size)
            r.finish()
            times.append(time.perf_counter() - t0)
    except RenderError as e:
        raise CliError(f"{args.preset}: {e}") from None
    times.sort()
    median = times[len(times) // 2] if len(times) % 2 else 0.5 * sum(times[len(times) // 2 - 1:][:2])
    print(json.dumps({"ms_per_frame": round(1000 * sum(times) / len(times), 4),
                      "median_ms": round(1000 * median, 4), "frames": args.frames,
                      "size": list(args.size), "renderer": r.ctx.info["GL_RENDERER"]}))
    if args.out:
        try:
            save_png(read_rgb8(fbo), args.out)
        except OSError as e:
            raise CliError(f"{args.out}: cannot write: {e.strerror or e}") from None
    return 0

