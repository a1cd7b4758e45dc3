"""Lights -> numpy arrays for the shader's uniform blocks. Imports no moderngl.

Colours are pre-multiplied by intensity, cone angles become cosines, ambient lights
are summed into one colour, positions are made relative to the shading origin (float64 on the
CPU), and lights that contribute nothing (disabled, black, zero intensity) are dropped.
Each record is a std140 struct of vec4s; its byte size is asserted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scene.area_lights import AREA_TYPES, drawn_with_size, frame, radiance, sized_spot
from ..scene.lighting import cone_cosines, contributes, profile_frame, unit
from ..scene.lights import AmbientLight, Attenuation, DirectionalLight, Light, PointLight, SpotLight
from .profiles import ProfileTable

NO_RANGE = 1e30        # att.w of a light without a range: (d / 1e30)^4 is 0 in float32 and float64

DIR_DTYPE = np.dtype([("color", "<f4", 4), ("L", "<f4", 4)])
POINT_DTYPE = np.dtype([("position", "<f4", 4), ("color", "<f4", 4), ("att", "<f4", 4)])
# cone = (cos_outer, cos_inner, 1/(cos_inner - cos_outer) or 0 for a hard edge, 1 for a smooth
# (Blender's smoothstep) edge or 0 for the seed's linear one);
# direction.w: the light's texel in the IES table + 1 (gpu/profiles.py), 0 for none
SPOT_DTYPE = np.dtype([("position", "<f4", 4), ("color", "<f4", 4), ("att", "<f4", 4),
                       ("direction", "<f4", 4), ("cone", "<f4", 4)])
# a light with a size (shaders/include/area.glsl): position.w its shape (AREA_TYPES' index:
# 0 rect, 1 disk, 2 sphere, 3 tube), color.rgb its radiance Le; a, b: a rect's half-width and
# half-height vectors (T w/2, B h/2), a disk's T r and B r, a tube's half axis D l/2 with a.w its
# radius; a sphere's radius in a.w (a spot with a radius: a sphere with color.w 1, its axis in
# a.xyz and its cone in b, as a spot record's)
AREA_DTYPE = np.dtype([("position", "<f4", 4), ("color", "<f4", 4), ("a", "<f4", 4), ("b", "<f4", 4)])
assert DIR_DTYPE.itemsize == 32
assert POINT_DTYPE.itemsize == 48
assert SPOT_DTYPE.itemsize == 80
assert AREA_DTYPE.itemsize == 64
DTYPES = {"directional": DIR_DTYPE, "point": POINT_DTYPE, "spot": SPOT_DTYPE, "area": AREA_DTYPE}


_SKIP = {"name", "temperature_k", "group", "ies"}     # fields that do not change the image (the profile does)


def light_key(light: Light) -> tuple:
    """Every field of a light that changes the image, as a hashable tuple: what culling's
    per-light bounds and relighting's record of what is drawn are keyed on (a profile by
    identity: one is read once and never changed)."""
    out = [type(light).__name__]
    for k, v in vars(light).items():
        if k in _SKIP:
            continue
        if k == "profile":
            v = None if v is None else ("profile", id(v))
        elif k == "direction" and isinstance(light, PointLight) and light.profile is None:
            continue                 # an unprofiled point light's direction is not drawn
        out.append((v.constant, v.linear, v.quadratic) if isinstance(v, Attenuation) else v)
    return tuple(out)


def drawn(light: Light) -> Light:
    """The light as the renderer draws it: a point light with an IES profile is a spot light
    with a hard cone covering the profile's vertical range (a full turn past 90 degrees, so
    every bound that takes spot cones stays exact for it); any other light as it is."""
    if not isinstance(light, PointLight) or light.profile is None:
        return light
    top = float(light.profile.vertical[-1])
    cone = 2.0 * top if top <= 90.0 else 360.0
    return SpotLight(color=light.color, intensity=light.intensity, position=light.position,
                     direction=light.direction, attenuation=light.attenuation, inner_cone_deg=cone,
                     outer_cone_deg=cone, name=light.name, enabled=light.enabled, cast_shadows=light.cast_shadows,
                     group=light.group, range=light.range, ies=light.ies, ies_rotation_deg=light.ies_rotation_deg,
                     profile=light.profile)


def light_range(light) -> float:
    """The light's range for ``att.w`` (world units); :data:`NO_RANGE` where it has none."""
    r = getattr(light, "range", None)
    return NO_RANGE if r is None else float(r)


@dataclass
class PackedLights:
    """What the shader needs, ready to upload. Positions are relative to the origin."""

    ambient: np.ndarray
    directional: np.ndarray
    point: np.ndarray
    spot: np.ndarray
    area: np.ndarray = None         # AREA_DTYPE records (None: none)
    area_spec: bool = True          # their specular term is drawn (False: no surface has a ks)
    ies: np.ndarray | None = None   # the IES profiles' table (gpu/profiles.py), (texels, 4) float32
    ies_mode: int = 0               # the shaders' IES define (ProfileTable.mode)
    casting: tuple = ()          # per shadow-cache bit k, the geometry key of the light with flag 1 + k
    all_cached: bool = True      # every casting light has a bit (at most CACHE_BITS of them)

    @property
    def area_counts(self) -> tuple[int, int, int, int]:
        """How many rect, disk, sphere and tube lights (the area records' order)."""
        if self.area is None or not len(self.area):
            return (0, 0, 0, 0)
        kinds = np.rint(self.area["position"][:, 3]).astype(int)
        return tuple(int((kinds == k).sum()) for k in range(4))

    @property
    def area_kinds(self) -> int:
        """The shaders' AREA_KINDS: bit k set where the scene has AREA_TYPES[k]."""
        return sum(1 << k for k, n in enumerate(self.area_counts) if n)

    @property
    def counts(self) -> dict[str, int]:
        return {"directional": len(self.directional), "point": len(self.point),
                "spot": len(self.spot), "area": 0 if self.area is None else len(self.area),
                "area_kinds": self.area_kinds, "area_spec": self.area_spec}


def live_lights(lights: list[Light]):
    """(ambient rgb sum, directional, point, spot lists) of the lights that contribute,
    in the order the shader's arrays hold them."""
    return _by_type([drawn(light) for light in lights if contributes(light)])


def _by_type(live: list[Light]):
    ambient = np.zeros(3, dtype=np.float64)
    for a in live:
        if isinstance(a, AmbientLight):
            ambient += a.intensity * np.asarray(a.color, dtype=np.float64)
    return (ambient, [x for x in live if isinstance(x, DirectionalLight)],
            [x for x in live if isinstance(x, PointLight)],
            [x for x in live if isinstance(x, SpotLight) and not sized_spot(x)])   # (a spot with a radius: area)


def area_spec(preset) -> bool:
    """Whether the lights with a size need their specular term compiled in: some surface has a
    ks (the material's, or a model's own)."""
    return max(preset.material.specular) > 0 or preset.scene == "model"


def spot_cone(x) -> tuple[float, float, float, float]:
    """A spot's ``cone`` vec4 (SPOT_DTYPE's, and a spot with a radius's ``b``)."""
    ci, co, hard = cone_cosines(x.inner_cone_deg, x.outer_cone_deg)
    co = -2.0 if hard and co <= -1.0 + 1e-12 else co    # a full turn: every direction, float32 too
    return (co, ci, 0.0 if hard else 1.0 / (ci - co), 1.0 if x.cone_falloff == "smooth" else 0.0)


def _shape(x) -> int:
    """A light with a size's index in AREA_TYPES (a spot with a radius is a sphere)."""
    return AREA_TYPES.index("sphere" if x.type == "spot" else x.type)


def area_lights(lights: list) -> list:
    """The lights with a size among ``lights`` that contribute, in their records' order: sorted
    by shape (rect, disk, sphere, tube: the shader's loops, include/area.glsl), stable."""
    return sorted((x for x in lights if drawn_with_size(x) and contributes(x)), key=_shape)


def pack_area(lights: list, origin) -> np.ndarray:
    """:func:`area_lights` of ``lights`` (a spot with a radius is a sphere shaped by its cone) as
    AREA_DTYPE records."""
    o = np.asarray(origin, dtype=np.float64)
    live = area_lights(lights)
    a = np.zeros(len(live), AREA_DTYPE)
    for x, rec in zip(live, a):
        t, b, d = frame(x)
        rec["position"] = (*(np.asarray(x.position, dtype=np.float64) - o), _shape(x))
        rec["color"][:3] = radiance(x)
        if x.type == "spot":            # a sphere shaped by the cone: its axis in a.xyz, the cone in b
            rec["color"][3] = 1.0
            rec["a"] = (*unit(x.direction), x.radius)
            rec["b"] = spot_cone(x)
            continue
        if x.type == "rect":
            rec["a"][:3], rec["b"][:3] = 0.5 * x.width * t, 0.5 * x.height * b
        elif x.type == "disk":
            rec["a"][:3], rec["b"][:3] = x.radius * t, x.radius * b
        elif x.type == "tube":
            rec["a"] = (*(0.5 * x.length * d), x.radius)
        else:
            rec["a"][3] = x.radius
    return a


def pack(lights: list[Light], origin=(0.0, 0.0, 0.0), shadows: bool = True) -> PackedLights:
    """Pack ``lights`` with world positions made relative to ``origin`` (the shading origin).
    With ``shadows``, each record's shadow flag (``L.w``, ``position.w``) says whether the
    light casts shadows; without, no light does."""
    o = np.asarray(origin, dtype=np.float64)
    live = [drawn(light) for light in lights if contributes(light)]
    ambient, dirs, points, spots = _by_type(live)
    profiles = ProfileTable()

    d = np.zeros(len(dirs), DIR_DTYPE)
    if dirs:
        d["color"][:, :3] = [np.multiply(x.color, x.intensity) for x in dirs]
        d["L"][:, :3] = [-unit(x.direction) for x in dirs]

    p = np.zeros(len(points), POINT_DTYPE)
    if points:
        p["position"][:, :3] = [np.asarray(x.position, dtype=np.float64) - o for x in points]
        p["color"][:, :3] = [np.multiply(x.color, x.intensity) for x in points]
        p["att"] = [(x.attenuation.constant, x.attenuation.linear, x.attenuation.quadratic, light_range(x))
                    for x in points]

    s = np.zeros(len(spots), SPOT_DTYPE)
    if spots:
        s["position"][:, :3] = [np.asarray(x.position, dtype=np.float64) - o for x in spots]
        s["color"][:, :3] = [np.multiply(x.color, x.intensity) for x in spots]
        s["att"] = [(x.attenuation.constant, x.attenuation.linear, x.attenuation.quadratic, light_range(x))
                    for x in spots]
        s["direction"][:, :3] = [unit(x.direction) for x in spots]
        for x, rec in zip(spots, s):
            if x.profile is not None:
                rec["direction"][3] = profiles.slot(x.profile, profile_frame(x.direction, x.ies_rotation_deg)[0])
        s["cone"] = [spot_cone(x) for x in spots]
    casting = ()
    all_cached = True
    if shadows:
        # the flag of a casting light is 1 + its bit in the shadow cache (the lights' order);
        # past CACHE_BITS lights, NO_CACHE_BIT: always traced
        order = [x for x in live if getattr(x, "cast_shadows", False)]
        bit = {id(x): k for k, x in enumerate(order)}

        def flag(x) -> float:
            if not x.cast_shadows:
                return 0.0
            k = bit[id(x)]
            return 1.0 + k if k < CACHE_BITS else NO_CACHE_BIT

        d["L"][:, 3] = [flag(x) for x in dirs]
        p["position"][:, 3] = [flag(x) for x in points]
        s["position"][:, 3] = [flag(x) for x in spots]
        casting = tuple(shadow_key(x) for x in order[:CACHE_BITS])
        all_cached = len(order) <= CACHE_BITS
    return PackedLights(ambient=ambient.astype(np.float32), directional=d, point=p, spot=s,
                        area=pack_area(lights, o), ies=profiles.data(),
                        ies_mode=profiles.mode,
                        casting=casting, all_cached=all_cached)


CACHE_BITS = 32          # casting lights whose visibility the shadow cache keeps (gpu/shadow_cache.py)
NO_CACHE_BIT = 1000.0    # the flag of a casting light past them


def shadow_key(light) -> tuple:
    """What a light's shadow rays depend on: its kind, place, direction and cone (the
    occluder masks use the cone), not its colour, intensity or falloff."""
    return (light.type, tuple(getattr(light, "position", ())), tuple(getattr(light, "direction", ())),
            getattr(light, "inner_cone_deg", None), getattr(light, "outer_cone_deg", None))


def casts_shadows(packed: PackedLights) -> bool:
    """Whether any packed light has its shadow flag set (the shader traces shadow rays)."""
    return bool((packed.directional["L"][:, 3] > 0.5).any() or (packed.point["position"][:, 3] > 0.5).any()
                or (packed.spot["position"][:, 3] > 0.5).any())


def bucket(n: int) -> int:
    """Array capacity compiled for ``n`` lights: 0, then powers of two (1, 2, 4, 8...)."""
    if n <= 0:
        return 0
    return 1 << (n - 1).bit_length()
