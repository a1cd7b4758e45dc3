"""Command line: open the editor, render, check, bench presets and move lights through glTF.
``bench`` holds the bench command, ``common`` what the commands share.

May import: everything below it (``api``, ``bench``, ``editor``, ``io``, ``gpu``, ``scene``);
nothing imports it (``lighteditor.cli:main`` is the ``lighteditor`` script).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import __version__
from .bench import add_bench_parser, run_bench
from .common import CliError, load_preset, size_arg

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
    r.add_argument("--size", type=size_arg, default=(1280, 720), help="WxH (default 1280x720)")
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
    add_bench_parser(sub)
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
            return run_bench(args)
        if args.command == "export-gltf":
            return _export_gltf(args)
        if args.command == "import-gltf":
            return _import_gltf(args)
        if args.command == "edit":
            from ..editor.app import run_editor

            return run_editor(args.preset)
        _parser().print_help()
        return 2
    except CliError as e:
        print(f"lighteditor: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


def _render(args) -> int:
    from .. import api
    from ..bench import progress
    from ..io.images import save_png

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
    presets = [(path, load_preset(path)) for path in args.presets]     # all valid before any output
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
    from ..api import export_gltf
    from ..io.gltf_lights import GltfError

    preset = load_preset(args.preset)
    try:
        path = export_gltf(preset, args.output)
    except GltfError as e:
        raise CliError(str(e)) from None
    skipped = sum(1 for x in preset.lights if x.type == "ambient")
    print(f"wrote {path}: {len(preset.lights) - skipped} lights"
          + (f" ({skipped} ambient kept in extras: glTF has no ambient lights)" if skipped else ""))
    from ..io.gltf_lights import export_report

    for line in export_report(preset.lights):      # the fit of each light (docs/interop.md)
        print(f"  {line}", file=sys.stderr)
    return 0


def _import_gltf(args) -> int:
    from ..io.gltf_lights import GltfError, import_lights
    from ..io.preset_files import save
    from ..scene.lights import Preset
    from ..scene.presets import PresetError

    try:
        lights, messages = import_lights(args.gltf)
    except GltfError as e:
        raise CliError(str(e)) from None
    for m in messages:
        print(f"  {m}", file=sys.stderr)
    preset = load_preset(args.into) if args.into else Preset(name=Path(args.gltf).stem)
    preset.lights += lights
    try:
        written = save(preset, args.output)
    except PresetError as e:
        raise CliError(str(e)) from None
    print(f"wrote {written.describe()}: {len(lights)} lights from {args.gltf}")
    return 0


def _check(args) -> int:
    from ..api import PresetError, load
    from ..io.models import ModelError, load_mesh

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


