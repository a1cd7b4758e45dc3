"""Lights with a size (issue 41): rect, disk, sphere and tube lights drawn by the GPU's closed
forms and bounds (shaders/include/area.glsl) against the float64 reference's quadrature over
the light's own surface (reference/area_lights.py): every case within 1 code, the point limit,
the shape mattering, the format."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

import lighteditor as le
from lighteditor.reference.area_lights import area_light
from lighteditor.reference.encode import encode
from lighteditor.reference.plane import _hit_plane, pixel_rays
from lighteditor.scene import presets
from lighteditor.scene.area_lights import DiskLight, RectLight, SphereLight, TubeLight, frame, radiance
from lighteditor.scene.lights import Attenuation, Camera, PointLight, Preset, SpotLight

pytestmark = pytest.mark.once       # numerics alike on every Python: .ci/run's first only (conftest.py)

W, H = 48, 36


def _plane(light, s: float, ks=(0.5, 0.5, 0.5), camera=None, exposure_ev: float = 0.0) -> Preset:
    p = Preset(scene="plane", lights=[light], background=(0.0, 0.0, 0.0), exposure_ev=exposure_ev,
               camera=camera or Camera(position=(0.0, 4.0, 6.0), target=(0.0, 0.0, 0.0)))
    p.material.shininess = s
    p.material.specular = ks
    return p


def _gpu_and_reference(preset: Preset, every: int = 4, panels=None):
    """(GPU linear, reference linear) at every ``every``-th pixel that sees the plane."""
    img = le.render_linear(preset, (W, H), samples=1).astype(np.float64)
    P, ok = _hit_plane(preset, pixel_rays(preset, W, H))
    idx = np.flatnonzero(ok.reshape(-1))[::every]
    Pp = P.reshape(-1, 3)[idx]
    N = np.tile([0.0, 1.0, 0.0], (len(Pp), 1))
    V = np.asarray(preset.camera.position) - Pp
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    m = preset.material
    ref = area_light(preset.lights[0], Pp, N, V, m.diffuse, np.asarray(m.specular), m.shininess, panels=panels)
    return img.reshape(-1, 3)[idx], ref


def _codes(a: np.ndarray, ev: float = 0.0) -> np.ndarray:
    return np.round(encode(np.clip(a * 2.0 ** ev, 0.0, 1.0), "srgb") * 255.0)


CASES = {
    "rect s1": (RectLight(position=(0, 1.5, 0), width=2, height=1, intensity=2.0), 1.0),
    "rect s2": (RectLight(position=(0, 1.5, 0), width=2, height=1, intensity=2.0), 2.0),
    "rect s7.5": (RectLight(position=(0, 1.5, 0), width=2, height=1, intensity=2.0), 7.5),
    "rect s64": (RectLight(position=(0, 1.5, 0), direction=(0, -1, -0.4), width=2, height=1, intensity=2.0), 64.0),
    "rect s300": (RectLight(position=(0, 1.5, 0), direction=(0, -1, -0.4), width=2, height=1, intensity=2.0), 300.0),
    "rect horizon": (RectLight(position=(0, 0.5, 0), direction=(1, -0.3, 0.2), width=2, height=1, intensity=2.0), 32.0),
    "rect grazing": (RectLight(position=(0, 0.4, 0), direction=(1, -0.02, 0), tangent=(0, 0, 1), width=2,
                               height=0.6, intensity=3.0), 7.5),
    "rect touching": (RectLight(position=(0, 0.03, 0), width=1, height=1, intensity=0.5), 32.0),
    "rect huge": (RectLight(position=(0, 1.0, 0), width=60, height=60, intensity=3000.0), 2.0),
    "disk s7.5": (DiskLight(position=(0, 1.5, 0), direction=(0.3, -1, 0), radius=0.8), 7.5),
    "disk s64": (DiskLight(position=(0, 1.5, 0), direction=(0, -1, -0.4), radius=0.8), 64.0),
    "disk horizon": (DiskLight(position=(0, 0.3, 0), direction=(1, -0.4, 0), radius=0.6), 2.0),
    "sphere s1": (SphereLight(position=(0, 1, 0), radius=0.5), 1.0),
    "sphere s300": (SphereLight(position=(0, 1, 0), radius=0.5), 300.0),
    "sphere touching": (SphereLight(position=(0, 0.52, 0), radius=0.5), 32.0),
    "sphere horizon": (SphereLight(position=(0, 0.2, 0.8), radius=0.5), 7.5),
    "spot radius": (SpotLight(position=(0, 1.2, 0), direction=(0.3, -1, 0), radius=0.4, inner_cone_deg=40,
                              outer_cone_deg=80, cone_falloff="smooth", intensity=2.0), 32.0),
    "spot radius horizon": (SpotLight(position=(0, 0.3, 0.5), direction=(1, -0.5, 0), radius=0.4, inner_cone_deg=60,
                                      outer_cone_deg=120, intensity=2.0), 7.5),
    "tube s7.5": (TubeLight(position=(0, 1, 0), length=2, radius=0.1), 7.5),
    "tube horizon": (TubeLight(position=(0, 0.3, 0), direction=(1, 1, 0), length=2, radius=0.1), 32.0),
    "tube end-on": (TubeLight(position=(0, 1.2, 0), direction=(0.2, 1, 0.1), length=1.5, radius=0.3), 64.0),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_within_one_code_of_the_reference(name):
    light, s = CASES[name]
    gpu, ref = _gpu_and_reference(_plane(light, s))
    assert ref.max() > 0.05, "the case lights the plane"
    codes = np.abs(_codes(gpu) - _codes(ref)).max()
    assert codes <= 1, (name, codes)
    # and in radiance: the bound of the method, not only the 8 bits
    err = np.abs(gpu - ref).max(axis=1)
    # a spot with a radius where its cone's edge crosses the cap is a quadrature (no bound yet), which
    # the horizon's kink slows: 5e-3 measured there
    tol = 6e-3 if name == "spot radius horizon" else 2e-3
    assert (err <= tol * np.maximum(ref.max(axis=1), 0.02)).all(), (name, float(err.max()))


def test_the_reference_converges():
    """The reference's own error (halving its panels) is far under the step the test allows."""
    light, s = CASES["rect horizon"]
    p = _plane(light, s)
    _, fine = _gpu_and_reference(p, every=9, panels=96)
    _, coarse = _gpu_and_reference(p, every=9, panels=48)
    assert np.abs(fine - coarse).max() < 2e-4 * fine.max()


@pytest.mark.parametrize("kind", ["sphere", "rect", "disk"])
def test_a_tiny_light_is_its_point_limit(kind):
    """Shrunk to nothing, a sphere is today's point light of the same intensity (inverse
    square), a rect or disk that point light falling with the cosine away from its normal."""
    at = (0.5, 1.2, -0.3)
    tiny = {"sphere": SphereLight(position=at, radius=1e-3, intensity=2.0),
            "rect": RectLight(position=at, direction=(0, -1, 0), width=2e-3, height=1e-3, intensity=2.0),
            "disk": DiskLight(position=at, direction=(0, -1, 0), radius=1e-3, intensity=2.0)}[kind]
    point = PointLight(position=at, intensity=2.0, attenuation=Attenuation(1e-12, 0.0, 1.0))
    img_tiny = le.render_linear(_plane(tiny, 32.0), (W, H), samples=1)
    img_point = le.render_linear(_plane(point, 32.0), (W, H), samples=1)
    if kind != "sphere":            # the cosine at the light: build it into the point's image
        P, ok = _hit_plane(_plane(point, 32.0), pixel_rays(_plane(point, 32.0), W, H))
        v = np.asarray(at) - P
        cos_l = np.clip(v[..., 1] / np.linalg.norm(v, axis=-1), 0.0, None)
        img_point = img_point * np.where(ok, cos_l, 0.0)[..., None]
    assert np.abs(_codes(img_tiny) - _codes(img_point)).max() <= 1
    assert img_point.max() > 0.05


def test_the_shape_matters():
    """A rect 2 x 1 is far from a point light of the same intensity: the feature shows."""
    rect = RectLight(position=(0, 1.0, 0), width=2, height=1, intensity=2.0)
    point = PointLight(position=(0, 1.0, 0), intensity=2.0, attenuation=Attenuation(1e-12, 0.0, 1.0))
    a = _codes(le.render_linear(_plane(rect, 32.0), (W, H), samples=1))
    b = _codes(le.render_linear(_plane(point, 32.0), (W, H), samples=1))
    assert np.abs(a - b).max() > 40


def test_curved_receivers_in_the_showcase():
    """The showcase's spheres and boxes under a rect and a sphere light, 8 bits against the
    whole-scene reference (its own rays, normals and material)."""
    p = Preset(scene="showcase", lights=[RectLight(position=(0, 4, 2), direction=(0, -1, -0.5), width=3, height=1,
                                                   intensity=6.0),
                                         SphereLight(position=(-2.0, 2.5, 1.5), radius=0.4, intensity=3.0)])
    img = le.render(p, (48, 36), samples=1)
    ref = le.render_reference(p, (48, 36), samples=1)
    assert le.compare(img, ref).max_error <= 1


def test_unnormalized_is_radiance_itself():
    light = DiskLight(radius=0.5, intensity=3.0, color=(1.0, 0.5, 0.25), normalize=False)
    assert np.allclose(radiance(light), [3.0, 1.5, 0.75])
    light.normalize = True
    assert np.allclose(radiance(light), np.array([3.0, 1.5, 0.75]) / (np.pi * 0.25))


def test_format_round_trip_and_messages():
    p = Preset(lights=[RectLight(width=2.5, height=0.5, tangent=(0, 0, 1)), DiskLight(radius=0.3, normalize=False),
                       SphereLight(radius=0.2, group="key"), TubeLight(length=3.0, radius=0.02)])
    text = presets.dumps(p)
    assert json.loads(text)["version"] == 5
    assert presets.loads(text).lights == p.lights
    d = json.loads(text)
    d["lights"][0]["width"] = 0
    with pytest.raises(presets.PresetError, match=r"lights\[0\].width: must be > 0"):
        presets.preset_from_dict(d)
    d["lights"][0]["width"] = 1
    d["lights"][0]["tangent"] = [0, -3, 0]
    with pytest.raises(presets.PresetError, match=r"lights\[0\].tangent: must not be parallel to direction"):
        presets.preset_from_dict(d)
    d["lights"][0]["tangent"] = [1, 0, 0]
    d["lights"][1]["cast_shadows"] = True
    with pytest.raises(presets.PresetError, match=r"lights\[1\].cast_shadows: disk lights cast no shadows yet"):
        presets.preset_from_dict(d)
    del d["lights"][1]["cast_shadows"]
    d["lights"][2]["radus"] = 1
    with pytest.raises(presets.PresetError, match=r"lights\[2\].radus: unknown key \(did you mean 'radius'\?\)"):
        presets.preset_from_dict(d)
    del d["lights"][2]["radus"]
    d["version"] = 4
    with pytest.raises(presets.PresetError, match=r"lights\[0\].type: 'rect' lights need \"version\": 5"):
        presets.preset_from_dict(d)


def test_an_area_light_edit_relights_only_it(gl_ctx):
    """Dragging a rect's width or a sphere's radius among many lights: incremental relighting
    (gpu/relight.py) shades the one light from the deep framebuffer; the frame equals a full one."""
    from lighteditor.gpu.renderer import Renderer

    p = Preset(scene="showcase", lights=[RectLight(position=(0, 4, 2), direction=(0, -1, -0.5), width=3, height=1,
                                                   intensity=6.0),
                                         SphereLight(position=(-2, 2.5, 1.5), radius=0.4, intensity=3.0)]
               + [PointLight(position=(0.3 * i - 3, 1, 0), intensity=0.1) for i in range(40)])
    r = Renderer(gl_ctx, "culled")

    def rgb(tex):
        return np.frombuffer(tex.read(), dtype=np.float32).reshape(tex.height, tex.width, -1)[..., :3].copy()

    r.draw_edit(p, (64, 48), changed=None)
    for i, field, value in ((0, "width", 2.0), (1, "radius", 0.7)):
        before = r.stats.relights
        setattr(p.lights[i], field, value)
        relit = rgb(r.draw_edit(p, (64, 48), changed=[i]))
        assert r.stats.relights > before
        full = rgb(Renderer(gl_ctx, "culled").draw_radiance(p, (64, 48)))
        assert np.abs(_codes(relit) - _codes(full)).max() <= 1


def test_a_spot_with_a_radius_is_its_sphere_shaped_by_the_cone():
    """Blender's spot radius: the sphere light of that radius and the spot's intensity, times the
    cone's factor toward each point from the centre; with radius 0 it is today's spot again."""
    spot = SpotLight(position=(0.2, 1.5, 0), direction=(0, -1, 0.2), radius=0.3, inner_cone_deg=30, outer_cone_deg=70,
                     cone_falloff="smooth", intensity=2.0)
    sphere = SphereLight(position=spot.position, radius=0.3, intensity=2.0)
    a = le.render_linear(_plane(spot, 32.0), (W, H), samples=1).astype(np.float64)
    b = le.render_linear(_plane(sphere, 32.0), (W, H), samples=1).astype(np.float64)
    assert (a <= b + 1e-6).all() and a.max() > 0.05 and (a < 0.5 * b).any()     # the cone cuts the sphere's light
    point = copy.deepcopy(spot)
    point.radius, point.attenuation = 0.0, Attenuation(1e-12, 0.0, 1.0)
    c = le.render_linear(_plane(point, 32.0), (W, H), samples=1).astype(np.float64)
    tiny = copy.deepcopy(spot)
    tiny.radius = 1e-4
    d = le.render_linear(_plane(tiny, 32.0), (W, H), samples=1).astype(np.float64)
    assert np.abs(_codes(c) - _codes(d)).max() <= 1                             # the limit: today's spot
    text = presets.dumps(Preset(lights=[spot]))
    assert json.loads(text)["version"] == 5 and presets.loads(text).lights == [spot]
    d = json.loads(text)
    d["lights"][0]["cast_shadows"] = True
    with pytest.raises(presets.PresetError, match=r"lights\[0\].cast_shadows: a spot with a radius casts no shadows"):
        presets.preset_from_dict(d)


SHAPES = [RectLight(name="r", position=(0.5, 3, 1), direction=(0.2, -1, -0.5), tangent=(0, 0, 1), width=3, height=0.5,
                    intensity=6.0, color=(1.0, 0.8, 0.5)),
          DiskLight(name="d", position=(2, 3, 0), direction=(0, -1, 0.3), radius=0.3, normalize=False, intensity=40.0),
          SphereLight(name="s", position=(-2, 2.5, 1.5), radius=0.4, intensity=3.0, group="key"),
          TubeLight(name="t", position=(0, 3, -2), direction=(1, 0.2, 0), length=2.0, radius=0.05, intensity=2.0)]


def test_gltf_writes_the_nearest_punctual_light_and_reads_ours_back(tmp_path):
    """glTF has no lights with a size: a sphere or tube is a point light, a rect or disk a spot
    of outer cone 180 degrees, each of its peak intensity; our light rides in extras and comes
    back exactly; the report says so, a line each."""
    from lighteditor.io.gltf.lights import export_report, import_lights

    lights = list(SHAPES)
    path = le.export_gltf(Preset(lights=lights), tmp_path / "shapes.gltf")
    doc = json.loads(path.read_text())
    defs = doc["extensions"]["KHR_lights_punctual"]["lights"]
    assert [d["type"] for d in defs] == ["spot", "spot", "point", "point"]
    assert defs[0]["intensity"] == pytest.approx(6.0 * np.pi)                         # cd = ours x pi
    assert defs[1]["intensity"] == pytest.approx(40.0 * np.pi * 0.09 * np.pi)         # Le x A, unnormalized
    assert defs[0]["spot"] == {"innerConeAngle": 0.0, "outerConeAngle": pytest.approx(np.pi / 2)}
    back, _ = import_lights(path)
    assert back == lights
    report = export_report(lights)
    assert all("glTF has no lights with a size" in line and "the shape is in extras" in line for line in report)
    defs[2]["intensity"] *= 2                                                          # edited elsewhere
    path.write_text(json.dumps(doc))
    back, msgs = import_lights(path)
    assert back[2].type == "point" and any("disagrees with the glTF intensity" in m for m in msgs)


def test_usd_both_ways_every_shape(tmp_path):
    """Ours written as UsdLux (RectLight, DiskLight, SphereLight, CylinderLight) and read back:
    exactly through customData, and from the UsdLux values alone (customData removed) the same
    lights to float32."""
    pytest.importorskip("pxr")
    from pxr import Usd

    from lighteditor.io.usd.layer import write_usd_lights
    from lighteditor.io.usd.lights import read_lights

    write_usd_lights(Preset(lights=SHAPES), tmp_path / "l.usda")
    stage = Usd.Stage.Open(str(tmp_path / "l.usda"))
    kinds = {p.GetName(): str(p.GetTypeName()) for p in stage.Traverse() if p.GetName() in "rdst"}
    assert kinds == {"r": "RectLight", "d": "DiskLight", "s": "SphereLight", "t": "CylinderLight"}
    found, _ = read_lights(stage, np.eye(4))
    assert [x for _, x in found] == SHAPES
    for prim in stage.Traverse():
        prim.ClearCustomDataByKey("lighteditor")
    found, notes = read_lights(stage, np.eye(4))
    for (_, got), want in zip(found, SHAPES):
        assert got.type == want.type and got.normalize == want.normalize
        assert got.intensity == pytest.approx(want.intensity, rel=1e-6)
        assert np.allclose(got.position, want.position, atol=1e-6)
        for f in ("width", "height", "radius", "length"):
            if hasattr(want, f):
                assert getattr(got, f) == pytest.approx(getattr(want, f), rel=1e-6)
        if want.type != "sphere":
            d = np.asarray(want.direction) / np.linalg.norm(want.direction)
            assert np.allclose(got.direction, d, atol=1e-6)
        if want.type == "rect":                                   # the width's axis kept
            assert np.allclose(frame(got)[0], frame(want)[0], atol=1e-6)


@pytest.mark.parametrize("s", [2.0, 64.0, 300.0])
def test_a_spheres_specular_above_both_horizons_is_exact(s):
    """A sphere's cap wholly above both horizons takes its Funk-Hecke moments (area.glsl
    cap_moments), not its 12-gon: the highlight alone (no diffuse) within 5e-5 of its peak
    from the reference's surface quadrature; the 12-gon was 4.6e-3 off at s = 300."""
    p = _plane(SphereLight(position=(0, 1, 0), radius=0.5, intensity=3.0), s, ks=(1, 1, 1))
    p.material.diffuse = (0.0, 0.0, 0.0)
    gpu, ref = _gpu_and_reference(p, every=3)
    assert ref.max() > 0.05
    assert np.abs(gpu - ref).max() <= 5e-5 * ref.max(), np.abs(gpu - ref).max() / ref.max()
