"""A glTF scene opened whole (``lighteditor scene.glb``, File > Open, ``open_gltf``): a
preset whose model is the file, whose lights are its KHR_lights_punctual lights (as
``import-gltf`` converts them, io/gltf/lights.py) and whose camera is the file's camera:
the first camera node of the scene (depth first, in file order) or the one named, its
world position, its forward (-Z) and up (+Y) from the node's world transform, ``yfov``
in degrees, ``znear`` and ``zfar``. Without a camera the model is framed as File > Open
Model frames it; a file without lights gets a sun and a fill (named "(added)"). Lights in
physical units get an exposure (scene/exposure.py) where the brightest alone would clip
at the model's centre (over 1); the lights are never changed."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ...scene import camera as cam
from ...scene.exposure import MID_GREY, exposure_for
from ...scene.lights import Camera, Material, Preset
from ..blender_view import blender_view
from ..mesh_common import FormatError
from ..models import ModelError, load_mesh
from .lights import GltfError, import_lights, read_gltf
from .mesh import scene_nodes

__all__ = ["file_camera", "finish_scene", "open_scene", "view_camera"]

CLIPS_BELOW = math.log2(MID_GREY)   # an EV below this: the brightest contribution is over 1
FAR_BEYOND = 10.0      # an infinite far plane: this many times the farthest corner of the model


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(v))
    if not (n > 0 and math.isfinite(n)):
        raise ValueError("a degenerate transform")
    return v / n


def file_camera(doc: dict, path: Path, name: str | None, lo, hi) -> tuple[Camera | None, list[str]]:
    """The file's camera as ours (None: the file has none), and what was said about it.
    ``lo``, ``hi``: the model's bounds (an infinite far plane becomes a finite one past them)."""
    cams = doc.get("cameras") or []
    nodes = doc.get("nodes") or []
    found = []
    try:
        for i, world in scene_nodes(doc):
            k = nodes[i].get("camera")
            if isinstance(k, int) and 0 <= k < len(cams):
                found.append((i, k, world))
    except FormatError as e:
        raise GltfError(f"{path}: {e}") from None
    if name is not None:
        match = [f for f in found if name in (nodes[f[0]].get("name"), cams[f[1]].get("name"))]
        if not match:
            names = sorted({str(nodes[i].get("name") or cams[k].get("name") or f"nodes[{i}]") for i, k, _ in found})
            raise GltfError(f"{path}: no camera named {name!r}"
                            + (f" (the file has {', '.join(names)})" if names else " (the file has no camera)"))
        found = match
    if not found:
        return None, ["the file has no camera: the model is framed"]
    i, k, world = found[0]
    c = cams[k]
    label = nodes[i].get("name") or c.get("name") or f"nodes[{i}]"
    if c.get("type") != "perspective" or not isinstance(c.get("perspective"), dict):
        return None, [f"camera {label!r} is {c.get('type')!r}, not perspective: the model is framed"]
    persp = c["perspective"]
    try:
        eye = world[:3, 3].astype(np.float64)
        fwd = _unit(world[:3, :3] @ np.array([0.0, 0.0, -1.0]))
        up = world[:3, :3] @ np.array([0.0, 1.0, 0.0])
        up = _unit(up - fwd * float(np.dot(up, fwd)))
    except ValueError as e:
        raise GltfError(f"{path}: nodes[{i}]: camera {label!r}: {e}") from None
    yfov = float(persp.get("yfov", 0.0))
    near = float(persp.get("znear", 0.0))
    if not (0.0 < yfov < math.pi) or not (near > 0.0):
        raise GltfError(f"{path}: cameras[{k}].perspective: yfov must be in (0, pi) and znear > 0, "
                        f"got {yfov:g} and {near:g}")
    far = None if persp.get("zfar") is None else float(persp["zfar"])
    if far is not None and not far > near:
        raise GltfError(f"{path}: cameras[{k}].perspective.zfar must be > znear")
    return view_camera(eye, fwd, up, yfov, near, far, lo, hi, label)


def view_camera(eye, fwd, up, yfov: float, near: float, far: float | None, lo, hi,
                label: str) -> tuple[Camera, list[str]]:
    """Our camera of a file's (eye, unit forward and up, vertical fov in radians, clipping;
    ``far`` None: infinite, made finite past the model's bounds ``lo``, ``hi``), looking at
    the model's centre's depth along the view; and what was said of it."""
    notes = []
    eye, fwd = np.asarray(eye, dtype=np.float64), np.asarray(fwd, dtype=np.float64)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    reach = float(np.linalg.norm(corners - eye, axis=1).max())
    if far is None:
        far = max(FAR_BEYOND * reach, 2.0 * near)
        notes.append(f"camera {label!r} has an infinite far plane: far = {far:.6g} "
                     f"({FAR_BEYOND:g} times the model's farthest corner)")
    # the target (the orbit's pivot): the model's centre's depth along the view, or its size
    depth = float(np.dot(0.5 * (np.asarray(lo) + np.asarray(hi)) - eye, fwd))
    dist = depth if depth > near else max(0.5 * float(np.linalg.norm(np.subtract(hi, lo))), near * 10)
    camera = Camera(position=tuple(float(v) for v in eye), target=tuple(float(v) for v in eye + fwd * dist),
                    up=tuple(float(v) for v in up), fov_y_deg=math.degrees(yfov), near=near, far=far)
    notes.insert(0, f"camera {label!r} (yfov {math.degrees(yfov):.4g} deg)")
    return camera, notes


def default_lights() -> list:
    """What a scene without lights is shown by: a sun from above and behind the camera's
    left, and a dim fill (named so the user sees they are ours)."""
    from ...scene.lights import AmbientLight, DirectionalLight

    return [AmbientLight(color=(0.08, 0.08, 0.09), name="fill (added)"),
            DirectionalLight(color=(0.9, 0.88, 0.82), direction=(-0.4, -1.0, -0.55), name="sun (added)",
                             cast_shadows=True)]


def open_scene(path: str | os.PathLike, camera: str | None = None) -> tuple[Preset, list[str]]:
    """The preset of a glTF scene (see the module), and messages: the camera, the lights'
    conversion, the exposure chosen. GltfError names the file (and the field)."""
    p = Path(path).resolve()
    if p.suffix.lower() not in (".gltf", ".glb"):
        raise GltfError(f"{p}: not a glTF scene (.gltf or .glb)")
    read = read_gltf(p)
    doc = read[2]
    try:
        mesh = load_mesh(p)
    except ModelError as e:
        raise GltfError(str(e)) from None
    lo, hi = mesh.bounds
    msgs: list[str] = list(mesh.notes)
    found, notes = file_camera(doc, p, camera, lo, hi)
    preset = Preset(name=p.stem, scene="model", model=str(p), material=Material())
    msgs += notes
    if "KHR_lights_punctual" in (doc.get("extensionsUsed") or []) or (doc.get("extensions") or {}).get(
            "KHR_lights_punctual"):
        try:
            preset.lights, light_msgs = import_lights(p, read)
        except GltfError as e:              # the extension is there, no light of it usable
            light_msgs = [str(e)]
        msgs += light_msgs
    finish_scene(preset, found, lo, hi, msgs, "KHR_lights_punctual lights")
    blender_view(preset, msgs, (doc.get("asset") or {}).get("generator"))
    return preset, msgs


def finish_scene(preset: Preset, camera: Camera | None, lo, hi, msgs: list[str], what: str,
                 exposure: tuple[float, str] | None = None) -> None:
    """A scene preset's camera (framed where the file has none), its lights (a sun and a
    fill where it has none of ``what``) and exposure: ``exposure`` (EV, why) where the file
    has lights of its own and the format fixes one, else where the brightest light alone
    would clip at the model's centre."""
    if camera is None:
        position, target, far = cam.frame_box(preset.camera, lo, hi)
        radius = 0.5 * float(np.linalg.norm(np.subtract(hi, lo)))
        preset.camera = Camera(position=position, target=target, near=max(radius / 100, 1e-4), far=far)
    else:
        preset.camera = camera
    if not preset.lights:
        preset.lights = default_lights()
        msgs.append(f"the file has no {what}: a sun and a fill light are added to see it by")
    elif exposure is not None:
        preset.exposure_ev = exposure[0]
        msgs.append(f"exposure {exposure[0]:+.2f} EV: {exposure[1]}")
        return
    ev = exposure_for(preset.lights, 0.5 * (lo + hi), preset.material)
    if ev is not None and ev < CLIPS_BELOW:         # the brightest light alone would clip there
        preset.exposure_ev = ev
        msgs.append(f"exposure {ev:+.1f} EV: the brightest light maps to mid-grey at the model's centre "
                    f"(the lights keep their intensities)")
