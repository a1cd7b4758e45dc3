"""Lights with a size against Cycles (issue 41): Blender builds a floor and a box under a
rectangle, a square, a disk, a point light with a radius (a sphere), a spot, a spot with a
radius (a sphere shaped by the cone) and a sun
(tests/blender/area_cycles.py); Cycles renders each alone twice (seeds 1 and 2: its own noise),
direct light only on a Diffuse BSDF, shadows and soft falloff off, and Blender writes the scene
as USD. We open that stage whole (import-usd --scene: its meshes, camera and lights) and draw
each light alone, Lambert only, at pixel centres: ours is Cycles' picture times 1/683 (one scale
for every type: our photometry is its radiometry) and differs from it no more than Cycles' two
renders differ from each other, pixel by pixel; a point light in the rect's or disk's place is
far off (the size matters)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from test_blender import _bpy_python

pytest.importorskip("pxr", reason="usd-core is a test extra (pip install '.[test]')")
OpenEXR = pytest.importorskip("OpenEXR")
SCRIPT = Path(__file__).resolve().parent / "blender" / "area_cycles.py"
W, H, SAMPLES = 160, 90, 256
KINDS = {"rect": "rect", "square": "rect", "disk": "disk", "sphere": "sphere", "spot": "spot", "spot_r": "spot",
         "sun": "directional"}


@pytest.fixture(scope="module")
def blender_scene(tmp_path_factory):
    out = tmp_path_factory.mktemp("area_cycles")
    r = subprocess.run([_bpy_python(), str(SCRIPT), str(out), str(W), str(H), str(SAMPLES)],
                       capture_output=True, text=True, timeout=900)
    assert "DONE" in r.stdout, (r.stdout[-2000:], r.stderr[-2000:])
    return out


def _exr(path: Path) -> np.ndarray:
    return np.asarray(OpenEXR.File(str(path), separate_channels=True).channels()["R"].pixels, dtype=np.float64)


def _open(folder: Path):
    from lighteditor.io.usd.scene import open_usd_scene

    preset, _ = open_usd_scene(folder / "scene.usda")
    preset.material.specular = (0.0, 0.0, 0.0)              # Lambert only, as the Diffuse BSDF
    return preset


def _edges(img: np.ndarray) -> np.ndarray:
    """Pixels next to a jump of the sun's image (flat on each face): the outlines, where
    Cycles' pixel filter and our pixel centres see different surfaces."""
    e = np.zeros(img.shape, bool)
    jump = lambda a, b: np.abs(a - b) > 0.01 * np.maximum(np.abs(a), np.abs(b)) + 1e-9   # noqa: E731
    dx, dy = jump(img[:, 1:], img[:, :-1]), jump(img[1:], img[:-1])
    e[:, 1:] |= dx
    e[:, :-1] |= dx
    e[1:] |= dy
    e[:-1] |= dy
    return e


@pytest.mark.parametrize("name", list(KINDS))
def test_each_light_matches_cycles_within_its_noise(blender_scene, name):
    from lighteditor.api import render_linear

    preset = _open(blender_scene)
    by_name = {x.name: x for x in preset.lights}
    assert {n: by_name[n].type for n in KINDS} == KINDS     # every light opened, as its type
    assert by_name["spot_r"].radius == pytest.approx(0.3) and by_name["spot"].radius == 0.0
    sun = preset.copy()
    sun.lights = [by_name["sun"]]
    outline = _edges(render_linear(sun, (W, H), samples=1).astype(np.float64)[..., 0])
    a, b = _exr(blender_scene / f"{name}_1.exr"), _exr(blender_scene / f"{name}_2.exr")
    cycles = 0.5 * (a + b)
    preset.lights = [by_name[name]]
    ours = render_linear(preset, (W, H), samples=1).astype(np.float64)[..., 0]
    lit = (cycles > 0.02 * cycles.max()) & ~outline
    assert lit.sum() > 1000
    scale = float(np.median(cycles[lit] / ours[lit]))
    assert scale * 683.0 == pytest.approx(1.0, abs=2e-3)
    rel = np.abs(ours / 683.0 - cycles)[lit] / cycles[lit]
    noise = (np.abs(a - b) / 2.0)[lit] / cycles[lit]          # each render's distance from their mean
    assert np.median(rel) <= 1.5 * np.median(noise) + 5e-4, (np.median(rel), np.median(noise))
    assert np.percentile(rel, 95) <= 1.5 * np.percentile(noise, 95) + 2e-3, (np.percentile(rel, 95),
                                                                             np.percentile(noise, 95))


@pytest.mark.parametrize("name", ["rect", "disk"])
def test_a_point_in_its_place_is_far_off(blender_scene, name):
    from lighteditor.api import render_linear
    from lighteditor.scene.lights import Attenuation, PointLight

    preset = _open(blender_scene)
    light = next(x for x in preset.lights if x.name == name)
    cycles = 0.5 * (_exr(blender_scene / f"{name}_1.exr") + _exr(blender_scene / f"{name}_2.exr"))
    preset.lights = [PointLight(position=light.position, intensity=light.intensity, attenuation=Attenuation(1e-9, 0, 1))]
    ours = render_linear(preset, (W, H), samples=1).astype(np.float64)[..., 0] / 683.0
    lit = cycles > 0.05 * cycles.max()
    rel = np.abs(ours - cycles)[lit] / cycles[lit]
    assert np.percentile(rel, 90) > 0.2


def test_blender_reads_back_what_we_write(tmp_path):
    """Ours written as USD (io/usd/area_lights.py), read by Blender's USD importer: the shape,
    its size, the power (683 lm/W: a Blender area light of P watts is ours of 683 P / pi^2) and
    the place, as we meant them."""
    from lighteditor.io.usd.layer import write_usd_lights
    from lighteditor.scene.area_lights import DiskLight, RectLight, SphereLight
    from lighteditor.scene.lights import Preset

    k = 683.0 / np.pi ** 2
    p = Preset(lights=[RectLight(name="r", position=(0, 4, 2), direction=(0, -1, -0.5), width=3, height=1,
                                 intensity=60 * k),
                       DiskLight(name="d", position=(2, 3, 0), radius=0.3, intensity=40 * k),
                       SphereLight(name="s", position=(-2, 2.5, 1.5), radius=0.4, intensity=60 * k / 4)])
    write_usd_lights(p, tmp_path / "lights.usda")
    r = subprocess.run([_bpy_python(), str(Path(__file__).resolve().parent / "blender" / "read_usd_lights.py"),
                        str(tmp_path / "lights.usda")], capture_output=True, text=True, timeout=600)
    assert "DONE" in r.stdout, (r.stdout[-2000:], r.stderr[-2000:])
    got = {f[1]: f[2:] for f in (line.split() for line in r.stdout.splitlines() if line.startswith("LIGHT "))}
    num = lambda f: np.array([float(v) for v in f])          # noqa: E731
    assert got["r"][0] == "AREA" and got["r"][2] == "RECTANGLE"
    assert num(got["r"][1:2] + got["r"][3:5]) == pytest.approx([60.0, 3.0, 1.0], rel=1e-5)
    assert num(got["r"][6:12]) == pytest.approx([0, -2, 4, 0, 0.4472136, -0.8944272], abs=1e-5)   # Z up
    assert got["d"][0] == "AREA" and got["d"][2] == "DISK"
    assert num([got["d"][1], got["d"][3]]) == pytest.approx([40.0, 0.6], rel=1e-5)           # size: the diameter
    assert got["s"][0] == "POINT"
    assert num([got["s"][1], got["s"][5]]) == pytest.approx([60.0, 0.4], rel=1e-5)
