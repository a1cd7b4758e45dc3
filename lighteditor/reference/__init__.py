"""The float64 reference: the lighting model and a ray caster of the whole scene, written
independently of the GPU path, against which every image the renderer makes is checked.

Split the way the GLSL is, with the same function names, so a mismatch points at one
function: ``light_terms`` (shaders/include/light_terms.glsl), ``encode``
(encode_srgb.glsl), ``shadows`` (shadows.glsl), ``model_kd`` (model_kd.glsl), ``surface``
(surface.glsl: normal maps, emission, occlusion; its texture sampling and alpha are
``lighteditor.io.texels``, which picking reads too), ``rays``
(primary rays, the impostor spheres of phong.glsl); ``plane`` and ``scene_image`` make the
images; ``khr_viewer`` is an independent KHR_lights_punctual viewer for interop checks.

May import: ``lighteditor.scene`` (the data it reads directly, world space, not the packed
arrays, so it checks the packing too) and ``lighteditor.io`` (the model file, read by its
own call). Never ``lighteditor.gpu``: it must not share the code it checks.
"""

from ..io.texels import atlas_texel, sample_texture, srgb_decode, wrap, wrap_mode
from .encode import encode, encode_srgb, to_8bit
from .light_terms import attenuation, direct_light, light_vector, point_light, shade, spot_factor, spot_light
from .model_kd import base_color_texture, model_kd
from .plane import PLANE_HALF, PlaneImage, pixel_rays, render_plane, smooth_mask
from .rays import Hits, primary_hits
from .scene_image import SceneImage, _edges, render_scene, shade_scene
from .shadows import (
                      SHADOW_VISIBLE,
                      Geometry,
                      TriangleTree,
                      box_blocks,
                      floor_blocks,
                      model_blocks,
                      sphere_blocks,
                      visibility,
)
from .surface import normal_mapped, surface_colours

__all__ = ["PLANE_HALF", "SHADOW_VISIBLE", "Geometry", "Hits", "PlaneImage", "SceneImage", "TriangleTree",
           "atlas_texel", "attenuation", "base_color_texture", "box_blocks", "direct_light", "encode", "encode_srgb",
           "floor_blocks", "light_vector", "model_blocks", "model_kd", "normal_mapped", "pixel_rays", "point_light",
           "primary_hits", "render_plane", "render_scene", "sample_texture", "shade", "shade_scene", "smooth_mask",
           "sphere_blocks", "spot_factor", "spot_light", "srgb_decode", "surface_colours", "to_8bit",
           "visibility", "wrap", "wrap_mode", "_edges"]
