"""A spot's cone through glTF, both ways. KHR_lights_punctual gives an inner and an outer
half-angle (radians) and no curve between them (its spec's sample squares a linear ramp in
cos). Blender's exporter writes its spot size as the outer cone and inner = outer (1 -
blend); its importer reads blend = 1 - inner / outer (checked with bpy 4.5). So a file
Blender wrote (its asset's generator says so) opens with Blender's smooth edge
(scene/lighting.py: the smoothstep Cycles draws, reaching 1 where Blender's blend puts it), and
a smooth spot is written in Blender's convention, so that Blender reads the same size and blend
back; a linear spot keeps its inner and outer angles as they are."""

from __future__ import annotations

import math

from ...scene.lighting import blend_of_cone, inner_of_blend
from ..photometry import cone_difference, gltf_cone_angles

__all__ = ["BLENDER_GENERATOR", "cone_report", "from_blender", "gltf_spot", "spot_from_gltf"]

BLENDER_GENERATOR = "Khronos glTF Blender I/O"      # asset.generator of Blender's exporter


def from_blender(gltf) -> bool:
    """Whether a pygltflib document was written by Blender's exporter."""
    gen = getattr(getattr(gltf, "asset", None), "generator", None)
    return isinstance(gen, str) and gen.startswith(BLENDER_GENERATOR)


def gltf_spot(light) -> dict:
    """The extension's spot object for one of our spot lights (io/photometry.gltf_cone_angles: a
    hard edge is exact in our extras)."""
    inner, outer = gltf_cone_angles(light)
    return {"innerConeAngle": inner, "outerConeAngle": outer}


def spot_from_gltf(inner: float, outer: float, blender: bool) -> tuple[float, float, str, str]:
    """(inner_deg, outer_deg, cone_falloff, what the mapping did) for a file's half-angles in
    radians; ``blender``: the file is Blender's (:func:`from_blender`)."""
    outer_deg = min(180.0, math.degrees(2 * outer))
    if blender:
        blend = 1.0 - inner / outer
        inner_deg = inner_of_blend(outer_deg, blend)
        return (inner_deg, outer_deg, "smooth",
                f"cone {outer_deg:.4g} degrees, Blender's blend {blend:.4g} (the file is Blender's): its smooth "
                f"edge, full from {inner_deg:.4g} degrees")
    inner_deg = min(180.0, math.degrees(2 * inner))
    return (inner_deg, outer_deg, "linear",
            f"cone {inner_deg:.4g} to {outer_deg:.4g} degrees (full angles); its edge is linear here, squared in "
            f"glTF: up to {100 * cone_difference(inner_deg, outer_deg):.0f} % of the light brighter mid-edge here")


def cone_report(light) -> str:
    """The export report's words on a spot's edge."""
    if light.cone_falloff == "smooth":
        blend = blend_of_cone(light.inner_cone_deg, light.outer_cone_deg)
        return (f"cone edge: smooth (Blender's blend {blend:.4g}), written as Blender writes it (inner = outer x "
                f"(1 - blend)): Blender reads the same spot; glTF viewers draw their own edge between those angles")
    return (f"cone edge: glTF squares it, ours is linear (up to "
            f"{100 * cone_difference(light.inner_cone_deg, light.outer_cone_deg):.0f} % of the light darker mid-edge)")
