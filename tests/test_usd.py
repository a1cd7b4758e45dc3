"""USD stages (issue 31), built here with Pixar's own bindings and checked against numbers
worked out by hand: meshes (fans, winding, normals by interpolation, transforms, the Z-up
turn, visibility, purpose, instancing, colours, a textured UsdPreviewSurface), the camera,
UsdLux lights in and out (the unit mapping of docs/interop.md), the layer written over a
stage (overs, added, active = false; the stage's bytes untouched), and an image of a stage
against the same geometry written as an OBJ by hand. Blender's stages: test_blender_usd.py."""

from __future__ import annotations

import hashlib
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pxr = pytest.importorskip("pxr", reason="usd-core is a test extra (pip install '.[test]')")
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade

from lighteditor.io.models import load_mesh
from lighteditor.io.usd.stage import UsdError
from lighteditor.io.usd.layer import write_usd_lights
from lighteditor.io.usd.scene import open_usd_scene
from lighteditor.scene.lights import AmbientLight, Attenuation, PointLight, SpotLight

ROOT = Path(__file__).resolve().parent.parent
K = 683.0


def z_to_y(p) -> np.ndarray:
    """A Z-up stage's point in ours (turned -90 degrees about x), by hand."""
    p = np.asarray(p, dtype=np.float64)
    return np.stack([p[..., 0], p[..., 2], -p[..., 1]], axis=-1)


def mesh(stage, path, points, counts, indices, **attrs):
    m = UsdGeom.Mesh.Define(stage, path)
    m.CreatePointsAttr([Gf.Vec3f(*p) for p in points])
    m.CreateFaceVertexCountsAttr(counts)
    m.CreateFaceVertexIndicesAttr(indices)
    m.CreateSubdivisionSchemeAttr("none")
    for k, v in attrs.items():
        getattr(m, f"Create{k}Attr")(v)
    return m


@pytest.fixture
def stage_file(tmp_path):
    """A Z-up stage in centimetres: a square and a pentagon (fans), a left-handed triangle,
    a moved and turned quad with faceVarying normals and a uniform colour, an invisible, a
    guide and an inactive mesh, and a referenced triangle instanced twice."""
    path = tmp_path / "stage.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 0.01)
    UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(stage.GetPrimAtPath("/World"))
    mesh(stage, "/World/square", [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [4], [0, 1, 2, 3])
    pent = [(math.cos(a), math.sin(a), 0.0) for a in np.linspace(0, 2 * math.pi, 6)[:5]]
    mesh(stage, "/World/pent", [(x + 3, y, z) for x, y, z in pent], [5], [0, 1, 2, 3, 4])
    mesh(stage, "/World/left", [(0, 0, 2), (1, 0, 2), (0, 1, 2)], [3], [0, 1, 2], Orientation="leftHanded")
    q = mesh(stage, "/World/moved", [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)], [4], [0, 1, 2, 3])
    q.CreateNormalsAttr([Gf.Vec3f(0, -1, 0)] * 4)
    q.SetNormalsInterpolation("faceVarying")
    UsdGeom.PrimvarsAPI(q).CreatePrimvar("displayColor", Sdf.ValueTypeNames.Color3fArray,
                                         UsdGeom.Tokens.uniform).Set([Gf.Vec3f(0.2, 0.4, 0.6)])
    xf = UsdGeom.Xformable(q)
    xf.AddTranslateOp().Set(Gf.Vec3d(10, 0, 0))
    xf.AddRotateZOp().Set(90.0)
    hidden = mesh(stage, "/World/hidden", [(0, 0, 5), (1, 0, 5), (0, 1, 5)], [3], [0, 1, 2])
    hidden.CreateVisibilityAttr("invisible")
    guide = mesh(stage, "/World/guide", [(0, 0, 6), (1, 0, 6), (0, 1, 6)], [3], [0, 1, 2])
    guide.CreatePurposeAttr("guide")
    off = mesh(stage, "/World/off", [(0, 0, 7), (1, 0, 7), (0, 1, 7)], [3], [0, 1, 2])
    off.GetPrim().SetActive(False)
    proto = stage.DefinePrim("/Proto", "Xform")
    stage.GetRootLayer()    # (the prototype below /Proto, not drawn itself: an "over")
    mesh(stage, "/Proto/tri", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [3], [0, 1, 2])
    proto.SetSpecifier(Sdf.SpecifierClass)
    for k, x in enumerate((20.0, 30.0)):
        inst = stage.DefinePrim(f"/World/inst{k}", "Xform")
        inst.GetReferences().AddInternalReference("/Proto")
        inst.SetInstanceable(True)
        UsdGeom.Xformable(inst).AddTranslateOp().Set(Gf.Vec3d(x, 0, 0))
    stage.GetRootLayer().Save()
    return path


def test_meshes_as_the_stage_composes_them(stage_file):
    m = load_mesh(stage_file)
    tris = m.world_positions()[m.indices.reshape(-1, 3)]
    # square 2 + pentagon 3 + left 1 + moved 2 + two instances 1 each; hidden, guide, inactive not
    assert len(tris) == 2 + 3 + 1 + 2 + 2
    assert any("Z up (turned to Y up)" in n and "1 unit = cm" in n for n in m.notes), m.notes
    centres = tris.mean(axis=1)
    assert not np.any(np.isclose(centres[:, 1], z_to_y([0, 0, 5])[1]) | np.isclose(centres[:, 1], 6.0)
                      | np.isclose(centres[:, 1], 7.0))
    # every triangle's winding faces its normal (the left-handed one reversed)
    nrm = m.normals[m.indices.reshape(-1, 3)].astype(np.float64).mean(axis=1)
    face = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    assert (np.einsum("ij,ij->i", face, nrm) > 0).all()
    # the square: Z-up (0..1, 0..1, 0) is Y-up (0..1, 0, -1..0), facing +y (the stage's +z)
    sq = tris[np.all(np.abs(centres - z_to_y([0.5, 0.5, 0])) < 0.5, axis=1)]
    assert len(sq) == 2 and np.allclose(sq[..., 1], 0.0)
    assert {tuple(p) for p in sq.reshape(-1, 3).round(6)} == {tuple(p) for p in z_to_y(
        [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]).round(6)}
    # the moved quad: rotated 90 about z then moved 10 along x; its authored normal (0, -1, 0) turns
    # to (1, 0, 0) in the stage, (1, 0, 0) in ours; its uniform colour is its own
    moved = np.all(np.isclose(tris[..., 0], 10.0), axis=1)
    assert moved.sum() == 2
    corners = m.indices.reshape(-1, 3)[moved].reshape(-1)
    assert np.allclose(m.normals[corners], [1, 0, 0], atol=1e-6)
    assert np.allclose(m.colors[corners], [0.2, 0.4, 0.6], atol=1e-6)
    # the instances, at x = 20 and 30
    for x in (20.0, 30.0):
        assert np.any(np.abs(centres - z_to_y([x + 1 / 3, 1 / 3, 0])).max(axis=1) < 1e-6)


def test_camera_and_lights_by_the_documented_mapping(tmp_path):
    path = tmp_path / "lit.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    mesh(stage, "/floor", [(-5, 0, -5), (5, 0, -5), (5, 0, 5), (-5, 0, 5)], [4], [0, 3, 2, 1])
    cam = UsdGeom.Camera.Define(stage, "/cam")
    cam.CreateFocalLengthAttr(50.0)
    cam.CreateVerticalApertureAttr(24.0)
    cam.CreateClippingRangeAttr(Gf.Vec2f(0.5, 500.0))
    UsdGeom.Xformable(cam).AddTranslateOp().Set(Gf.Vec3d(0, 2, 10))
    p = UsdLux.SphereLight.Define(stage, "/bulb")
    p.CreateIntensityAttr(100.0)
    p.CreateExposureAttr(1.0)
    p.CreateNormalizeAttr(True)
    p.CreateColorAttr(Gf.Vec3f(1, 0.5, 0.25))
    p.CreateRadiusAttr(0.0)
    UsdGeom.Xformable(p).AddTranslateOp().Set(Gf.Vec3d(1, 3, 2))
    s = UsdLux.SphereLight.Define(stage, "/spot")
    s.CreateIntensityAttr(10.0)
    s.CreateRadiusAttr(0.2)                              # unnormalized: x 4 pi r^2
    sh = UsdLux.ShapingAPI.Apply(s.GetPrim())
    sh.CreateShapingConeAngleAttr(30.0)
    sh.CreateShapingConeSoftnessAttr(0.5)
    xf = UsdGeom.Xformable(s)
    xf.AddTranslateOp().Set(Gf.Vec3d(0, 5, 0))
    xf.AddRotateXOp().Set(-90.0)                         # -Z turned to -Y: straight down
    d = UsdLux.DistantLight.Define(stage, "/sun")
    d.CreateIntensityAttr(2.0)
    d.CreateNormalizeAttr(True)
    d.CreateEnableColorTemperatureAttr(True)
    d.CreateColorTemperatureAttr(3000.0)
    UsdGeom.Imageable(d).CreateVisibilityAttr("invisible")
    UsdLux.DomeLight.Define(stage, "/sky").CreateIntensityAttr(0.01)
    tex = UsdLux.DomeLight.Define(stage, "/hdri")
    tex.CreateTextureFileAttr(Sdf.AssetPath("sky.hdr"))
    UsdLux.RectLight.Define(stage, "/panel")               # the schema's 1 x 1, intensity 1, not normalized
    disk = UsdLux.DiskLight.Define(stage, "/disk")
    disk.CreateRadiusAttr(0.25)
    disk.CreateIntensityAttr(4.0)
    disk.CreateNormalizeAttr(True)
    xf = UsdGeom.Xformable(disk)
    xf.AddTranslateOp().Set(Gf.Vec3d(0, 3, 0))
    xf.AddScaleOp().Set(Gf.Vec3f(2, 2, 2))                  # world size: radius 0.5
    UsdLux.PortalLight.Define(stage, "/portal")
    stage.GetRootLayer().Save()
    preset, msgs = open_usd_scene(path)
    c = preset.camera
    assert c.position == pytest.approx((0, 2, 10)) and c.near == pytest.approx(0.5) and c.far == pytest.approx(500)
    assert c.fov_y_deg == pytest.approx(math.degrees(2 * math.atan(12.0 / 50.0)))
    by = {x.name: x for x in preset.lights}
    assert set(by) == {"bulb", "spot", "sun", "sky", "panel", "disk"}
    panel, disk = by["panel"], by["disk"]
    assert (panel.type, panel.width, panel.height, panel.normalize) == ("rect", 1.0, 1.0, False)
    assert panel.intensity == pytest.approx(K / math.pi) and panel.direction == pytest.approx((0, 0, -1))
    assert (disk.type, disk.normalize) == ("disk", True) and disk.radius == pytest.approx(0.5)
    assert disk.intensity == pytest.approx(K * 4.0 / math.pi) and disk.position == pytest.approx((0, 3, 0))
    bulb = by["bulb"]
    assert isinstance(bulb, PointLight) and bulb.intensity == pytest.approx(K * 200.0 / (4 * math.pi))
    assert bulb.color == pytest.approx((1, 0.5, 0.25)) and bulb.position == pytest.approx((1, 3, 2))
    assert (bulb.attenuation.constant, bulb.attenuation.linear, bulb.attenuation.quadratic) == (1e-4, 0, 1)
    spot = by["spot"]
    assert isinstance(spot, SpotLight)
    assert spot.intensity == pytest.approx(K * 10.0 * 4 * math.pi * 0.2 ** 2 / (4 * math.pi), rel=1e-6)
    # softness 0.5 as Blender's blend: Cycles' smoothstep reaches 1 at cos = cos 30 + (1 - cos 30) 0.5
    full = 2 * math.degrees(math.acos(math.cos(math.radians(30)) + (1 - math.cos(math.radians(30))) * 0.5))
    assert spot.outer_cone_deg == pytest.approx(60.0) and spot.inner_cone_deg == pytest.approx(full)
    assert spot.cone_falloff == "smooth" and 42.0 < full < 42.3
    assert spot.direction == pytest.approx((0, -1, 0), abs=1e-9)
    sun = by["sun"]
    assert not sun.enabled and sun.intensity == pytest.approx(4 * K * 2.0 / math.pi)
    white = np.asarray(UsdLux.BlackbodyTemperatureAsRgb(6500.0))          # the schema's white point
    assert sun.color == pytest.approx(tuple(np.asarray(UsdLux.BlackbodyTemperatureAsRgb(3000.0)) / white), rel=1e-6)
    assert isinstance(by["sky"], AmbientLight) and by["sky"].intensity == pytest.approx(K * 0.01)
    text = "\n".join(msgs)
    assert "not drawn: /hdri: a textured DomeLight" in text and "not drawn: /portal: a PortalLight" in text


def test_a_layer_over_the_stage_holds_only_the_lighting(tmp_path):
    scene = tmp_path / "scene.usda"
    stage = Usd.Stage.CreateNew(str(scene))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    mesh(stage, "/World/floor", [(-5, -5, 0), (5, -5, 0), (5, 5, 0), (-5, 5, 0)], [4], [0, 1, 2, 3])
    for name, x in (("keep", 1.0), ("edit", 2.0), ("drop", 3.0)):
        s = UsdLux.SphereLight.Define(stage, f"/World/{name}")
        s.CreateIntensityAttr(50.0)
        s.CreateNormalizeAttr(True)
        s.CreateTreatAsPointAttr(True)
        UsdGeom.Xformable(s).AddTranslateOp().Set(Gf.Vec3d(x, 0, 4))
    UsdLux.PortalLight.Define(stage, "/World/panel")        # a light we do not draw
    stage.GetRootLayer().Save()
    before = hashlib.sha256(scene.read_bytes()).hexdigest()
    preset, _ = open_usd_scene(scene)
    by = {x.name: x for x in preset.lights}
    by["edit"].intensity *= 2.0
    by["edit"].position = (2.0, 1.0, -3.0)               # ours: Y up
    preset.lights = [by["keep"], by["edit"],
                     PointLight(name="new lamp", intensity=3.0, position=(0, 2, 0),
                                attenuation=Attenuation(1.0, 0.09, 0.032), cast_shadows=True)]
    out = tmp_path / "sub" / "lights.usda"
    out.parent.mkdir()
    report = write_usd_lights(preset, out, into=scene)
    assert hashlib.sha256(scene.read_bytes()).hexdigest() == before       # the stage's bytes
    layer = Sdf.Layer.FindOrOpen(str(out))
    assert list(layer.subLayerPaths) == ["../scene.usda"]
    keep, edit, drop = (layer.GetPrimAtPath(f"/World/{n}") for n in ("keep", "edit", "drop"))
    assert keep is None                                   # unchanged: nothing written
    assert edit.specifier == Sdf.SpecifierOver and drop.specifier == Sdf.SpecifierOver
    assert drop.active is False and layer.GetPrimAtPath("/World/panel") is None
    assert set(edit.attributes.keys()) >= {"inputs:intensity", "xformOp:transform:lighteditor"}
    assert "inputs:color" not in edit.attributes      # only what changed
    assert any("added" in r for r in report) and any("removed" in r for r in report)
    composed = Usd.Stage.Open(str(out))
    assert composed.GetPrimAtPath("/World/panel").IsValid()                # kept as it was
    back, _ = open_usd_scene(out)
    got = {x.name: x for x in back.lights}
    assert set(got) == {"keep", "edit", "new lamp"}
    assert got["edit"].intensity == pytest.approx(by["edit"].intensity, rel=1e-6)
    assert got["edit"].position == pytest.approx((2.0, 1.0, -3.0), abs=1e-6)
    assert got["new lamp"] == preset.lights[2]            # ours exactly (customData)
    # a stage in Z up gets its lights in Z up: the edited light stands at (2, 3, 1) there
    pos = UsdGeom.Xformable(composed.GetPrimAtPath("/World/edit")).ComputeLocalToWorldTransform(
        Usd.TimeCode.Default()).ExtractTranslation()
    assert tuple(pos) == pytest.approx((2.0, 3.0, 1.0), abs=1e-6)
    with pytest.raises(UsdError, match="is the scene itself: refused"):
        write_usd_lights(preset, scene, into=scene)
    assert hashlib.sha256(scene.read_bytes()).hexdigest() == before
    write_usd_lights(preset, scene, into=scene, in_place=True)
    inplace, _ = open_usd_scene(scene)
    assert {x.name for x in inplace.lights} == {"keep", "edit", "new lamp"}


@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "presets").glob("*.json")))
def test_every_shipped_preset_round_trips_exactly(tmp_path, name):
    from lighteditor.api import import_usd, load

    preset = load(ROOT / "presets" / name)
    out = tmp_path / "lights.usda"
    write_usd_lights(preset, out)
    with pytest.warns(UserWarning):
        back = import_usd(out)
    for x in preset.lights:           # an IES file comes back named absolutely (as the stage resolves it)
        if getattr(x, "ies", None):
            x.ies = str((ROOT / "presets" / x.ies).resolve())
    assert back.lights == preset.lights


def test_an_image_of_a_stage_equals_the_same_geometry_written_by_hand(tmp_path, renderer):
    """The stage (Z up) against an OBJ of the same triangles turned to Y up by hand, under the
    same lights: within a step; the OBJ of the untransformed coordinates is far off."""
    from lighteditor.api import open_usd
    from lighteditor.scene.lights import Camera, DirectionalLight

    path = tmp_path / "boxes.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    quads = []                                            # a floor and a wall, in Z up
    floor = [(-3, -3, 0), (3, -3, 0), (3, 3, 0), (-3, 3, 0)]
    wall = [(-1, 0, 0), (1, 0, 0), (1, 0, 2), (-1, 0, 2)]
    for k, q in enumerate((floor, wall)):
        m = mesh(stage, f"/m{k}", q, [4], [0, 1, 2, 3], DoubleSided=True)
        m.CreateNormalsAttr([Gf.Vec3f(*(float(c) for c in np.cross(np.subtract(q[1], q[0]), np.subtract(q[3], q[0]))))] * 4)
        m.SetNormalsInterpolation("vertex")
        quads.append(q)
    stage.GetRootLayer().Save()
    with pytest.warns(UserWarning):
        preset = open_usd(path)
    preset.lights = [DirectionalLight(direction=(-0.3, -1.0, -0.5), intensity=0.8),
                     PointLight(position=(1.0, 2.5, 1.5), intensity=2.0)]
    preset.camera = Camera(position=(2.0, 4.0, 7.0), target=(0.0, 0.5, 0.0))
    preset.exposure_ev = 0.0

    def obj(points) -> Path:
        lines = []
        for q in points:
            for p in q:
                lines.append("v %r %r %r" % tuple(float(c) for c in p))
        lines += ["f 1 2 3 4", "f 5 6 7 8"]
        f = tmp_path / f"hand{len(list(tmp_path.glob('hand*')))}.obj"
        f.write_text("\n".join(lines) + "\n")
        return f

    size = (160, 120)
    usd_img = renderer.render_image(preset, size).astype(int)
    hand = preset.copy()
    hand.model = str(obj([z_to_y(q) for q in quads]))
    hand_img = renderer.render_image(hand, size).astype(int)
    assert np.abs(usd_img - hand_img).max() <= 1
    raw = preset.copy()
    raw.model = str(obj(quads))                           # not turned: standing on its side
    assert np.abs(usd_img - renderer.render_image(raw, size).astype(int)).max() > 60


def test_without_usd_core_every_door_says_how_to_install_it(tmp_path):
    stage = tmp_path / "s.usda"
    stage.write_text("#usda 1.0\n")
    code = ("import sys; sys.modules['pxr'] = None\n"
            "from lighteditor.cli import main\n"
            f"sys.exit(main(['import-usd', {str(stage)!r}, '-o', {str(tmp_path / 'o.json')!r}]))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 1
    assert r.stderr.strip() == ("lighteditor: USD needs Pixar's usd-core: pip install 'lighteditor[usd]' "
                                "(or pip install usd-core)")
    code = ("import sys; sys.modules['pxr'] = None\n"
            "from lighteditor.io.models import load_mesh, ModelError\n"
            f"try:\n    load_mesh({str(stage)!r})\nexcept ModelError as e:\n    print(e)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False)
    assert "pip install 'lighteditor[usd]'" in r.stdout


def test_a_broken_stage_is_one_line_naming_the_file(tmp_path):
    bad = tmp_path / "bad.usda"
    bad.write_text("#usda 1.0\ndef Mesh \"m\" { int[] faceVertexCounts = [4 }\n")
    with pytest.raises(UsdError, match=r"bad\.usda: not a USD stage"):
        open_usd_scene(bad)
    m = tmp_path / "m.usda"
    stage = Usd.Stage.CreateNew(str(m))
    mesh(stage, "/m", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [4], [0, 1, 2])
    stage.GetRootLayer().Save()
    with pytest.raises(UsdError, match="no triangles"):
        open_usd_scene(m)


def test_the_editor_opens_a_stage_and_exports_its_lights_as_a_layer(ed, tmp_path, stage_file):
    from test_editor import frames

    stage = Usd.Stage.Open(str(stage_file))
    UsdLux.SphereLight.Define(stage, "/World/lamp").CreateIntensityAttr(20.0)
    stage.GetRootLayer().Save()
    assert ed.state.open(stage_file), ed.state.last_error
    frames(ed, 2)
    assert ed.state.preset.model == str(stage_file.resolve()) and ed.state.dirty
    assert "opened the scene stage.usda" in ed.state.message and "1 unit = cm" in ed.state.message
    ed.state.edit("light intensity").lights[0].intensity *= 3.0
    out = tmp_path / "lit.usda"
    assert ed.export_into(Path(ed.state.preset.model), out), ed.state.last_error
    layer = Sdf.Layer.FindOrOpen(str(out))
    assert list(layer.subLayerPaths) == ["./stage.usda"]
    assert layer.GetPrimAtPath("/World/lamp").specifier == Sdf.SpecifierOver


def test_a_textured_preview_surface(tmp_path):
    """diffuseColor from a UsdUVTexture through the primvar reader of its st (faceVarying),
    metallic and roughness to the Phong terms, emission, a normal map."""
    from PIL import Image

    from lighteditor.io.gltf.mesh import phong_from_pbr

    Image.fromarray(np.array([[[255, 0, 0, 255], [0, 255, 0, 255]], [[0, 0, 255, 255], [255, 255, 255, 255]]],
                             np.uint8)).save(tmp_path / "tex.png")
    Image.fromarray(np.full((2, 2, 4), [128, 128, 255, 255], np.uint8)).save(tmp_path / "flat_n.png")
    path = tmp_path / "tex.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    m = mesh(stage, "/quad", [(0, 0, 0), (1, 0, 0), (1, 0, -1), (0, 0, -1)], [4], [0, 1, 2, 3])
    st = UsdGeom.PrimvarsAPI(m).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.faceVarying)
    st.Set([Gf.Vec2f(0, 0), Gf.Vec2f(1, 0), Gf.Vec2f(1, 1), Gf.Vec2f(0, 1)])
    mat = UsdShade.Material.Define(stage, "/mat")
    pbr = UsdShade.Shader.Define(stage, "/mat/pbr")
    pbr.CreateIdAttr("UsdPreviewSurface")
    pbr.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(0.25)
    pbr.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(0.6)
    pbr.CreateInput("emissiveColor", Sdf.ValueTypeNames.Color3f).Set(Gf.Vec3f(0.1, 0.2, 0.3))
    reader = UsdShade.Shader.Define(stage, "/mat/st")
    reader.CreateIdAttr("UsdPrimvarReader_float2")
    reader.CreateInput("varname", Sdf.ValueTypeNames.Token).Set("st")
    for name, file in (("diffuseColor", "tex.png"), ("normal", "flat_n.png")):
        tex = UsdShade.Shader.Define(stage, f"/mat/{name}_tex")
        tex.CreateIdAttr("UsdUVTexture")
        tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(Sdf.AssetPath(file))
        tex.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(reader.ConnectableAPI(), "result")
        out = tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
        pbr.CreateInput(name, Sdf.ValueTypeNames.Color3f if name == "diffuseColor"
                        else Sdf.ValueTypeNames.Normal3f).ConnectToSource(out)
    mat.CreateSurfaceOutput().ConnectToSource(pbr.ConnectableAPI(), "surface")
    UsdShade.MaterialBindingAPI.Apply(m.GetPrim()).Bind(mat)
    stage.GetRootLayer().Save()
    got = load_mesh(path)
    assert got.texels is not None and got.tex is not None
    assert (got.tex[:, 1:3] == 2).all() and (got.tex[:, 3] & 1).all()          # a 2 x 2 texture, its own colour
    first = int(got.tex[0, 0])
    assert got.texels[first:first + 4].tolist() == [[255, 0, 0, 255], [0, 255, 0, 255],
                                                     [0, 0, 255, 255], [255, 255, 255, 255]]
    # each corner's coordinates are its st (v up, as written)
    want = {(0.0, 0.0): (0.0, 0.0), (1.0, 0.0): (1.0, 0.0), (1.0, -1.0): (1.0, 1.0), (0.0, -1.0): (0.0, 1.0)}
    for p, uv in zip(got.world_positions(), got.uvs):
        assert tuple(uv) == pytest.approx(want[(round(float(p[0]), 6), round(float(p[2]), 6))])
    kd, ks, shininess = phong_from_pbr((1.0, 1.0, 1.0), 0.25, 0.6)
    assert got.spec[0, :3] == pytest.approx(ks) and got.spec[0, 3] == pytest.approx(shininess)
    assert got.colors[0] == pytest.approx(kd)
    assert got.surface is not None                   # the normal map and the emission
    # the same stage packed as a .usdz: its textures read from inside the package
    from pxr import UsdUtils

    packed = tmp_path / "packed.usdz"
    assert UsdUtils.CreateNewUsdzPackage(Sdf.AssetPath(str(path)), str(packed))
    for f in ("tex.usda", "tex.png", "flat_n.png"):
        (tmp_path / f).unlink()
    z = load_mesh(packed)
    assert z.texels is not None and z.texels[int(z.tex[0, 0]):int(z.tex[0, 0]) + 4].tolist() == \
        got.texels[first:first + 4].tolist()


def test_lights_with_numbers_we_cannot_draw_are_noted_and_skipped(tmp_path):
    """A NaN intensity, a negative colour, an exposure past float32, a zero scale: one note
    each naming the prim and the attribute, the other lights read (no traceback)."""
    path = tmp_path / "bad.usda"
    stage = Usd.Stage.CreateNew(str(path))
    mesh(stage, "/m", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [3], [0, 1, 2])
    UsdLux.SphereLight.Define(stage, "/nan").CreateIntensityAttr(float("nan"))
    UsdLux.SphereLight.Define(stage, "/neg").CreateColorAttr(Gf.Vec3f(-1, 0.5, 0.5))
    UsdLux.SphereLight.Define(stage, "/huge").CreateExposureAttr(1e9)
    flat = UsdLux.DistantLight.Define(stage, "/flat")
    UsdGeom.Xformable(flat).AddScaleOp().Set(Gf.Vec3f(0, 0, 0))
    UsdLux.SphereLight.Define(stage, "/good").CreateIntensityAttr(5.0)
    stage.GetRootLayer().Save()
    preset, msgs = open_usd_scene(path)
    assert [x.name for x in preset.lights] == ["good"]
    text = "\n".join(msgs)
    for note in ("not drawn: /nan: inputs:intensity is not a finite number", "not drawn: /neg: inputs:color must be >= 0",
                 "not drawn: /huge: inputs:intensity x 2^exposure is beyond 1e+30",
                 "not drawn: /flat: its transform is not finite or is singular"):
        assert note in text, text
