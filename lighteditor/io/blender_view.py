"""A scene Blender wrote opens as Blender shows it: through AgX, Blender's default view
since 4.0, in Blender's own OCIO config (lighteditor/color/) where one is found here, else
Standard with a note saying why. Shared by the glTF and USD scene readers: Blender signs a
glTF's ``asset.generator`` ("Khronos glTF Blender I/O") and a USD root layer's ``doc``
("Blender v4.5...")."""

from __future__ import annotations

from ..color import blender_config_path
from ..scene.lights import Preset

BLENDER_VIEW = "AgX"


def written_by_blender(signature: str | None) -> bool:
    """Whether a generator or doc string is Blender's."""
    return bool(signature) and "blender" in signature.lower()


def blender_view(preset: Preset, msgs: list[str], signature: str | None) -> None:
    """Set ``preset``'s view to Blender's AgX where ``signature`` says Blender wrote the file
    and Blender's config is here; say which view and why in ``msgs``."""
    if not written_by_blender(signature):
        return
    if blender_config_path() is None:
        msgs.append(f"view Standard: {signature} shows this scene through AgX, but no Blender config.ocio is "
                    "here (install Blender or the bpy wheel, or set LIGHTEDITOR_BLENDER_OCIO)")
        return
    preset.view, preset.color_config = BLENDER_VIEW, "blender"
    msgs.append(f"view AgX in Blender's config: {signature} shows this scene through it (Blender's default "
                "view since 4.0; the output section's view changes it)")
