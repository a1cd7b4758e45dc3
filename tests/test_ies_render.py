"""IES profiles drawn (issue 32): the frame a profile lies in, the reference's own evaluation
against values worked out by hand, the GPU's unfolded table against the table as written,
renders of profiled point and spot lights (every symmetry, turned, tilted, pointing up, casting
shadows) held to the float64 reference within one code, each with a check that the profile
matters, culling that still skips, relighting a profiled light, and preset format v4."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.gpu.packing import drawn, pack
from lighteditor.gpu.profiles import unfolded
from lighteditor.gpu.renderer import Renderer
from lighteditor.io.ies.lm63 import parse_ies
from lighteditor.io.ies.lights import attach_profiles
from lighteditor.io.preset_files import load, save
from lighteditor.io.resources import data_dir
from lighteditor.reference.light_terms import ies_factor
from lighteditor.scene.lighting import profile_frame
from lighteditor.scene.lights import AmbientLight, Camera, PointLight, Preset, SpotLight
from lighteditor.scene.presets import PresetError, dumps, loads
from tests.test_ies import ies
from tests.test_model_colors import many_lights, relit_drag
from tests.test_shadows import compare

SIZE = (160, 96)
V = [0.0, 15.0, 30.0, 50.0, 70.0, 90.0, 120.0, 180.0]        # unevenly spaced


def _values(hs, f):
    return [[f(h, v) for v in V] for h in hs]


def _lobe(h, v):
    """A profile that changes with both angles and ends at 0 (no hard edge to mask)."""
    return round(1000.0 * max(0.0, math.cos(math.radians(v)) if v <= 90 else 0.0)
                 * (0.35 + 0.65 * abs(math.cos(math.radians(h) * 0.75))) + (30.0 if v < 120 else 0.0), 3)


PROFILES = {
    "round": ([0.0], lambda h, v: _lobe(0.0, v)),
    "quadrant": ([0.0, 30.0, 45.0, 90.0], _lobe),
    "bilateral": ([0.0, 45.0, 90.0, 135.0, 180.0], _lobe),
    "bilateral-90": ([90.0, 135.0, 180.0, 225.0, 270.0], _lobe),
    "full": ([0.0, 60.0, 120.0, 200.0, 290.0], _lobe),          # a last angle below 360: wraps
}


@pytest.fixture
def profile_files(tmp_path):
    out = {}
    for name, (hs, f) in PROFILES.items():
        p = tmp_path / f"{name}.ies"
        p.write_text(ies(V, hs, _values(hs, f)))
        out[name] = p
    return out


def test_frame_follows_the_issue():
    X, Z, D = profile_frame((0, -1, 0))
    assert np.allclose(X, (1, 0, 0)) and np.allclose(Z, (0, 0, -1)) and np.allclose(D, (0, -1, 0))
    X, Z, _ = profile_frame((0, -1, 0), 90.0)        # angle 0 turned to where 90 was
    assert np.allclose(X, (0, 0, -1)) and np.allclose(Z, (-1, 0, 0))
    X, Z, D = profile_frame((0, 2, 0))               # straight up: half a turn about world x
    assert np.allclose(X, (1, 0, 0)) and np.allclose(Z, (0, 0, 1)) and np.allclose(D, (0, 1, 0))
    X, Z, D = profile_frame((3, 0, 0))               # shortest rotation: about +z by 90 degrees
    assert np.allclose(X, (0, 1, 0)) and np.allclose(Z, (0, 0, -1))
    for d in [(0.3, -1, 0.2), (0, 0, 1), (0, 0, -1), (-1, 1e-9, 0), (0.1, 1, 0)]:
        X, Z, D = profile_frame(d, 33.0)
        assert abs(X @ D) < 1e-12 and abs(np.linalg.norm(X) - 1) < 1e-12 and np.allclose(np.cross(X, D), Z)


def test_reference_evaluates_the_table_as_worked_by_hand():
    # quadrant profile, vertical 0/10/30/90, horizontal 0/90: cd[h][v]
    prof = parse_ies(ies([0.0, 10.0, 30.0, 90.0], [0.0, 90.0], [[100, 200, 400, 0], [50, 100, 0, 0]]))
    light = PointLight(position=(0, 0, 0), ies="x.ies", profile=prof)

    def toward(theta, phi, d=(0, -1, 0), rot=0.0):
        X, Z, D = profile_frame(d, rot)
        t, p = math.radians(theta), math.radians(phi)
        return (math.cos(t) * D + math.sin(t) * (math.cos(p) * X + math.sin(p) * Z))[None]

    # theta 20 (halfway 10..30), phi 45 (halfway 0..90): mean of 300 and 50, over the peak 400
    assert ies_factor(light, toward(20, 45))[0] == pytest.approx(0.5 * (300 + 50) / 400)
    # phi 315 folds to 45 (quadrant), 135 to 45, 225 to 45
    for phi in (135, 225, 315):
        assert ies_factor(light, toward(20, phi))[0] == pytest.approx(175 / 400)
    # theta 5, phi 30: v: 150 / 75, h weight 1/3
    assert ies_factor(light, toward(5, 30))[0] == pytest.approx((150 * 2 / 3 + 75 / 3) / 400)
    # outside the vertical range: 0
    assert ies_factor(light, toward(95, 0))[0] == 0.0
    # in world terms, pointing down: phi 90 lies along -z, so a point below and toward -z
    out = np.array([[0.0, -math.cos(math.radians(20)), -math.sin(math.radians(20))]])
    assert ies_factor(light, out)[0] == pytest.approx((150 * 0 + 0.5 * (100 + 0)) / 400 + 0.0)
    # turned 90 degrees: angle 0 now along -z
    light.ies_rotation_deg = 90.0
    assert ies_factor(light, out)[0] == pytest.approx(300 / 400)
    # tilted toward +x: the nadir is +x, angle 0 along +y
    light.direction, light.ies_rotation_deg = (1.0, 0.0, 0.0), 0.0
    assert ies_factor(light, np.array([[1.0, 0.0, 0.0]]))[0] == pytest.approx(100 / 400)
    out = np.array([[math.cos(math.radians(20)), math.sin(math.radians(20)), 0.0]])
    assert ies_factor(light, out)[0] == pytest.approx(300 / 400)


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_unfolded_table_is_the_table_as_written(profile_files, name):
    prof = parse_ies(profile_files[name].read_text())
    hs, values = unfolded(prof)
    assert hs[0] == 0.0 and (hs[-1] == 360.0 or len(hs) == 1) and np.all(np.diff(hs) > 0)
    theta = np.linspace(0, 180, 91)
    for phi in np.linspace(0, 360, 97):
        if len(hs) > 1:
            j = min(np.searchsorted(hs, phi, side="right") - 1, len(hs) - 2)
            b = (phi - hs[j]) / (hs[j + 1] - hs[j])
            row = values[j] * (1 - b) + values[j + 1] * b
        else:
            row = values[0]
        assert np.allclose(np.interp(theta, prof.vertical, row), prof.shape(theta, phi), atol=1e-12)


def _scene(light, scene="plane", eye=(0.0, 7.0, 7.0)):
    return Preset(scene=scene, camera=Camera(position=eye, target=(0.0, 0.0, 0.0)),
                  lights=[AmbientLight(color=(0.01, 0.01, 0.01)), light], background=(0.0, 0.0, 0.0))


CASES = [  # (profile, light type, rotation, direction)
    ("round", "point", 0.0, (0.0, -1.0, 0.0)),
    ("round", "spot", 0.0, (0.3, -1.0, 0.1)),
    ("quadrant", "point", 0.0, (0.0, -1.0, 0.0)),
    ("quadrant", "spot", 30.0, (0.0, -1.0, 0.0)),
    ("bilateral", "point", 65.0, (0.4, -1.0, -0.3)),
    ("bilateral", "spot", 0.0, (0.0, -1.0, 0.4)),
    ("bilateral-90", "point", 0.0, (-0.5, -1.0, 0.0)),
    ("bilateral-90", "spot", 120.0, (0.0, -1.0, 0.0)),
    ("full", "point", 0.0, (0.0, -1.0, 0.0)),
    ("full", "point", -45.0, (1.0, -0.6, 0.0)),
    ("full", "spot", 200.0, (-0.2, -1.0, -0.2)),
]


def _light(kind, path, rot, direction, **kw):
    if kind == "point":
        return PointLight(position=(0.3, 2.0, -0.4), intensity=3.0, ies=str(path), ies_rotation_deg=rot,
                          direction=direction, **kw)
    return SpotLight(position=(0.3, 2.0, -0.4), intensity=3.0, ies=str(path), ies_rotation_deg=rot,
                     direction=direction, inner_cone_deg=110.0, outer_cone_deg=150.0, **kw)


@pytest.mark.parametrize("name,kind,rot,direction", CASES, ids=[f"{c[0]}-{c[1]}-{c[2]:g}-{i}" for i, c in enumerate(CASES)])
def test_profiled_light_matches_the_reference_and_the_profile_matters(renderer, profile_files, name, kind, rot,
                                                                      direction):
    p = _scene(_light(kind, profile_files[name], rot, direction))
    attach_profiles(p)
    _, img, _ = compare(renderer, p, SIZE)
    plain = p.copy()
    plain.lights[1].ies, plain.lights[1].profile = None, None
    without = renderer.render_image(plain, SIZE)
    assert np.abs(img.astype(int) - without.astype(int)).max() > 40       # the profile shapes the light
    if name != "round":                                     # and its horizontal angles are read
        turned = p.copy()
        turned.lights[1].ies_rotation_deg = rot + 90.0
        assert np.abs(renderer.render_image(turned, SIZE).astype(int) - img.astype(int)).max() > 10


def test_pointing_up_and_casting_shadows_on_the_showcase(renderer, profile_files):
    up = PointLight(position=(0.0, 0.3, 1.5), intensity=4.0, ies=str(profile_files["full"]), direction=(0, 1, 0))
    p = _scene(up, scene="showcase", eye=(0.0, 6.0, 12.0))
    p.lights.append(_light("point", profile_files["bilateral"], 25.0, (0.2, -1.0, 0.1), cast_shadows=True))
    p.lights.append(_light("spot", profile_files["quadrant"], 10.0, (0.0, -1.0, 0.3), cast_shadows=True))
    p.lights[-1].position = (-2.0, 4.0, 1.0)
    attach_profiles(p)
    compare(renderer, p, SIZE)


def test_profiled_point_light_is_drawn_as_a_spot_covering_its_vertical_range(profile_files):
    prof = parse_ies(ies([0.0, 45.0, 90.0], [0.0], [[10, 5, 1]]))
    light = PointLight(ies="d.ies", profile=prof, direction=(0, -1, 0))
    spot = drawn(light)
    assert isinstance(spot, SpotLight) and spot.outer_cone_deg == 180.0 and spot.inner_cone_deg == 180.0
    assert drawn(PointLight(ies="d.ies", profile=parse_ies(profile_files["round"].read_text()))).outer_cone_deg == 360.0
    packed = pack([light, PointLight()])
    assert len(packed.point) == 1 and len(packed.spot) == 1
    own = packed.ies[int(packed.spot["direction"][0, 3]) - 1]         # the light's texel: its angle 0, its run
    assert np.allclose(own[:3], profile_frame((0, -1, 0))[0]) and packed.ies[int(own[3])][0] == 3.0
    assert packed.ies_mode == 1
    assert drawn(PointLight()) is not None and len(pack([PointLight()]).spot) == 0


def test_culling_still_skips_with_profiles(gl_ctx):
    p = load(data_dir("presets") / "hundred_short.json")
    prof = data_dir("presets") / "ies" / "batwing.ies"
    for k, x in enumerate(p.lights):
        if x.type in ("point", "spot"):
            x.ies, x.ies_rotation_deg = str(prof), 7.0 * k
    attach_profiles(p)
    r = Renderer(gl_ctx)
    img = r.render_image(p, (320, 180))
    expected = ref.render_plane(p, 320, 180)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=2)
    assert diff[expected.reliable].max() <= 1
    counts = r.lists.counts()
    assert counts[counts > 0].mean() < 0.6 * len(p.lights)


def test_relighting_a_profiled_light_equals_a_full_frame(gl_ctx, profile_files):
    p = _scene(_light("point", profile_files["quadrant"], 15.0, (0.2, -1.0, 0.0)), scene="showcase",
               eye=(0.0, 6.0, 12.0))
    p.lights += many_lights(24)[1:]
    p.lights.append(_light("spot", profile_files["full"], 0.0, (0.0, -1.0, 0.0)))
    attach_profiles(p)
    for k in (1, len(p.lights) - 1):
        r, relit = relit_drag(gl_ctx, p, k, 4)
        assert r.stats.relights >= 4
        full = Renderer(gl_ctx).render_image(p, SIZE)
        assert np.abs(relit.astype(int) - full.astype(int)).max() <= 1
        expected = ref.render_scene(p, *SIZE)
        diff = np.abs(relit.astype(int) - expected.image8.astype(int)).max(axis=-1)
        assert diff[expected.reliable].max() <= 1


# ---- preset format v4 ---------------------------------------------------------------------------

def test_preset_v4_round_trip_and_older_versions_kept(tmp_path, profile_files):
    p = _scene(_light("point", profile_files["quadrant"], 15.0, (0.2, -1.0, 0.0)))
    p.lights.append(_light("spot", profile_files["full"], 0.0, (0.0, -1.0, 0.0)))
    text = dumps(p)
    assert '"version": 4' in text and '"ies_rotation_deg": 15.0' in text
    back = loads(text)
    assert back == p and back.lights[1].direction == (0.2, -1.0, 0.0)
    p.lights[1].ies = p.lights[2].ies = None
    assert '"version": 1' in dumps(p) and '"direction"' not in dumps(p).split('"point"')[1].split("}")[0]


def test_preset_v4_paths_are_relative_to_the_file_and_follow_a_save_elsewhere(tmp_path, profile_files):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "q.ies").write_bytes(profile_files["quadrant"].read_bytes())
    p = _scene(_light("spot", "q.ies", 0.0, (0.0, -1.0, 0.0)))
    (tmp_path / "a" / "s.json").write_text(dumps(p))
    got = load(tmp_path / "a" / "s.json")
    assert got.lights[1].profile is not None and got.lights[1].profile.symmetry == "quadrant"
    (tmp_path / "b").mkdir()
    save(got, tmp_path / "b" / "t.json")
    assert got.lights[1].ies == "../a/q.ies"
    assert load(tmp_path / "b" / "t.json").lights[1].profile.symmetry == "quadrant"


@pytest.mark.parametrize("light,version,message", [
    ({"type": "directional", "direction": [0, -1, 0], "ies": "x.ies"}, 4, "lights[0].ies: directional lights take no IES"),
    ({"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "inner_cone_deg": 10, "outer_cone_deg": 20,
      "ies": "x.ies"}, 3, 'lights[0].ies: needs "version": 4'),
    ({"type": "point", "position": [0, 1, 0], "ies_rotation_deg": 5}, 4, 'lights[0].ies_rotation_deg: turns a profile'),
    ({"type": "point", "position": [0, 1, 0], "direction": [0, -1, 0]}, 4, "lights[0].direction: a point light has a"),
    ({"type": "point", "position": [0, 1, 0], "ies": " "}, 4, "lights[0].ies: must name an IES file"),
    ({"type": "point", "position": [0, 1, 0], "ies": "x.ies", "direction": [0, 0, 0]}, 4,
     "lights[0].direction: must not be a zero-length"),
    ({"type": "point", "position": [0, 1, 0], "ies": "x.ies", "ies_rotation_deg": 400}, 4,
     "lights[0].ies_rotation_deg: must be <= 360"),
])
def test_preset_v4_errors_name_the_field(light, version, message):
    doc = json.dumps({"format": "lighteditor-preset", "version": version, "lights": [{"color": [1, 1, 1], **light}]})
    with pytest.raises(PresetError) as e:
        loads(doc, "s.json")
    assert str(e.value).startswith("s.json: ") and message in str(e.value), str(e.value)


def test_a_missing_or_bad_ies_file_names_the_preset_the_light_and_the_file(tmp_path):
    p = _scene(_light("spot", "gone.ies", 0.0, (0.0, -1.0, 0.0)))
    (tmp_path / "s.json").write_text(dumps(p))
    with pytest.raises(PresetError) as e:
        load(tmp_path / "s.json")
    assert str(e.value).startswith(f"{tmp_path / 's.json'}: lights[1].ies: ") and "gone.ies: no such file" in str(e.value)
    (tmp_path / "gone.ies").write_text(ies([0.0, 90.0], [0.0], [[1, -2]]))
    with pytest.raises(PresetError) as e:
        load(tmp_path / "s.json")
    assert "lights[1].ies: " in str(e.value) and "candela must be >= 0" in str(e.value)


# ---- glTF ----------------------------------------------------------------------------------------

def test_gltf_export_writes_a_spot_covering_the_profile_and_import_reads_it_back(tmp_path):
    from lighteditor.io.gltf.lights import export_lights, export_report, import_lights

    shipped = data_dir("presets") / "ies"
    p = _scene(PointLight(position=(1.0, 3.0, 0.0), intensity=2.0, ies=str(shipped / "batwing.ies"),
                          ies_rotation_deg=30.0, direction=(0.2, -1.0, 0.0), name="bat"))
    p.lights.append(SpotLight(position=(0.0, 4.0, 1.0), direction=(0.0, -1.0, 0.2), name="wash",
                              ies=str(shipped / "wall_washer.ies")))
    attach_profiles(p)
    (tmp_path / "out").mkdir()
    out = export_lights(p.lights, tmp_path / "out" / "lights.gltf")
    doc = json.loads(out.read_text())                       # read independently of our reader
    defs = doc["extensions"]["KHR_lights_punctual"]["lights"]
    bat = next(d for d in defs if d["name"] == "bat")
    assert bat["type"] == "spot" and bat["spot"]["outerConeAngle"] == pytest.approx(math.pi / 2)
    assert (out.parent / bat["extras"]["lighteditor"]["ies"]).resolve() == (shipped / "batwing.ies").resolve()
    report = export_report(p.lights)
    assert any("bat: IES profile batwing.ies: glTF has no IES profiles: written as a spot" in x for x in report)
    back, msgs = import_lights(out)
    assert not [m for m in msgs if "disagrees" in m], msgs
    got = {x.name: x for x in back}
    assert got["bat"].type == "point" and got["bat"].profile is not None and got["bat"].ies_rotation_deg == 30.0
    assert got["bat"].profile.symmetry == "quadrant" and np.allclose(got["bat"].direction, (0.2, -1.0, 0.0))
    assert got["wash"].profile.symmetry == "bilateral"
    # the same image as before the round trip
    q = _scene(AmbientLight())
    q.lights = back
    assert np.array_equal(ref.render_plane(q, 64, 40).image8, ref.render_plane(p, 64, 40).image8)
    # a profile that is gone: said, the light kept unshaped
    (tmp_path / "b.ies").write_bytes((shipped / "downlight.ies").read_bytes())
    p.lights[2].ies, p.lights[2].profile = str(tmp_path / "b.ies"), None
    attach_profiles(p)
    out = export_lights(p.lights, tmp_path / "out" / "two.glb")
    (tmp_path / "b.ies").unlink()
    back, msgs = import_lights(out)
    assert any("its IES profile cannot be read" in m and "b.ies" in m for m in msgs)
    assert next(x for x in back if x.name == "bat").profile is not None


# ---- USD -----------------------------------------------------------------------------------------

def test_usd_shaping_ies_file_both_ways(tmp_path):
    pytest.importorskip("pxr")
    from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux

    from lighteditor.io.usd.layer import write_usd_lights
    from lighteditor.io.usd.scene import open_usd_scene

    shipped = data_dir("presets") / "ies"
    (tmp_path / "ies").mkdir()
    (tmp_path / "ies" / "wash.ies").write_bytes((shipped / "wall_washer.ies").read_bytes())
    # a stage written by hand (Z up): a sphere light shaped by a profile, turned 90 degrees about its axis
    scene = tmp_path / "scene.usda"
    stage = Usd.Stage.CreateNew(str(scene))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    floor = UsdGeom.Mesh.Define(stage, "/World/floor")
    floor.CreatePointsAttr([(-5, -5, 0), (5, -5, 0), (5, 5, 0), (-5, 5, 0)])
    floor.CreateFaceVertexCountsAttr([4])
    floor.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
    s = UsdLux.SphereLight.Define(stage, "/World/wash")
    s.CreateIntensityAttr(50.0)
    s.CreateNormalizeAttr(True)
    s.CreateTreatAsPointAttr(True)
    UsdLux.ShapingAPI.Apply(s.GetPrim()).CreateShapingIesFileAttr(Sdf.AssetPath("ies/wash.ies"))
    xf = UsdGeom.Xformable(s)
    xf.AddTranslateOp().Set(Gf.Vec3d(1, 2, 3))
    xf.AddRotateZOp().Set(90.0)            # local +X (horizontal angle 0) along stage +Y; -Z down
    stage.GetRootLayer().Save()
    preset, notes = open_usd_scene(scene)
    (wash,) = [x for x in preset.lights if x.name == "wash"]
    assert wash.type == "point" and wash.profile is not None and wash.profile.symmetry == "bilateral"
    assert Path(wash.ies) == (tmp_path / "ies" / "wash.ies").resolve()
    assert np.allclose(wash.direction, (0, -1, 0), atol=1e-9)
    # stage +Y is ours -Z: horizontal angle 0 along -Z is a turn of 90 degrees (0 along +x, 90 along -z)
    assert wash.ies_rotation_deg == pytest.approx(90.0)
    assert any("IES profile ies/wash.ies" in n for n in notes)
    # written back: a new light with a profile, and the read one turned
    wash.ies_rotation_deg = 0.0
    preset.lights.append(SpotLight(name="bat", position=(0, 3, 0), direction=(0, -1, 0.5),
                                   ies=str(shipped / "batwing.ies"), ies_rotation_deg=30.0))
    attach_profiles(preset)
    out = tmp_path / "out" / "lights.usda"
    out.parent.mkdir()
    write_usd_lights(preset, out, into=scene)
    composed = Usd.Stage.Open(str(out))
    bat = composed.GetPrimAtPath("/Lights/bat")
    asset = bat.GetAttribute("inputs:shaping:ies:file").Get()
    assert (out.parent / asset.path).resolve() == (shipped / "batwing.ies").resolve()
    m = np.array(UsdGeom.Xformable(composed.GetPrimAtPath("/World/wash")).ComputeLocalToWorldTransform(
        Usd.TimeCode.Default())).T
    assert np.allclose(m[:3, 0] / np.linalg.norm(m[:3, 0]), (1, 0, 0), atol=1e-6)   # +X: ours +x (Z up: +x)
    back, _ = open_usd_scene(out)
    got = {x.name: x for x in back.lights}
    assert got["bat"].profile is not None and got["bat"].ies_rotation_deg == pytest.approx(30.0)
    assert got["wash"].ies_rotation_deg == pytest.approx(0.0, abs=1e-6)
    d = np.asarray(got["bat"].direction)
    assert np.allclose(d / np.linalg.norm(d), np.array((0, -1, 0.5)) / np.linalg.norm((0, -1, 0.5)), atol=1e-6)
    # the stage's own reading, without our customData: the same profile, turn and direction
    bat.SetCustomData({})
    composed.GetRootLayer().Save()
    again = {x.name: x for x in open_usd_scene(out)[0].lights}["bat"]
    assert again.ies_rotation_deg == pytest.approx(30.0) and again.profile is not None
    assert np.allclose(again.direction, np.array((0, -1, 0.5)) / np.linalg.norm((0, -1, 0.5)), atol=1e-6)


def test_specular_tool_places_a_profiled_light_so_its_highlight_lands_on_the_pixel(renderer):
    import lighteditor as le
    from tests.test_placement import plane, point

    prof = data_dir("presets") / "ies" / "wall_washer.ies"       # 0.14 of its peak at the nadir
    p = plane(point((2.0, 3.0, -1.0), ies=str(prof), ies_rotation_deg=40.0))
    attach_profiles(p)
    for at in ((40.5, 50.5), (120.5, 70.5)):
        q = le.place_light(p, 0, "specular", at, SIZE)
        assert q.lights[0].direction != p.lights[0].direction       # aimed at the point, as a spot's axis
        img = renderer.render_float(q, SIZE, samples=1)[..., 0]
        y, x = divmod(int(np.argmax(img)), SIZE[0])
        assert abs(x + 0.5 - at[0]) <= 1 and abs(y + 0.5 - at[1]) <= 1, (at, (x, y))
        assert img.max() > 0.05


def test_profile_bounds_hold_over_every_direction_into_a_piece(profile_files):
    from lighteditor.gpu.culling import Pieces
    from lighteditor.gpu.profile_bounds import profile_bounds

    rng = np.random.default_rng(3)
    lo = rng.uniform(-4, 4, (60, 3))
    pieces = Pieces(lo, lo + rng.uniform(0.05, 1.5, (60, 3)), np.zeros((60, 3)))
    for name in sorted(PROFILES):
        prof = parse_ies(profile_files[name].read_text())
        light = PointLight(position=(0.2, 0.5, -0.3), ies="x", profile=prof, direction=tuple(rng.normal(size=3)),
                           ies_rotation_deg=float(rng.uniform(-180, 180)))
        up, low = profile_bounds([light], pieces)
        assert (up >= low).all() and (up[0] < 1).any()                 # it does bound below 1 somewhere
        for k in range(len(pieces)):
            pts = pieces.lo[k] + rng.uniform(0, 1, (400, 3)) * (pieces.hi[k] - pieces.lo[k])
            out = pts - np.asarray(light.position)
            out /= np.linalg.norm(out, axis=1)[:, None]
            f = ies_factor(light, out)
            assert f.max() <= up[0, k] + 1e-12 and f.min() >= low[0, k] - 1e-12, (name, k)


# ---- the editor ----------------------------------------------------------------------------------

def test_the_editor_picks_turns_plots_and_clears_a_profile(ed, tmp_path):
    from lighteditor.editor import ies_panel
    from lighteditor.editor.gizmos import build_lines
    from tests.test_editor import click, drag, frames

    def at(key):
        x0, y0, x1, y1 = ies_panel.RECTS[key]
        return (x0 + x1) / 2, (y0 + y1) / 2

    spot = next(i for i, x in enumerate(ed.state.preset.lights) if x.type == "spot")
    ed.state.selected = spot
    frames(ed, 3)
    cone_lines = len(build_lines(ed.state.preset, spot, {}))
    click(ed, at=at("ies_choose"))
    assert ed.browser.mode == "open" and ed.browser.suffixes == (".ies",)
    (tmp_path / "bad.ies").write_text("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 3 1 0 0 0\n1 1 1\n0 90\n0\n5 4\n")
    ed.browser.folder, ed.browser.name = tmp_path, "bad.ies"
    frames(ed, 2)
    click(ed, "browser.ok")
    assert "bad.ies" in ed.state.last_error and "type" in ed.state.last_error, ed.state.last_error
    assert ed.state.preset.lights[spot].ies is None                     # nothing changed
    frames(ed, 2)
    click(ed, at=at("ies_choose"))
    ed.browser.folder, ed.browser.name = data_dir("presets") / "ies", "batwing.ies"
    frames(ed, 2)
    click(ed, "browser.ok")
    light = ed.state.preset.lights[spot]
    assert light.profile is not None and Path(light.ies).name == "batwing.ies" and ed.state.last_error == ""
    assert ed.state.history.undo_label == "IES profile"
    assert len(build_lines(ed.state.preset, spot, {})) != cone_lines   # the gizmo: the profile's shape
    frames(ed, 3)
    drag(ed, f"light{spot}.ies_rotation", 40)
    turned = ed.state.preset.lights[spot].ies_rotation_deg
    assert turned != 0.0
    ed.state.undo()                                                     # the drag: one step
    assert ed.state.preset.lights[spot].ies_rotation_deg == 0.0 and ed.state.preset.lights[spot].profile is not None
    ies_panel.OPEN_PLOT[0] = True
    try:
        before = ed.state.history.state_id
        frames(ed, 3)
        assert "ies_plot" in ies_panel.RECTS and ed.state.history.state_id == before
    finally:
        ies_panel.OPEN_PLOT[0] = False
    frames(ed, 2)
    click(ed, at=at("ies_clear"))
    assert ed.state.preset.lights[spot].ies is None and ed.state.preset.lights[spot].profile is None
    ed.state.undo()
    assert ed.state.preset.lights[spot].profile is not None


def test_recovery_copy_and_render_passes_keep_the_profile(tmp_path, gl_ctx, profile_files):
    from lighteditor.editor.recovery import recovery_text
    from lighteditor.gpu.light_groups import render_passes

    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "q.ies").write_bytes(profile_files["quadrant"].read_bytes())
    p = _scene(_light("point", "q.ies", 20.0, (0.2, -1.0, 0.0), group="key"))
    p.lights.append(_light("spot", profile_files["full"], 0.0, (0.0, -1.0, 0.0), group="rim"))
    p.base_dir = tmp_path / "a"
    (tmp_path / "rec").mkdir()
    (tmp_path / "rec" / "copy.json").write_text(recovery_text(p, tmp_path / "a" / "s.json"))
    back = load(tmp_path / "rec" / "copy.json")                  # the copy lives in another folder
    assert back.lights[1].profile is not None and back.lights[1].profile.symmetry == "quadrant"
    attach_profiles(p)
    passes = render_passes(Renderer(gl_ctx), p, SIZE)
    parts = sum(v for k, v in passes.items() if k not in ("beauty", "background"))
    assert np.allclose(parts, passes["beauty"], atol=1e-5)
    assert passes["key"].max() > 0 and passes["rim"].max() > 0
