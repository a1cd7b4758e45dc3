"""Precision against the camera's distance: max error of the culled and seed strategies on the
plane seen from 10 to 10^6 units away."""

from __future__ import annotations

import math

import numpy as np

from .. import reference as ref
from ..gpu.renderer import Renderer
from ..scene.lights import AmbientLight, Attenuation, Camera, Material, PointLight, Preset, SpotLight

__all__ = ['precision_scene', 'run_precision']


def precision_scene(distance: float) -> Preset:
    """The plane seen from ``distance`` away, zoomed so that it fills the view, with a
    short-range point light and a spot light half a unit to a few units above it."""
    fov = math.degrees(2 * math.atan(45.0 / distance))
    return Preset(scene="plane", name=f"camera {distance:g} away",
                  camera=Camera(position=(0.0, 0.8 * distance, 0.6 * distance), fov_y_deg=fov,
                                near=max(1e-3, distance - 200), far=distance + 200),
                  material=Material(specular=(0.5, 0.5, 0.5), shininess=64),
                  lights=[PointLight(color=(1, 0.7, 0.4), position=(3, 0.5, 2), attenuation=Attenuation.ogre(7)),
                          SpotLight(color=(0.4, 0.7, 1), position=(-5, 3, 0), direction=(0.2, -1, 0),
                                    attenuation=Attenuation.ogre(20), inner_cone_deg=30, outer_cone_deg=50),
                          AmbientLight(color=(0.02, 0.02, 0.02))])


def run_precision(ctx, size=(320, 180), distances=(10, 100, 1e3, 1e4, 1e5, 1e6)) -> list[tuple]:
    """Max error (8-bit steps, pixels where the reference is smooth at float32 scale and
    where it is merely continuous) against the camera's distance, per strategy."""
    rows = []
    for d in distances:
        preset = precision_scene(d)
        expected = ref.render_plane(preset, *size)
        smooth = ref.smooth_mask(preset, *size)
        for strategy in ("culled", "seed"):
            image = Renderer(ctx, strategy).render_image(preset, size)
            diff = np.abs(image.astype(int) - expected.image8.astype(int)).max(axis=2)
            rows.append((d, strategy, int(diff[expected.reliable].max()),
                         int(diff[smooth].max()) if smooth.any() else 0, float(smooth.mean())))
    return rows
