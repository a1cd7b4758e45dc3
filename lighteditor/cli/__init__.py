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
from .common import CliError, load_preset
from .render import add_render_parser, run_render

EXAMPLES = """\
examples:
  lighteditor                                 open the editor on the default preset
  lighteditor my_scene.json                   open the editor on a preset
  lighteditor render presets/three_lights.json -o out.png --size 1280x720
  lighteditor render presets/*.json -o renders/          several presets into a folder
  lighteditor render presets/spot_stage.json -o turn/ --turntable 36
  lighteditor render scene.json -o scene.exr --passes      linear EXR, a layer per light group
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
    add_render_parser(sub, EXAMPLES)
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
            return run_render(args)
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


GROUND_NOT_EXPORTED = "the ground under the model is not exported: it is not the model's geometry"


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
    if preset.scene == "model" and preset.ground:
        print(f"  {GROUND_NOT_EXPORTED}", file=sys.stderr)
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


