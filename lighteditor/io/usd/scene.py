"""A USD stage opened whole (``lighteditor scene.usda``, File > Open, ``open_usd``,
``import-usd --scene``): a preset whose model is the stage (its meshes: io/usd/mesh.py),
whose lights are its UsdLux lights (io/usd/lights.py) and whose camera is its first
``UsdGeom.Camera`` (traversal order) or the one named (a prim path or a prim name): its
world position and -Z forward, +Y up, the vertical field of view from ``focalLength`` and
``verticalAperture``, ``clippingRange``. As a glTF scene: framed where it has no camera, a
sun and a fill where it has no light. Its lights read as Blender reads them and converted
at 683 lm/W (io/usd/lights.py), the exposure is -log2(683) EV: the stage's picture is
Blender's (its Standard view)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ...scene.lights import Material, Preset
from ..blender_view import blender_view
from ..gltf.scene import finish_scene, view_camera
from ..models import ModelError, load_mesh, remember
from .lights import LUMENS_PER_WATT, read_lights
from .stage import UsdError, is_usd, matrix, open_stage, pxr, pxr_message, stage_axes
from .worker import isolated

__all__ = ["open_usd_scene", "stage_camera"]


def stage_camera(stage, turn: np.ndarray, name: str | None, lo, hi, where: str):
    """(our camera or None, notes) of the stage's first camera or the one named."""
    Usd, UsdGeom, *_ = pxr()
    cams = [p for p in stage.Traverse() if p.IsA(UsdGeom.Camera)]
    if name is not None:
        match = [p for p in cams if name in (str(p.GetPath()), p.GetName())]
        if not match:
            have = ", ".join(str(p.GetPath()) for p in cams) or "none"
            raise UsdError(f"{where}: no camera {name!r} (the stage has {have})")
        cams = match
    if not cams:
        return None, ["the stage has no camera: the model is framed"]
    prim = cams[0]
    label = str(prim.GetPath())
    gf = UsdGeom.Camera(prim).GetCamera(Usd.TimeCode.Default())
    if gf.projection != gf.Perspective:
        return None, [f"camera {label!r} is orthographic: the model is framed"]
    focal, aperture = float(gf.focalLength), float(gf.verticalAperture)
    clip = gf.clippingRange
    near, far = float(clip.min), float(clip.max)
    if not (focal > 0 and aperture > 0 and near > 0 and far > near and math.isfinite(far)):
        raise UsdError(f"{where}: {label}: focalLength, verticalAperture and clippingRange must be positive "
                       f"(near < far), got {focal:g}, {aperture:g}, ({near:g}, {far:g})")
    world = turn @ matrix(UsdGeom.XformCache(Usd.TimeCode.Default()).GetLocalToWorldTransform(prim))
    eye = world[:3, 3]
    fwd = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
    up = world[:3, :3] @ np.array([0.0, 1.0, 0.0])
    n = np.linalg.norm(fwd)
    if not n > 0:
        raise UsdError(f"{where}: {label}: a degenerate transform")
    fwd = fwd / n
    up = up - fwd * float(np.dot(up, fwd))
    up = up / np.linalg.norm(up)
    yfov = 2.0 * math.atan(0.5 * aperture / focal)
    return view_camera(eye, fwd, up, yfov, near, far, lo, hi, label)


def open_usd_scene(path: str | os.PathLike, camera: str | None = None) -> tuple[Preset, list[str]]:
    """The preset of a USD stage (see the module), and messages: the axes and units, the
    camera, each light's conversion, what is not drawn. UsdError names the file."""
    p = Path(path).resolve()
    if not is_usd(p):
        raise UsdError(f"{p}: not a USD stage (.usd, .usda, .usdc or .usdz)")
    mesh, found, notes, lights, light_notes, doc = isolated("lighteditor.io.usd.scene:_scene_here", str(p),
                                                            str(p), camera)
    remember(p, mesh)                 # (read once, in the worker: load_mesh returns it from here on)
    lo, hi = mesh.bounds
    msgs: list[str] = list(mesh.notes) + notes
    preset = Preset(name=p.stem, scene="model", model=str(p), material=Material())
    preset.lights = [light for _, light in lights]
    msgs += light_notes
    # shown as Blender shows the stage: its watts are 683 lm each here
    finish_scene(preset, found, lo, hi, msgs, "UsdLux lights",
                 (-math.log2(LUMENS_PER_WATT), "the stage as Blender shows it (UsdLux read as Blender reads it, "
                                               "683 lm/W: docs/interop.md)"))
    blender_view(preset, msgs, doc)
    return preset, msgs


def _scene_here(path: str, camera: str | None):
    """What a scene takes from its stage (in the worker: io/usd/worker.py): (the model's mesh,
    the camera, its notes, the lights, their notes, the root layer's documentation)."""
    try:
        mesh = load_mesh(path)
    except ModelError as e:
        raise UsdError(str(e)) from None
    lo, hi = mesh.bounds
    stage = open_stage(path)
    try:
        turn, _ = stage_axes(stage)
        found, notes = stage_camera(stage, turn, camera, lo, hi, path)
        lights, light_notes = read_lights(stage, turn)
        return mesh, found, notes, lights, light_notes, _documentation(stage)
    except UsdError:
        raise
    except Exception as e:  # noqa: BLE001 - pxr's errors (a corrupt camera, metadata it cannot decode)
        raise UsdError(f"{path}: cannot be read: {pxr_message(e)}") from None


def stage_lights(path: str):
    """(what the axes say, [(prim path, light)], notes) of a stage's UsdLux lights (in the worker)."""
    stage = open_stage(path)
    turn, said = stage_axes(stage)
    found, messages = read_lights(stage, turn)
    return said, found, messages


def probe(path: str) -> None:
    """Open the stage and walk it, as writing lights into it will (in the worker): a stage
    that crashes usd-core is refused before it is opened here."""
    stage = open_stage(path)
    for prim in stage.Traverse():
        prim.GetPropertyNames()


def _documentation(stage) -> str:
    """The root layer's documentation (Blender names itself there), or "" where its bytes are
    not UTF-8 text (pxr's string conversion then fails)."""
    try:
        return str(stage.GetRootLayer().documentation or "")
    except UnicodeDecodeError:
        return ""
