"""An exposure for lights in physical units (a glTF scene's lights are hundreds to tens
of thousands of candela, ours about 1): the EV that maps the brightest light's
contribution at a point (the model's centre), on a surface of the preset's diffuse
colour facing it, to mid-grey. The lights themselves are never changed."""

from __future__ import annotations

import math

import numpy as np

from .area_lights import drawn_with_size, projected_area, radiance
from .lighting import cone_cosines, contributes, spot_ramp, unit
from .lights import AmbientLight, DirectionalLight, Light, Material, SpotLight

MID_GREY = 0.18        # linear radiance: 18 % grey, about 118 of 255 in sRGB
STEP = 0.1             # EV: the value is rounded to this


def luminance(rgb) -> float:
    r, g, b = (float(x) for x in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contribution_at(light: Light, point, material: Material) -> float:
    """The luminance ``light`` gives a surface of kd = ``material.diffuse`` facing it at ``point``."""
    if not contributes(light):
        return 0.0
    c = light.intensity * luminance(light.color) * luminance(material.diffuse)
    if isinstance(light, (AmbientLight, DirectionalLight)):
        return c
    v = np.asarray(point, dtype=np.float64) - np.asarray(light.position, dtype=np.float64)
    d = float(np.linalg.norm(v))
    if drawn_with_size(light):           # its peak intensity (radiance x A), falling as the solid angle
        c = luminance(radiance(light)) * projected_area(light) * luminance(material.diffuse) / max(d * d, 1e-30)
    else:
        c *= light.attenuation.at(d, light.range)
    if isinstance(light, SpotLight) and d > 0:
        ci, co, hard = cone_cosines(light.inner_cone_deg, light.outer_cone_deg)
        cos = float(np.dot(v / d, unit(light.direction)))
        c *= (1.0 if cos >= co else 0.0) if hard else float(spot_ramp((cos - co) / (ci - co),
                                                                         light.cone_falloff == "smooth"))
    return c


def exposure_for(lights, point, material: Material) -> float | None:
    """The EV (rounded to ``STEP``) that maps the brightest contribution at ``point`` to
    ``MID_GREY``; None where no light reaches it."""
    brightest = max((contribution_at(x, point, material) for x in lights), default=0.0)
    if not (brightest > 0 and math.isfinite(brightest)):
        return None
    return round(math.log2(MID_GREY / brightest) / STEP) * STEP
