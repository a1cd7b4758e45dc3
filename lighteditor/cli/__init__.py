"""Command line: open the editor, render, check, audit, bench presets and move lights through glTF and USD.
``bench`` holds the bench command, ``common`` what the commands share.

May import: everything below it (``api``, ``bench``, ``editor``, ``io``, ``gpu``, ``scene``);
nothing imports it (``lighteditor.cli:main`` is the ``lighteditor`` script).
"""

from __future__ import annotations

import argparse
import sys

from .. import __version__
from .audit import add_audit_parser, run_audit
from .bench import add_bench_parser, run_bench
from .common import CliError
from .gltf import add_gltf_parsers, export_gltf_command, import_gltf_command
from .render import add_render_parser, run_render
from .usd import add_usd_parsers, export_usd_command, import_usd_command

EXAMPLES = """\
examples:
  lighteditor                                 open the editor on the default preset
  lighteditor my_scene.json                   open the editor on a preset
  lighteditor scene.glb                       open a glTF scene whole: its model, camera and lights
  lighteditor --ui-scale 2 scene.glb          the interface at 200 % (default: the display's dpi)
  lighteditor render presets/three_lights.json -o out.png --size 1280x720
  lighteditor render presets/*.json -o renders/          several presets into a folder
  lighteditor render presets/spot_stage.json -o turn/ --turntable 36
  lighteditor render scene.json -o scene.exr --passes      linear EXR, a layer per light group
  lighteditor export-gltf presets/spot_stage.json -o lights.gltf
  lighteditor import-gltf scene.glb -o imported.json
  lighteditor import-gltf scene.glb -o scene.json --scene   the whole scene as a preset
  lighteditor export-gltf scene.json --into scene.glb -o lit.glb   the lights back into the file
  lighteditor scene.usda                      open a USD stage whole (usd-core: pip install 'lighteditor[usd]')
  lighteditor import-usd stage.usda -o lit.json --scene     the stage as a preset
  lighteditor export-usd lit.json --into stage.usda -o lights.usda   a layer of only the lighting
  lighteditor check presets/*.json
  lighteditor audit presets/hundred_short.json            which lights visibly change the image
  lighteditor bench presets/many_lights.json --size 640x360 --frames 30
"""




def _ui_scale(text: str) -> str:
    from ..editor.ui_scale import parse_scale

    try:
        parse_scale(text, "--ui-scale")
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e).split(": ", 1)[1]) from None
    return text


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="lighteditor",
        description="Edit and render ambient, directional, point and spot lights over a Phong scene.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"lighteditor {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    e = sub.add_parser("edit", help="open the editor (the default command)")
    e.add_argument("preset", nargs="?", help="preset file, or glTF scene (.gltf/.glb), to open "
                   "(default: the shipped preset)")
    e.add_argument("--camera", metavar="NAME", help="a glTF scene: look through its camera of this name "
                   "(default: its first)")
    e.add_argument("--ui-scale", metavar="S", type=_ui_scale, default=None,
                   help="interface size for this run: 1.5 or 150%% (default: View > Interface size, "
                   "else $LIGHTEDITOR_UI_SCALE, else the display's dpi / 96)")
    e.add_argument("--frame-log", metavar="FILE", default=None,
                   help="append a JSON line a frame to FILE: its whole time and parts (scene, refine, "
                   "viewport, gizmos, ui, swap), what it drew and at what resolution")
    add_render_parser(sub, EXAMPLES)
    add_gltf_parsers(sub)
    add_usd_parsers(sub)
    c = sub.add_parser("check", help="validate preset files")
    c.add_argument("presets", nargs="+")
    add_audit_parser(sub)
    add_bench_parser(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = {"edit", "render", "check", "audit", "bench", "export-gltf", "import-gltf", "export-usd", "import-usd"}
    # the editor is the default command, its options first or not (`lighteditor --camera X a.glb`)
    if not argv or (argv[0] not in commands and argv[0] not in ("-h", "--help", "--version")):
        argv = ["edit", *argv]
    args = _parser().parse_args(argv)
    try:
        if args.command == "render":
            return run_render(args)
        if args.command == "check":
            return _check(args)
        if args.command == "bench":
            return run_bench(args)
        if args.command == "audit":
            return run_audit(args)
        if args.command == "export-gltf":
            return export_gltf_command(args)
        if args.command == "import-gltf":
            return import_gltf_command(args)
        if args.command == "export-usd":
            return export_usd_command(args)
        if args.command == "import-usd":
            return import_usd_command(args)
        if args.command == "edit":
            from ..editor.app import run_editor

            return run_editor(args.preset, camera=args.camera, ui_scale=args.ui_scale,
                              frame_log=args.frame_log)
        _parser().print_help()
        return 2
    except CliError as e:
        print(f"lighteditor: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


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


