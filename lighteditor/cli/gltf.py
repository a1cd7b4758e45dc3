"""``lighteditor export-gltf`` and ``import-gltf``: lights to and from glTF
(KHR_lights_punctual), a glTF scene whole as a preset (``import-gltf --scene``), and the
lights written back into the user's own file (``export-gltf --into``)."""

from __future__ import annotations

import sys
from pathlib import Path

from .common import (
    CliError,
    add_export_args,
    add_import_args,
    check_export_args,
    check_import_args,
    load_preset,
)


def add_gltf_parsers(sub) -> None:
    g = sub.add_parser("export-gltf", help="write a preset's lights as glTF (KHR_lights_punctual)")
    add_export_args(g, ".gltf or .glb file", "a copy of this .gltf/.glb with its lights replaced by the preset's "
                    "(everything else kept as it was)", "--into: -o may be SCENE itself (written atomically)")
    gi = sub.add_parser("import-gltf", help="read the lights of a .gltf/.glb into a preset")
    add_import_args(gi, "gltf", "the scene whole: the file as the model, its camera and its lights",
                    "NAME", "--scene: the file's camera of this name (default: its first)")


def export_gltf_command(args) -> int:
    from ..api import export_gltf
    from ..io.gltf.lights import GROUND_NOT_EXPORTED, GltfError, export_report

    preset = load_preset(args.preset)
    check_export_args(args)
    if args.into:
        from ..io.gltf.into import write_lights_into

        try:
            report = write_lights_into(preset.lights, args.into, args.output, in_place=args.in_place)
        except GltfError as e:
            raise CliError(str(e)) from None
        print(f"wrote {args.output}: {len(preset.lights)} lights into a copy of {args.into}")
        for line in report:
            print(f"  {line}", file=sys.stderr)
        return 0
    try:
        path = export_gltf(preset, args.output)
    except GltfError as e:
        raise CliError(str(e)) from None
    skipped = sum(1 for x in preset.lights if x.type == "ambient")
    print(f"wrote {path}: {len(preset.lights) - skipped} lights"
          + (f" ({skipped} ambient kept in extras: glTF has no ambient lights)" if skipped else ""))
    for line in export_report(preset.lights):      # the fit of each light (docs/interop.md)
        print(f"  {line}", file=sys.stderr)
    if preset.scene == "model" and preset.ground:
        print(f"  {GROUND_NOT_EXPORTED}", file=sys.stderr)
    return 0


def import_gltf_command(args) -> int:
    from ..io.gltf.lights import GltfError, import_lights
    from ..io.preset_files import save
    from ..scene.lights import Preset
    from ..scene.presets import PresetError

    check_import_args(args)
    try:
        if args.scene:
            from ..io.gltf.scene import open_scene

            preset, messages = open_scene(args.gltf, args.camera)
            lights = preset.lights
        else:
            lights, messages = import_lights(args.gltf)
    except GltfError as e:
        raise CliError(str(e)) from None
    for m in messages:
        print(f"  {m}", file=sys.stderr)
    if not args.scene:
        preset = load_preset(args.into) if args.into else Preset(name=Path(args.gltf).stem)
        preset.lights += lights
    try:
        written = save(preset, args.output)
    except PresetError as e:
        raise CliError(str(e)) from None
    what = "the scene" if args.scene else f"{len(lights)} lights"
    print(f"wrote {written.describe()}: {what} from {args.gltf}")
    return 0
