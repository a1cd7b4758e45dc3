"""An independent KHR viewer for plane scenes: what a glTF viewer following the
KHR_lights_punctual spec's recommended formulas shows of exported lights (reads only the
glTF JSON; shares no lighting code with ours, only the camera's rays), and the comparison
of our picture with it (docs/interop.md)."""

from __future__ import annotations

import json
import math

import numpy as np

from ..io.gltf.lights import to_gltf
from ..io.photometry import khr_falloff, khr_spot
from ..scene.camera import basis
from ..scene.lights import Camera, Material, Preset
from .plane import render_plane

__all__ = ["khr_plane_image", "plane_comparison"]


def khr_plane_image(doc: dict, camera, width: int, height: int, kd, background, encoding: str = "srgb"):
    """8-bit image of the plane y = 0 (|x|, |z| <= 50, normal +y) lit by a glTF document's
    KHR_lights_punctual lights with the spec's recommended formulas: Lambert ``kd / pi * E``,
    the windowed inverse square, the squared smooth cone. Reads only the glTF JSON (node
    translations and rotations at the root, as our exporter writes them)."""
    fwd_right_up = basis(camera)
    right, up, back = fwd_right_up
    E = np.asarray(camera.position, dtype=np.float64)
    t = math.tan(math.radians(camera.fov_y_deg) / 2)
    aspect = width / height
    xs = ((np.arange(width) + 0.5) / width * 2 - 1) * t * aspect
    ys = (1 - (np.arange(height) + 0.5) / height * 2) * t
    D = (-back)[None, None] + xs[None, :, None] * right[None, None] + ys[:, None, None] * up[None, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        tt = -E[1] / D[..., 1]
    P = E + tt[..., None] * D
    hit = (tt > 0) & (np.abs(P[..., 0]) <= 50) & (np.abs(P[..., 2]) <= 50)
    N = np.array([0.0, 1.0, 0.0])
    irr = np.zeros(P.shape)
    defs = doc["extensions"]["KHR_lights_punctual"]["lights"]
    for node in doc.get("nodes", []):
        ref_ = (node.get("extensions") or {}).get("KHR_lights_punctual")
        if ref_ is None:
            continue
        light = defs[ref_["light"]]
        col = np.asarray(light.get("color", [1, 1, 1]), dtype=np.float64) * light.get("intensity", 1.0)
        pos = np.asarray(node.get("translation", [0, 0, 0]), dtype=np.float64)
        x, y, z, w = node.get("rotation", [0, 0, 0, 1])
        fwd = -np.array([2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)])   # R @ (0,0,-1)
        if light["type"] == "directional":
            L = np.broadcast_to(-fwd, P.shape)
            fall = np.ones(P.shape[:2])
        else:
            Lv = pos - P
            dist = np.linalg.norm(Lv, axis=-1)
            L = Lv / np.maximum(dist, 1e-30)[..., None]
            fall = khr_falloff(dist, light.get("range"))
            if light["type"] == "spot":
                s = light.get("spot", {})
                fall = fall * khr_spot(np.sum(-L * fwd, axis=-1), s.get("innerConeAngle", 0.0),
                                       s.get("outerConeAngle", math.pi / 4))
        cos = np.maximum(np.sum(L * N, axis=-1), 0.0)
        irr += col * (fall * cos)[..., None]
    linear = np.asarray(kd, dtype=np.float64) / math.pi * irr
    linear = np.where(hit[..., None], linear, np.asarray(background, dtype=np.float64))
    c = np.clip(linear, 0, 1)
    if encoding == "srgb":
        c = np.where(c < 0.0031308, c * 12.92, 1.055 * np.power(np.maximum(c, 0.0031308), 1 / 2.4) - 0.055)
    return np.rint(c * 255).astype(np.uint8), hit


def plane_comparison(lights, size=(320, 180), kd=(0.8, 0.8, 0.8), camera=None, image=None):
    """Max, 99th percentile and mean difference (8-bit steps, sRGB) between our picture of the
    plane scene lit by ``lights`` (diffuse only: glTF's specular is not Phong's) and a KHR
    viewer's of the exported glTF (:func:`khr_plane_image`). ``image``: our 8-bit image
    (the GPU's); the float64 reference's when not given."""
    preset = Preset(scene="plane", camera=camera or Camera(position=(0.0, 6.0, 12.0)),
                    material=Material(diffuse=tuple(kd), specular=(0.0, 0.0, 0.0)),
                    background=(0.0, 0.0, 0.0), lights=list(lights))
    if image is None:
        image = render_plane(preset, *size).image8
    doc = json.loads(to_gltf(preset.lights).gltf_to_json())
    theirs, hit = khr_plane_image(doc, preset.camera, size[0], size[1], kd, preset.background)
    diff = np.abs(image.astype(int) - theirs.astype(int)).max(axis=-1)[hit]
    return float(diff.max()), float(np.percentile(diff, 99)), float(diff.mean()), preset
