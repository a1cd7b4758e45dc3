"""Plain data: the light types (the area lights in area_lights.py), the material, the camera and the preset.

No GPU state lives here. All colours are linear RGB; positions are world units;
directions are world-space vectors (any non-zero length); angles are degrees.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, Union

from .area_lights import AREA_CLASSES, AREA_TYPES, DiskLight, RectLight, SphereLight, TubeLight
from .attenuation import DEFAULT_DISTANCE, row_for_distance

Vec3 = tuple[float, float, float]
SCENES = ("showcase", "plane")        # built in; "model" is the user's own (Preset.model)
ENCODINGS = ("srgb", "linear")
LIGHT_TYPES = ("ambient", "directional", "point", "spot") + AREA_TYPES   # the area lights: scene/area_lights.py


@dataclass
class Attenuation:
    """``1 / (constant + linear*d + quadratic*d^2)``, d in world units."""

    constant: float = 1.0
    linear: float = 0.09
    quadratic: float = 0.032

    @classmethod
    def ogre(cls, distance: int = DEFAULT_DISTANCE) -> Attenuation:
        row = row_for_distance(distance)
        return cls(row.constant, row.linear, row.quadratic)

    def at(self, d: float, range_: float | None = None) -> float:
        """The falloff at distance ``d``, windowed to 0 at ``range_`` (world units) when given."""
        return (1.0 / (self.constant + self.linear * d + self.quadratic * d * d)) * range_window(d, range_)


def range_window(d, range_: float | None):
    """glTF KHR_lights_punctual's window ``clamp(1 - (d/range)^4, 0, 1)^2``; 1 without a range.
    Works on floats and numpy arrays."""
    if range_ is None:
        return 1.0 if isinstance(d, (int, float)) else d * 0.0 + 1.0
    x = d / range_
    w = 1.0 - x * x * x * x
    w = min(max(w, 0.0), 1.0) if isinstance(w, (int, float)) else w.clip(0.0, 1.0)
    return w * w


@dataclass
class AmbientLight:
    """Uniform light: adds ``intensity * color * kd`` everywhere."""

    color: Vec3 = (0.05, 0.05, 0.05)
    intensity: float = 1.0
    name: str = ""
    enabled: bool = True
    temperature_k: float | None = None   # the black-body temperature ``color`` came from
    group: str = ""                   # its light group in render passes (format v3); "": a group of its own
    type: Literal["ambient"] = field(default="ambient", init=False, repr=False)


@dataclass
class DirectionalLight:
    """Light from infinitely far along ``direction`` (the way the light travels)."""

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    direction: Vec3 = (-0.2, -1.0, -0.3)
    name: str = ""
    enabled: bool = True
    cast_shadows: bool = False        # blocked by scene geometry: hard shadows (format v2)
    temperature_k: float | None = None   # the black-body temperature ``color`` came from
    group: str = ""                   # its light group in render passes (format v3); "": a group of its own
    type: Literal["directional"] = field(default="directional", init=False, repr=False)


@dataclass
class PointLight:
    """Omnidirectional light at ``position`` (world units) with attenuation."""

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: Vec3 = (0.0, 2.0, 0.0)
    attenuation: Attenuation = field(default_factory=Attenuation.ogre)
    name: str = ""
    enabled: bool = True
    cast_shadows: bool = False        # blocked by scene geometry: hard shadows (format v2)
    temperature_k: float | None = None   # the black-body temperature ``color`` came from
    group: str = ""                   # its light group in render passes (format v3); "": a group of its own
    range: float | None = None        # world units: att * clamp(1 - (d/range)^4, 0, 1)^2 (glTF's window); None: none
    ies: str | None = None            # an IES profile (format v4): the file, as written (relative to the preset)
    ies_rotation_deg: float = 0.0     # the profile turned about the light's direction (scene/lighting.py)
    direction: Vec3 = (0.0, -1.0, 0.0)   # with a profile: its vertical angle 0 (nadir)
    profile: object = field(default=None, compare=False, repr=False)   # the IesProfile read (io/ies/lights.py)
    type: Literal["point"] = field(default="point", init=False, repr=False)


@dataclass
class SpotLight:
    """A point light limited to a cone around ``direction``.

    ``inner_cone_deg``/``outer_cone_deg`` are FULL opening angles in degrees
    (the seed's ``cos(spotcone_fov/2)``); 0 <= inner <= outer <= 180. ``cone_falloff``: how
    the factor rises from 0 at the outer cone to 1 at the inner one, over t = (cos theta -
    cos(outer/2)) / (cos(inner/2) - cos(outer/2)): "linear" (the seed's ramp, t) or "smooth"
    (Blender's and Cycles' blend, smoothstep t^2 (3 - 2t); Blender's spot size is the outer
    cone and its blend (cos(inner/2) - cos(outer/2)) / (1 - cos(outer/2)): scene/lighting.py).
    """

    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    position: Vec3 = (0.0, 4.0, 0.0)
    direction: Vec3 = (0.0, -1.0, 0.0)
    attenuation: Attenuation = field(default_factory=Attenuation.ogre)
    inner_cone_deg: float = 25.0
    outer_cone_deg: float = 35.0
    name: str = ""
    enabled: bool = True
    cast_shadows: bool = False        # blocked by scene geometry: hard shadows (format v2)
    temperature_k: float | None = None   # the black-body temperature ``color`` came from
    group: str = ""                   # its light group in render passes (format v3); "": a group of its own
    range: float | None = None        # world units: att * clamp(1 - (d/range)^4, 0, 1)^2 (glTF's window); None: none
    ies: str | None = None            # an IES profile (format v4): the file, as written (relative to the preset)
    ies_rotation_deg: float = 0.0     # the profile turned about the light's direction (scene/lighting.py)
    profile: object = field(default=None, compare=False, repr=False)   # the IesProfile read (io/ies/lights.py)
    cone_falloff: Literal["linear", "smooth"] = "linear"   # the cone's edge (format v5): see above
    radius: float = 0.0               # > 0 (format v5): a sphere light shaped by the cone (scene/area_lights.py)
    type: Literal["spot"] = field(default="spot", init=False, repr=False)


Light = Union[AmbientLight, DirectionalLight, PointLight, SpotLight, RectLight, DiskLight, SphereLight, TubeLight]
LIGHT_CLASSES: dict[str, type] = {
    "ambient": AmbientLight,
    "directional": DirectionalLight,
    "point": PointLight,
    "spot": SpotLight,
    **AREA_CLASSES,
}


@dataclass
class Material:
    """Phong material: diffuse kd and specular ks (linear RGB), shininess s > 0."""

    diffuse: Vec3 = (0.8, 0.8, 0.8)
    specular: Vec3 = (0.5, 0.5, 0.5)
    shininess: float = 32.0
    model_colors: bool = False   # a model's meshes use their own base colour as kd (diffuse: the fallback)


@dataclass
class Camera:
    """Right-handed look-at camera; vertical field of view in degrees."""

    position: Vec3 = (0.0, 6.0, 12.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y_deg: float = 45.0
    near: float = 0.1
    far: float = 500.0


@dataclass
class Preset:
    """Everything a preset file holds: lights, camera, material, scene, output."""

    name: str = "Untitled"
    scene: str = "showcase"
    camera: Camera = field(default_factory=Camera)
    material: Material = field(default_factory=Material)
    encoding: str = "srgb"
    exposure_ev: float = 0.0       # radiance times 2^EV before the 8-bit encoding (format v3)
    view: str = "standard"         # the view transform (format v6): "standard" (clamp, then ``encoding``) or a
                                   # view of ``display`` in the OCIO config ``color_config`` (lighteditor/color/)
    look: str = ""                 # an OCIO look applied with the view ("" none)
    display: str = ""              # the OCIO display ("" the config's default)
    color_config: str = ""         # "" ($OCIO, else OCIO's built-in CG config), "builtin", "blender" or a path
    background: Vec3 = (0.05, 0.05, 0.07)
    lights: list[Light] = field(default_factory=list)
    model: str | None = None       # scene == "model": the file, as written (relative to base_dir)
    ground: bool = False           # scene == "model": a ground under it (scene/ground.py; format v3)
    base_dir: Path | None = field(default=None, compare=False, repr=False)   # the preset's folder

    def copy(self) -> Preset:
        return copy.deepcopy(self)

    def model_path(self) -> Path | None:
        """The model file (absolute when the preset's folder is known)."""
        if self.scene != "model" or not self.model:
            return None
        p = Path(self.model).expanduser()
        if not p.is_absolute() and self.base_dir is not None:
            p = self.base_dir / p
        return p
