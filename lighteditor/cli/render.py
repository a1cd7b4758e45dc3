"""``lighteditor render``: presets headless to 8-bit sRGB PNG or linear OpenEXR (the
name's extension decides; a folder takes ``--format``), with ``--passes`` one EXR layer
per light group beside the beauty (gpu/light_groups.py, io/exr.py)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .common import CliError, load_preset, size_arg

FORMATS = {".png": "png", ".exr": "exr"}


def add_render_parser(sub, examples: str) -> None:
    r = sub.add_parser("render", help="render presets headless to PNG or OpenEXR",
                       epilog=examples, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("presets", nargs="+", metavar="PRESET")
    r.add_argument("-o", "--output", required=True,
                   help="a .png or .exr file (one preset), or a folder (several, or --turntable; made if missing)")
    r.add_argument("--size", type=size_arg, default=(1280, 720), help="WxH (default 1280x720)")
    r.add_argument("--samples", type=int, metavar="N", default=None,
                   help="anti-aliasing samples per pixel (default 4; 1: the exact single-sample image)")
    r.add_argument("--turntable", type=int, metavar="N",
                   help="N views around the camera's target (same distance and height)")
    r.add_argument("--format", choices=sorted(set(FORMATS.values())), default=None,
                   help="into a folder: the files' format (default png)")
    r.add_argument("--half", action="store_true", help="EXR: half floats (default float32)")
    r.add_argument("--passes", action="store_true",
                   help="EXR: a layer per light group (<group>.R ...) and the background beside the "
                        "beauty (R, G, B); the layers add up to the beauty")


def _format(args, out: Path, many: bool) -> str:
    if many:
        return args.format or "png"
    fmt = FORMATS.get(out.suffix.lower())
    if fmt is None:
        raise CliError(f"{out}: unknown image type {out.suffix or '(no extension)'!r}: "
                       f"use {' or '.join(FORMATS)}")
    if args.format is not None and args.format != fmt:
        raise CliError(f"{out}: --format {args.format} does not match the name's extension")
    return fmt


def run_render(args) -> int:
    from ..api import rendering as api
    from ..progress import ProgressBar

    progress = ProgressBar(delay=0.0, unit="images")

    out = Path(args.output)
    many = len(args.presets) > 1 or args.turntable is not None
    if args.turntable is not None and not (1 <= args.turntable <= 3600):
        raise CliError(f"--turntable must be between 1 and 3600, got {args.turntable}")
    if many and (out.exists() and not out.is_dir() or not out.exists() and out.suffix.lower() in FORMATS):
        raise CliError(f"{out}: with several presets or --turntable, -o must be a folder "
                       "(one that does not exist yet is made)")
    if not many:
        if out.is_dir():
            raise CliError(f"{out}: is a folder; give a .png or .exr file name")
        if not out.parent.is_dir():
            raise CliError(f"{out}: output folder {out.parent} does not exist")
    fmt = _format(args, out, many)
    if fmt != "exr" and (args.passes or args.half):
        raise CliError(f"{'--passes' if args.passes else '--half'} writes OpenEXR: give an .exr name"
                       + (" or --format exr" if many else ""))
    presets = [(path, load_preset(path)) for path in args.presets]     # all valid before any output
    jobs = []
    for path, preset in presets:
        views = turntable(preset, args.turntable) if args.turntable else [preset]
        stem = Path(path).stem
        for k, view in enumerate(views):
            if not many:
                target = out
            elif args.turntable:
                target = out / f"{stem}_{k:03d}.{fmt}"
            else:
                target = out / f"{stem}.{fmt}"
            jobs.append((path, view, target))
    _check_models(presets)
    _check_views(presets)
    try:
        api._context()                     # no GL: one message before any image
    except api.NoContextError as e:
        raise CliError(str(e)) from None
    if many and not out.is_dir():
        try:
            out.mkdir(parents=True)        # the README's `-o renders/`: made once every preset has loaded
        except OSError as e:
            raise CliError(f"{out}: cannot make the output folder: {e.strerror or e}") from None
    for n, (path, view, target) in enumerate(jobs):
        if len(jobs) > 1:
            progress(n, len(jobs), Path(path).name)
        try:
            _render_one(api, view, target, fmt, args)
        except (api.RenderError, ValueError) as e:
            raise CliError(f"{path}: {e}") from None
        except OSError as e:
            raise CliError(str(e)) from None
    if len(jobs) > 1:
        progress(len(jobs), len(jobs), "done")
    what = "image" if fmt == "png" else "EXR" + (" with passes" if args.passes else "")
    print(f"wrote {len(jobs)} {what}{'s' if len(jobs) > 1 and not args.passes else ''} "
          f"({args.size[0]}x{args.size[1]})" + ("" if many else f": {out}"))
    return 0


def _render_one(api, preset, target: Path, fmt: str, args) -> None:
    samples = api._check_samples(getattr(args, "samples", None))
    if fmt == "png":
        from ..io.images import save_png

        save_png(api.render(preset, args.size, samples=samples), target)
        return
    from ..io.exr import exr_attributes, save_exr

    if args.passes:
        layers = api.render_passes(preset, args.size, samples=samples)
        names = [k for k in layers if k != "beauty"]
    else:
        layers = {"beauty": _linear(api, preset, args.size, samples)}
        names = None
    save_exr(target, layers, half=args.half, attributes=exr_attributes(preset, samples, names))


def _linear(api, preset, size, samples):
    """The beauty alone: the mean of unclamped samples (linear HDR), as the passes'."""
    passes = api._draw(lambda r, p, wh, samples=1: r.render_float(p, wh, samples, clamp=False),
                       preset, size, samples, None)
    return passes


def _check_models(presets) -> None:
    """Load each preset's model once before any output: a broken one writes nothing."""
    from ..io.models import ModelError, load_mesh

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


def _check_views(presets) -> None:
    """A view transform that cannot be applied is a note, and the image is drawn as standard."""
    from ..color import ViewError, resolve, spec_of

    for path, preset in presets:
        try:
            resolve(spec_of(preset))
        except ViewError as e:
            print(f"lighteditor: note: {path}: {e}; drawn as standard", file=sys.stderr)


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


