"""The benchmarks' scenes: generated planes of many lights, the seed-like scenes of 1 to 4
lights, the shipped presets (and their shadowless twins), and a model that casts shadows;
which light a drag moves."""

from __future__ import annotations

import colorsys
import random

from ..scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    Material,
    PointLight,
    Preset,
    SpotLight,
)


# ---- scenes -------------------------------------------------------------------------------
def generated_scene(n: int, rows=(7, 13, 20), area: float = 40.0, ambient: float = 0.0,
                    seed: int = 1, name: str = "") -> Preset:
    """n point and spot lights (alternating) with Ogre ``rows`` over an area x area region
    of the plane, seen from above; ``ambient`` adds a grey ambient light (bright scenes)."""
    rng = random.Random(seed)
    lights = [AmbientLight(color=(ambient,) * 3, name="fill")] if ambient > 0 else []
    h = area / 2
    for i in range(n):
        c = colorsys.hsv_to_rgb(rng.random(), 0.6, 1.0)
        pos = (rng.uniform(-h, h), rng.uniform(0.5, 2.0), rng.uniform(-h, h))
        att = Attenuation.ogre(rng.choice(rows))
        if i % 2:
            lights.append(SpotLight(color=c, position=(pos[0], pos[1] + 1.5, pos[2]), attenuation=att,
                                    direction=(rng.uniform(-0.4, 0.4), -1.0, rng.uniform(-0.4, 0.4)),
                                    inner_cone_deg=30, outer_cone_deg=60, name=f"spot {i}"))
        else:
            lights.append(PointLight(color=c, position=pos, attenuation=att, name=f"point {i}"))
    height = area * 1.1
    return Preset(name=name or f"{n} lights, Ogre {rows[0]}-{rows[-1]}", scene="plane",
                  camera=Camera(position=(0.0, height, 0.01), target=(0, 0, 0), up=(0, 0, -1),
                                fov_y_deg=50.0, far=10 * height),
                  material=Material(diffuse=(0.7, 0.7, 0.7), specular=(0.3, 0.3, 0.3), shininess=32),
                  background=(0.0, 0.0, 0.0), lights=lights)


def few_lights(n: int) -> Preset:
    kinds = [DirectionalLight(color=(0.5, 0.5, 0.45), direction=(-0.3, -1, -0.2), name="sun"),
             PointLight(color=(1, 0.6, 0.3), position=(2, 1.5, 1), name="lamp"),
             SpotLight(color=(0.3, 0.6, 1), position=(-2, 5, -1), direction=(0.3, -1, 0.1), name="spot"),
             AmbientLight(color=(0.05, 0.05, 0.05), name="fill")]
    return Preset(name=f"{n} light{'s' if n > 1 else ''} (seed-like)", scene="plane",
                  camera=Camera(position=(0, 6, 12)), lights=kinds[:n])


def suite_scenes(quick: bool = False) -> list[Preset]:
    from ..io.preset_files import load
    from ..io.resources import shipped_presets

    scenes = [few_lights(1), few_lights(3), few_lights(4),
              generated_scene(100, (7, 13, 20), name="100 short-range (Ogre 7-20), dark"),
              generated_scene(100, (7, 13, 20), ambient=0.2, seed=2, name="100 short-range, bright ambient"),
              generated_scene(64, (100, 160, 200), seed=3, name="64 long-range (Ogre 100-200)"),
              generated_scene(32, (13, 20, 32), area=20.0, seed=4, name="32 mid-range, dense")]
    if quick:
        return [few_lights(2), generated_scene(12, (7, 13), area=20.0, name="12 short-range")]
    scenes += model_scenes()
    for path in shipped_presets():
        preset = load(path)
        scenes.append(preset)
        if path.stem == "hundred_short":        # its drag against a scene of only the moved light
            scenes.append(only_light(preset, drag_light_index(preset), f"{preset.name}: only the moved light"))
        if any(getattr(x, "cast_shadows", False) for x in preset.lights):
            off = preset.copy()
            off.name = f"{preset.name} (shadows off)"
            for x in off.lights:
                if hasattr(x, "cast_shadows"):
                    x.cast_shadows = False
            scenes.append(off)
    return scenes


MODEL_TRIANGLES = 3340


def model_scenes(triangles: int = MODEL_TRIANGLES) -> list[Preset]:
    """A model (a UV sphere of about ``triangles`` triangles on a slab, written as a GLB into
    the temporary folder) under a point and a directional light that cast shadows, and the
    same with shadows off: what shadow rays through the model's hierarchy cost."""
    import tempfile
    from pathlib import Path

    from .model import sphere_glb

    folder = Path(tempfile.gettempdir()) / "lighteditor-bench"
    folder.mkdir(exist_ok=True)
    path = sphere_glb(folder / f"sphere_on_slab_{triangles}.glb", triangles - 12, ground=True)
    from ..io.models import load_mesh

    n = len(load_mesh(path).indices) // 3
    on = Preset(name=f"a model, {n:,} triangles (2 casting)", scene="model", model=str(path),
                camera=Camera(position=(3.3, 3.0, 4.8), target=(0.0, -0.6, 0.0), near=0.01, far=100.0),
                lights=[AmbientLight(color=(0.05, 0.05, 0.05), name="fill"),
                        PointLight(color=(1.0, 0.9, 0.8), position=(2.64, 3.0, -0.96), cast_shadows=True,
                                   name="lamp"),
                        DirectionalLight(color=(0.4, 0.4, 0.5), direction=(0.5, -1.0, -0.3), cast_shadows=True,
                                         name="sun")])
    off = on.copy()
    off.name = f"a model, {n:,} triangles (shadows off)"
    for x in off.lights:
        if hasattr(x, "cast_shadows"):
            x.cast_shadows = False
    mapped = off.copy()           # the same sphere with a normal map (io/surface.py): what the map costs
    mapped.name = f"a model, {n:,} triangles, normal map (shadows off)"
    mapped.model = str(sphere_glb(folder / f"sphere_on_slab_{triangles}_mapped.glb", triangles - 12, ground=True,
                                  normal_map=True))
    return [on, off, mapped]


def drag_light_index(preset: Preset, light: int | None = None) -> int:
    """The light a drag moves: ``light``, or the first enabled point or spot light."""
    if light is not None:
        if not 0 <= light < len(preset.lights) or not isinstance(preset.lights[light], (PointLight, SpotLight)):
            raise ValueError(f"--light {light}: not a point or spot light of this preset "
                             f"({len(preset.lights)} lights)")
        return light
    for i, x in enumerate(preset.lights):
        if x.enabled and isinstance(x, (PointLight, SpotLight)):
            return i
    raise ValueError("the preset has no enabled point or spot light to drag")


def only_light(preset: Preset, index: int, name: str = "") -> Preset:
    """The preset holding only light ``index`` (the drag's one-light comparison)."""
    one = preset.copy()
    one.lights = [one.lights[index]]
    one.name = name or f"{preset.name}: only the moved light"
    return one
