"""A model's surfaces as its file describes them (issue 27): normal maps, one- and
two-sided faces, emission, COLOR_0, metallic-roughness and occlusion textures, texture
coordinates (texCoord 1, KHR_texture_transform) and samplers.

Each file is written here (tests/sheet_files.py), and what it should look like is derived
here, not through lighteditor's reader: the expected normal is the tangent frame (from the
file's TANGENT or dP/du, turned with the node) times the decoded texel; a factor or a
constant texel becomes the expected material's numbers; the float64 reference then
ray-casts the sheet built by hand with those normals and that material. Every case also
shows that the feature matters: without it the image is many steps away."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from sheet_files import SHEET_I, SHEET_P, sheet_tangent, sheet_uv, solid, write_sheet

from lighteditor import reference as ref
from lighteditor.io.models import load_mesh
from lighteditor.scene.presets import loads

SIZE = (96, 72)
TILT = np.array([0.45, -0.3, 0.84])          # a tangent-space normal, leaning along +u and -v


def _preset(model: Path, below: bool = False, colors: bool = False, material=None, ambient=0.06,
            exposure: float = 0.0, lights=None) -> object:
    eye = [0.5, -2.4, 1.6] if below else [0.5, 2.4, 1.6]
    doc = {"format": "lighteditor-preset", "version": 3, "name": "sheet", "scene": {"model": str(model)},
           "camera": {"position": eye, "target": [0.0, 0.0, 0.0], "near": 0.05, "far": 20.0},
           "material": {"diffuse": [0.7, 0.7, 0.7], "specular": [0.5, 0.5, 0.5], "shininess": 30,
                        "model_colors": colors, **(material or {})},
           "background": [0.02, 0.03, 0.05], "output": {"exposure_ev": exposure},
           "lights": lights or [
               {"type": "ambient", "color": [ambient, ambient, ambient]},
               {"type": "point", "color": [0.9, 0.85, 0.8], "position": [0.2, 1.1 * (-1 if below else 1), 0.9],
                "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}},
               {"type": "directional", "color": [0.25, 0.3, 0.4], "direction": [0.4, -1.0 if not below else 1.0, -0.2]}]}
    return loads(json.dumps(doc))


def _expected(preset, normals, faces=SHEET_I, positions=SHEET_P, single: int = 0):
    geom = ref.Geometry.of_triangles(np.asarray(positions, float), np.asarray(normals, float),
                                     np.asarray(faces).reshape(-1, 3), single=single)
    return ref.render_scene(preset, *SIZE, samples=1, shadows=False, geometry=geom)


def _steps(img, expected, where=None) -> int:
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    mask = expected.reliable & expected.covered if where is None else where
    assert mask.sum() > 0.3 * SIZE[0] * SIZE[1] * 0.2
    return int(diff[mask].max())


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _texel(n_tangent) -> np.ndarray:
    """The normal map's constant texel (RGBA bytes) for a tangent-space normal, and the
    tangent-space normal that texel decodes to."""
    byte = np.round((np.asarray(n_tangent) + 1.0) / 2.0 * 255.0).astype(np.uint8)
    return np.array([*byte, 255], np.uint8), byte / 255.0 * 2.0 - 1.0


# ---- normal maps ------------------------------------------------------------------------
NORMAL_CASES = {
    "TANGENT": dict(tangent=True, turn=False),
    "no TANGENT": dict(tangent=False, turn=False),
    "TANGENT, UVs turned 90": dict(tangent=True, turn=True),
    "no TANGENT, UVs turned 90": dict(tangent=False, turn=True),
    "TANGENT, mirrored node": dict(tangent=True, turn=False, mirror=True),
    "no TANGENT, mirrored node": dict(tangent=False, turn=False, mirror=True),
}


@pytest.mark.parametrize("name", list(NORMAL_CASES))
def test_normal_map_turns_the_normal_as_the_file_says(renderer, tmp_path, name):
    case = NORMAL_CASES[name]
    texel, c = _texel(_unit(TILT))
    scale = 0.8
    node = {"scale": [-1.0, 1.0, 1.0]} if case.get("mirror") else None
    f = write_sheet(tmp_path / "n.glb", {"normalTexture": {"index": 0, "scale": scale}}, [solid(texel)],
                    turn=case["turn"], tangent=case["tangent"], node=node)
    # the tangent frame, derived here: T = dP/du, the bitangent up the image (-dP/dv in glTF's
    # v, which runs down), both moved by the node's matrix; N by its inverse transpose
    M = np.diag([-1.0, 1.0, 1.0]) if case.get("mirror") else np.eye(3)
    t_local = sheet_tangent(case["turn"])[0, :3]
    b_local = np.array([1.0, 0.0, 0.0]) if case["turn"] else np.array([0.0, 0.0, -1.0])
    T, B = _unit(M @ t_local), _unit(M @ b_local)
    N0 = _unit(np.linalg.inv(M).T @ np.array([0.0, 1.0, 0.0]))
    expected_n = _unit(T * c[0] * scale + B * c[1] * scale + N0 * c[2])
    P = SHEET_P @ M.T
    faces = SHEET_I.reshape(-1, 3)
    if np.linalg.det(M) < 0:
        faces = faces[:, ::-1]
    preset = _preset(f)
    img = renderer.render_image(preset, SIZE)
    expected = _expected(preset, np.tile(expected_n, (4, 1)), faces, P)
    assert _steps(img, expected) <= 1, name
    plain = _expected(preset, np.tile(N0, (4, 1)), faces, P)
    assert _steps(img, plain) >= 20, f"{name}: the map must matter"
    # and the loader's own reference (reference/surface.py through the mesh) agrees
    assert _steps(img, ref.render_scene(preset, *SIZE, samples=1, shadows=False)) <= 1


def test_normal_map_applies_without_the_models_colours_and_tangents_follow_the_file(tmp_path):
    texel, _ = _texel(_unit(TILT))
    f = write_sheet(tmp_path / "n.glb", {"normalTexture": {"index": 0}}, [solid(texel)], tangent=True)
    mesh = load_mesh(f)
    assert mesh.surface is not None and mesh.surface.normal_maps
    t = mesh.surface.tangents
    assert np.allclose(t, sheet_tangent(False), atol=1e-6)
    g = write_sheet(tmp_path / "g.glb", {"normalTexture": {"index": 0}}, [solid(texel)], tangent=False)
    assert np.allclose(load_mesh(g).surface.tangents, sheet_tangent(False), atol=1e-6)   # generated = dP/du


# ---- sides -------------------------------------------------------------------------------
def test_one_sided_sheet_is_not_drawn_from_behind(renderer, tmp_path):
    f = write_sheet(tmp_path / "one.glb", {"pbrMetallicRoughness": {"metallicFactor": 0.0}})
    preset = _preset(f, below=True)
    img = renderer.render_image(preset, SIZE)
    bg = np.round(ref.encode_srgb(np.array(preset.background)) * 255).astype(int)
    assert np.abs(img.astype(int) - bg).max() <= 1               # all background
    above = renderer.render_image(_preset(f), SIZE)
    assert np.abs(above.astype(int) - bg).max() > 40             # from its front it shows
    assert _steps(img, _expected(preset, np.tile([0, 1, 0], (4, 1)), single=2),
                  where=np.ones(img.shape[:2], bool)) <= 1


def test_double_sided_sheet_seen_from_behind_is_lit_from_behind(renderer, tmp_path):
    f = write_sheet(tmp_path / "two.glb", {"doubleSided": True, "pbrMetallicRoughness": {"metallicFactor": 0.0}})
    preset = _preset(f, below=True)
    img = renderer.render_image(preset, SIZE)
    # the same sheet wound the other way, facing -y: what its back must look like
    flipped = SHEET_I.reshape(-1, 3)[:, ::-1]
    expected = _expected(preset, np.tile([0, -1, 0], (4, 1)), flipped)
    assert _steps(img, expected) <= 1
    # shaded as if it faced away (the lights are all below it): the ambient term alone
    ambient_only = _preset(f, below=True, lights=[{"type": "ambient", "color": [0.06, 0.06, 0.06]}])
    facing_away = _expected(ambient_only, np.tile([0, -1, 0], (4, 1)), flipped)
    assert _steps(img, facing_away, where=expected.reliable & expected.covered) >= 40


def test_a_sheet_modelled_twice_is_drawn_once_from_each_side(renderer, tmp_path):
    """OBJ has no sidedness flag: both sides are drawn, but a face with a coincident twin of
    opposite winding (chair_model.obj's every face) is drawn from its own side only."""
    lines = [f"v {x} {y} {z}" for x, y, z in SHEET_P] + ["vn 0 1 0", "vn 0 -1 0",
             "f 1//1 2//1 3//1", "f 1//1 3//1 4//1", "f 3//2 2//2 1//2", "f 4//2 3//2 1//2"]
    f = tmp_path / "twice.obj"
    f.write_text("\n".join(lines) + "\n")
    mesh = load_mesh(f)
    assert mesh.single == 4                       # every face is single-sided now
    for below in (False, True):
        preset = _preset(f, below=below)
        img = renderer.render_image(preset, SIZE)
        n = [0, -1, 0] if below else [0, 1, 0]
        faces = SHEET_I.reshape(-1, 3)[:, ::-1] if below else SHEET_I
        assert _steps(img, _expected(preset, np.tile(n, (4, 1)), faces)) <= 1, f"below={below}"


# ---- emission ----------------------------------------------------------------------------
def test_emission_factor_strength_and_texture_add_to_the_radiance(renderer, tmp_path):
    byte = np.array([200, 90, 40], np.uint8)
    mat = {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1.0], "metallicFactor": 0.0,
                                    "roughnessFactor": 0.5},
           "emissiveFactor": [0.6, 0.5, 0.2], "emissiveTexture": {"index": 0},
           "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 1.5}}}
    f = write_sheet(tmp_path / "e.glb", mat, [solid([*byte, 255])], used=["KHR_materials_emissive_strength"])
    preset = _preset(f, colors=True, exposure=-1.0)
    img = renderer.render_image(preset, SIZE)
    # the expected material, derived here: kd = base, ks = 0.04, Phong's exponent of roughness
    alpha = 0.5 ** 2
    expect = _preset(f, colors=False, exposure=-1.0,
                     material={"diffuse": [0.5] * 3, "specular": [0.04] * 3,
                               "shininess": (2 / alpha ** 2 - 2) / 4})
    e = np.array([0.6, 0.5, 0.2]) * 1.5 * ref.srgb_decode(byte / 255.0)
    expected = _expected(expect, np.tile([0, 1, 0], (4, 1)))
    unlit = ref.SceneImage(expected.linear.copy(), expected.covered, expected.reliable, expected.encoding,
                           1, expected.exposure)
    expected.linear = expected.linear + np.where(expected.covered[..., None], e, 0.0)
    assert _steps(img, expected) <= 1
    assert _steps(img, unlit) >= 40
    assert _steps(img, ref.render_scene(preset, *SIZE, samples=1, shadows=False)) <= 1


# ---- the rest of metallic-roughness, occlusion, COLOR_0 ----------------------------------
def test_metallic_roughness_texture_per_texel(renderer, tmp_path):
    base, metal, rough = np.array([0.9, 0.5, 0.2]), 0.6, 0.7
    tex = solid([0, round(0.5 * 255), round(0.5 * 255), 255])     # G roughness, B metal (times the factors)
    g, b = round(0.5 * 255) / 255, round(0.5 * 255) / 255
    mat = {"pbrMetallicRoughness": {"baseColorFactor": [*base, 1.0], "metallicFactor": metal,
                                    "roughnessFactor": rough, "metallicRoughnessTexture": {"index": 0}}}
    f = write_sheet(tmp_path / "mr.glb", mat, [tex])
    preset = _preset(f, colors=True)
    img = renderer.render_image(preset, SIZE)
    m, r = metal * b, rough * g
    alpha = max(r * r, 1e-4)
    expect = _preset(f, material={"diffuse": (base * (1 - m)).tolist(),
                                  "specular": (0.04 * (1 - m) + base * m).tolist(),
                                  "shininess": min(max((2 / alpha ** 2 - 2) / 4, 1.0), 10000.0)})
    assert _steps(img, _expected(expect, np.tile([0, 1, 0], (4, 1)))) <= 1
    alpha0 = rough ** 2
    factors_only = _preset(f, material={"diffuse": (base * (1 - metal)).tolist(),
                                        "specular": (0.04 * (1 - metal) + base * metal).tolist(),
                                        "shininess": (2 / alpha0 ** 2 - 2) / 4})
    assert _steps(img, _expected(factors_only, np.tile([0, 1, 0], (4, 1)))) >= 10


def test_occlusion_scales_the_ambient_term_only(renderer, tmp_path):
    r_byte, strength = 64, 0.75
    mat = {"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0},
           "occlusionTexture": {"index": 0, "strength": strength}}
    f = write_sheet(tmp_path / "ao.glb", mat, [solid([r_byte, 0, 0, 255])])
    amb = 0.5
    preset = _preset(f, colors=True, ambient=amb)
    img = renderer.render_image(preset, SIZE)
    occ = 1 + strength * (r_byte / 255 - 1)
    expect = _preset(f, ambient=amb * occ, material={"diffuse": [0.8] * 3, "specular": [0.04] * 3,
                                                     "shininess": 1.0})
    assert _steps(img, _expected(expect, np.tile([0, 1, 0], (4, 1)))) <= 1
    no_ao = _preset(f, ambient=amb, material={"diffuse": [0.8] * 3, "specular": [0.04] * 3, "shininess": 1.0})
    assert _steps(img, _expected(no_ao, np.tile([0, 1, 0], (4, 1)))) >= 20


def test_vertex_colours_multiply_the_base_colour(renderer, tmp_path):
    mat = {"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.7, 1.0], "metallicFactor": 0.0,
                                    "roughnessFactor": 1.0}}
    col = [0.3, 0.9, 0.5]
    f = write_sheet(tmp_path / "vc.glb", mat, color0=np.tile([*col, 1.0], (4, 1)))
    preset = _preset(f, colors=True)
    img = renderer.render_image(preset, SIZE)
    expect = _preset(f, material={"diffuse": (np.array([0.9, 0.8, 0.7]) * col).tolist(), "specular": [0.04] * 3,
                                  "shininess": 1.0})
    assert _steps(img, _expected(expect, np.tile([0, 1, 0], (4, 1)))) <= 1
    plain = _preset(f, material={"diffuse": [0.9, 0.8, 0.7], "specular": [0.04] * 3, "shininess": 1.0})
    assert _steps(img, _expected(plain, np.tile([0, 1, 0], (4, 1)))) >= 20
    # varying colours, interpolated: the GPU against the reference's reading of the mesh
    g = write_sheet(tmp_path / "vc2.glb", mat, color0=[[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]])
    p2 = _preset(g, colors=True)
    assert _steps(renderer.render_image(p2, SIZE), ref.render_scene(p2, *SIZE, samples=1, shadows=False)) <= 1
    # normalised unsigned bytes, VEC4: the same colours
    bytes_ = np.tile(np.array([77, 230, 128, 255], np.uint8), (4, 1))
    b = write_sheet(tmp_path / "vc8.glb", mat, color0=bytes_)
    expect8 = _preset(b, material={"diffuse": (np.array([0.9, 0.8, 0.7]) * bytes_[0, :3] / 255).tolist(),
                                   "specular": [0.04] * 3, "shininess": 1.0})
    assert _steps(renderer.render_image(_preset(b, colors=True), SIZE),
                  _expected(expect8, np.tile([0, 1, 0], (4, 1)))) <= 1
    # without a material COLOR_0 tints the preset's diffuse
    h = write_sheet(tmp_path / "vc3.glb", None, color0=np.tile([*col, 1.0], (4, 1)))
    p3 = _preset(h, colors=True)
    expect3 = _preset(h, material={"diffuse": (0.7 * np.array(col)).tolist()})
    assert _steps(renderer.render_image(p3, SIZE), _expected(expect3, np.tile([0, 1, 0], (4, 1)))) <= 1


# ---- texture coordinates and samplers ----------------------------------------------------
CHECKER = np.array([[[230, 40, 40, 255], [40, 200, 60, 255], [30, 60, 220, 255]],
                    [[240, 220, 50, 255], [200, 60, 210, 255], [60, 210, 220, 255]]], np.uint8)
BASE = {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}


def _base_texture_matches(renderer, f, g, colors=True) -> tuple[int, int]:
    """(steps from the reference of ``g`` (the same picture written the plain way), steps
    from ``g``'s render (the image without the feature))."""
    pf, pg = _preset(f, colors=colors), _preset(g, colors=colors)
    img = renderer.render_image(pf, SIZE)
    return (_steps(img, ref.render_scene(pg, *SIZE, samples=1, shadows=False)),
            int(np.abs(img.astype(int) - renderer.render_image(pg, SIZE).astype(int)).max()))


def test_texture_transform_is_the_transformed_coordinates(renderer, tmp_path):
    offset, rotation, scale = [0.2, -0.1], 0.5, [1.5, 0.8]
    info = {"index": 0, "extensions": {"KHR_texture_transform": {"offset": offset, "rotation": rotation,
                                                                  "scale": scale}}}
    f = write_sheet(tmp_path / "tt.glb", {"pbrMetallicRoughness": {**BASE, "baseColorTexture": info}}, [CHECKER],
                    used=["KHR_texture_transform"])
    # the extension's matrix T R S, applied here to the coordinates of a plain file
    c, s = math.cos(rotation), math.sin(rotation)
    T = np.array([[1, 0, offset[0]], [0, 1, offset[1]], [0, 0, 1]])
    R = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    S = np.diag([scale[0], scale[1], 1])
    uv = (np.c_[sheet_uv(), np.ones(4)] @ (T @ R @ S).T)[:, :2]
    g = write_sheet(tmp_path / "plain.glb", {"pbrMetallicRoughness": {**BASE, "baseColorTexture": {"index": 0}}},
                    [CHECKER], uv0=uv)
    same, without = _base_texture_matches(renderer, f, g)
    assert same <= 1 and without == 0
    h = write_sheet(tmp_path / "none.glb", {"pbrMetallicRoughness": {**BASE, "baseColorTexture": {"index": 0}}},
                    [CHECKER])
    assert _base_texture_matches(renderer, f, h)[1] >= 40        # the transform matters


def test_texcoord_1_is_read(renderer, tmp_path):
    info = {"index": 0, "texCoord": 1}
    odd = sheet_uv()[::-1] * 0.3
    f = write_sheet(tmp_path / "t1.glb", {"pbrMetallicRoughness": {**BASE, "baseColorTexture": info}}, [CHECKER],
                    uv0=odd, uv1=sheet_uv())
    g = write_sheet(tmp_path / "t0.glb", {"pbrMetallicRoughness": {**BASE, "baseColorTexture": {"index": 0}}},
                    [CHECKER])
    same, without = _base_texture_matches(renderer, f, g)
    assert same <= 1 and without == 0
    h = write_sheet(tmp_path / "t0odd.glb", {"pbrMetallicRoughness": {**BASE, "baseColorTexture": {"index": 0}}},
                    [CHECKER], uv0=odd)
    assert _base_texture_matches(renderer, f, h)[1] >= 40


@pytest.mark.parametrize("wrap", [33071, 33648, 10497])
@pytest.mark.parametrize("mag", [9728, 9729])
def test_samplers_wrap_and_filter_as_the_file_says(renderer, tmp_path, wrap, mag):
    uv = sheet_uv() * 2.6 - 0.8                    # beyond [0, 1]: the wrap mode shows
    mat = {"pbrMetallicRoughness": {**BASE, "baseColorTexture": {"index": 0}}}
    f = write_sheet(tmp_path / "s.glb", mat, [CHECKER], uv0=uv, textures=[{"source": 0, "sampler": 0}],
                    samplers=[{"wrapS": wrap, "wrapT": wrap, "magFilter": mag}])
    p = _preset(f, colors=True)
    img = renderer.render_image(p, SIZE)
    assert _steps(img, ref.render_scene(p, *SIZE, samples=1, shadows=False)) <= 1
    if (wrap, mag) != (10497, 9729):               # not the default: it must change the picture
        g = write_sheet(tmp_path / "d.glb", mat, [CHECKER], uv0=uv)
        assert np.abs(img.astype(int) - renderer.render_image(_preset(g, colors=True), SIZE).astype(int)).max() >= 30


# ---- what is not drawn, and what cannot be read --------------------------------------------
def test_features_not_drawn_are_named_and_required_extensions_refused(tmp_path):
    from lighteditor.io.models import ModelError

    mat = {"alphaMode": "BLEND", "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0},
                                                "KHR_materials_clearcoat": {}}}
    f = write_sheet(tmp_path / "x.glb", mat, used=["KHR_materials_transmission", "KHR_materials_clearcoat"])
    notes = load_mesh(f).notes
    assert "not drawn: KHR_materials_transmission on 1 material" in notes
    assert "not drawn: KHR_materials_clearcoat on 1 material" in notes
    assert len([n for n in notes if "transmission" in n]) == 1           # once per feature
    i = write_sheet(tmp_path / "var.glb", {}, used=["KHR_materials_variants", "KHR_texture_transform"])
    assert load_mesh(i).notes == ["not drawn: KHR_materials_variants (the file uses it)"]
    g = write_sheet(tmp_path / "draco.glb", {}, used=["KHR_draco_mesh_compression"],
                    required=["KHR_draco_mesh_compression"])
    with pytest.raises(ModelError, match=r"draco\.glb: .*extensionsRequired: KHR_draco_mesh_compression is required"):
        load_mesh(g)
    h = write_sheet(tmp_path / "ok.glb", {"emissiveFactor": [1, 0, 0]}, used=["KHR_texture_transform"],
                    required=["KHR_texture_transform"])
    assert load_mesh(h).notes == []


# ---- the other paths: picking, relighting, the shadow cache, passes ----------------------
def test_picking_sees_what_is_drawn(tmp_path):
    from lighteditor.placement.picking import pick

    one = write_sheet(tmp_path / "one.glb", {"pbrMetallicRoughness": {"metallicFactor": 0.0}})
    two = write_sheet(tmp_path / "two.glb", {"doubleSided": True})
    centre = (SIZE[0] / 2, SIZE[1] / 2)
    assert pick(_preset(one, below=True), *centre, SIZE) is None          # culled from behind
    assert pick(_preset(one), *centre, SIZE) is not None
    hit = pick(_preset(two, below=True), *centre, SIZE)
    assert hit is not None and np.allclose(hit.normal, [0.0, -1.0, 0.0])  # its back, normal reversed


def _mapped_emissive_sheet(tmp_path) -> Path:
    texel, _ = _texel(_unit(TILT))
    mat = {"doubleSided": True, "normalTexture": {"index": 0},
           "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.6, 1.0], "metallicFactor": 0.3,
                                    "roughnessFactor": 0.4, "metallicRoughnessTexture": {"index": 1}},
           "occlusionTexture": {"index": 2}, "emissiveFactor": [0.2, 0.1, 0.05]}
    return write_sheet(tmp_path / "all.glb", mat, [solid(texel), solid([0, 150, 200, 255]), solid([180, 0, 0, 255])])


def test_relighting_a_mapped_model_equals_a_full_frame(gl_ctx, tmp_path):
    from lighteditor.gpu.renderer import Renderer

    f = _mapped_emissive_sheet(tmp_path)
    lights = [{"type": "ambient", "color": [0.1, 0.1, 0.1]}] + [
        {"type": "point", "color": [0.3, 0.25, 0.2], "position": [math.cos(k) * 0.8, 0.6, math.sin(k) * 0.8],
         "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}} for k in range(12)]
    preset = _preset(f, colors=True, lights=lights)
    r = Renderer(gl_ctx)
    r.draw_edit(preset, SIZE, None)
    preset.lights[3].position = (0.1, 0.5, -0.2)
    relit = r.draw_edit(preset, SIZE, {3})
    data = np.frombuffer(relit.read(), np.float32).reshape(SIZE[1], SIZE[0], 4)[::-1, :, :3]
    full = Renderer(gl_ctx).render_float(preset, SIZE)
    assert r.stats.relights >= 1                                # it did relight
    assert np.abs(data - full).max() < 1e-5
    assert _steps(Renderer(gl_ctx).render_image(preset, SIZE),
                  ref.render_scene(preset, *SIZE, samples=1, shadows=False)) <= 1


def test_shadow_cache_traces_with_the_mapped_normal(gl_ctx, tmp_path):
    """The vis pass decides N.L with the normal the shading uses: cached and traced equal."""
    from lighteditor.gpu.renderer import Renderer

    f = _mapped_emissive_sheet(tmp_path)
    preset = _preset(f, colors=True)
    for light in preset.lights[1:]:
        light.cast_shadows = True
    cached, traced = Renderer(gl_ctx), Renderer(gl_ctx)
    traced.shadow_cache_on = False
    a, b = cached.render_image(preset, SIZE), traced.render_image(preset, SIZE)
    assert np.array_equal(a, b)
    assert _steps(a, ref.render_scene(preset, *SIZE, samples=1, shadows=True)) <= 1


def test_emission_is_a_pass_of_its_own(gl_ctx, tmp_path):
    from lighteditor.gpu.light_groups import render_passes
    from lighteditor.gpu.renderer import Renderer

    f = _mapped_emissive_sheet(tmp_path)
    preset = _preset(f, colors=True)
    r = Renderer(gl_ctx)
    layers = render_passes(r, preset, SIZE)
    assert "emission" in layers
    e = layers["emission"]
    assert np.allclose(e[e.max(axis=-1) > 0].reshape(-1, 3)[0], [0.2, 0.1, 0.05], atol=1e-6)
    full = r.render_float(preset, SIZE)
    assert np.abs(layers["beauty"] - full).max() < 1e-4       # the passes still sum to the beauty


# ---- alpha ----------------------------------------------------------------------------------
def _leaf_texture() -> np.ndarray:
    """8 x 8 RGBA: a colour everywhere, alpha 255 on a ring-shaped 'leaf' and 0 elsewhere."""
    y, x = np.mgrid[0:8, 0:8]
    r = np.hypot(x - 3.5, y - 3.5)
    a = np.where((r < 3.4) & ~((x == 5) & (y < 4)), 255, 0).astype(np.uint8)
    img = np.zeros((8, 8, 4), np.uint8)
    img[..., 0], img[..., 1], img[..., 2], img[..., 3] = 90, 200, 60, a
    return img


def _sheet_cut(texture: np.ndarray, faces: int = 2):
    """The cut-outs derived here: each point's glTF coordinates from the sheet's corners, the
    texel under it (NEAREST), cut where its alpha (times the factor 0.9) is below 0.5."""
    uv = sheet_uv()
    tri = SHEET_I.reshape(-1, 3)

    def cut(f, u, v):
        out = np.zeros(len(f), bool)
        on = f < faces
        t = tri[f[on]]
        w = np.stack([1 - u[on] - v[on], u[on], v[on]], 1)[..., None]
        p = np.sum(w * uv[t], axis=1)
        col = np.clip(np.floor(p[:, 0] * 8).astype(int), 0, 7)
        row = np.clip(np.floor(p[:, 1] * 8).astype(int), 0, 7)            # glTF's v: rows from the top
        out[on] = texture[row, col, 3] / 255.0 * 0.9 < 0.5
        return out

    return cut


def test_mask_cuts_the_surface_and_its_shadow_out(renderer, tmp_path):
    leaf = _leaf_texture()
    mat = {"alphaMode": "MASK", "alphaCutoff": 0.5,
           "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.9], "metallicFactor": 0.0,
                                    "baseColorTexture": {"index": 0}}}
    kw = dict(textures=[{"source": 0, "sampler": 0}], samplers=[{"magFilter": 9728, "wrapS": 33071, "wrapT": 33071}],
              floor=-0.6)
    f = write_sheet(tmp_path / "leaf.glb", mat, [leaf], **kw)
    lights = [{"type": "ambient", "color": [0.1, 0.1, 0.1]},
              {"type": "directional", "color": [0.8, 0.8, 0.7], "direction": [0.3, -1.0, 0.2], "cast_shadows": True}]
    preset = _preset(f, lights=lights)
    img = renderer.render_image(preset, SIZE)
    floor = SHEET_P * [3.0, 1.0, 3.0] + [0.0, -0.6, 0.0]
    P = np.concatenate([SHEET_P, floor])
    faces = np.concatenate([SHEET_I, SHEET_I + 4]).reshape(-1, 3)
    geom = ref.Geometry.of_triangles(P, np.tile([0.0, 1.0, 0.0], (8, 1)), faces, single=4, cut=_sheet_cut(leaf))
    expected = ref.render_scene(preset, *SIZE, samples=1, shadows=True, geometry=geom)
    assert _steps(img, expected) <= 1
    opaque = ref.render_scene(preset, *SIZE, samples=1, shadows=True,
                              geometry=ref.Geometry.of_triangles(P, np.tile([0.0, 1.0, 0.0], (8, 1)), faces, single=4))
    assert _steps(img, opaque, where=expected.reliable & opaque.reliable) >= 40
    # the shadow cache's passes (ids, rays) cut the same texels out
    traced = type(renderer)(renderer.ctx)
    traced.shadow_cache_on = False
    assert np.array_equal(img, traced.render_image(preset, SIZE))
    assert _steps(img, ref.render_scene(preset, *SIZE, samples=1, shadows=True)) <= 1


def test_blend_lays_one_layer_over_the_opaque_geometry(renderer, tmp_path):
    alpha = 0.4
    mat = {"alphaMode": "BLEND", "doubleSided": True,
           "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.3, 0.2, alpha], "metallicFactor": 0.0,
                                    "roughnessFactor": 1.0}}
    f = write_sheet(tmp_path / "glass.glb", mat, floor=-0.6)
    preset = _preset(f, colors=True)
    img = renderer.render_image(preset, SIZE)
    # derived here: the sheet alone (its material as numbers), the floor alone (the preset's),
    # composited over: alpha x sheet + (1 - alpha) x floor, where the sheet covers
    floor = SHEET_P * [3.0, 1.0, 3.0] + [0.0, -0.6, 0.0]
    sheet_mat = _preset(f, material={"diffuse": [0.9, 0.3, 0.2], "specular": [0.04] * 3, "shininess": 1.0})
    sheet = _expected(sheet_mat, np.tile([0, 1, 0], (4, 1)))
    under = _expected(preset, np.tile([0, 1, 0], (4, 1)), SHEET_I, floor)
    expected = ref.SceneImage(np.where(sheet.covered[..., None], alpha * sheet.linear + (1 - alpha) * under.linear,
                                       under.linear),
                              under.covered, under.reliable & sheet.reliable & ~ref._edges(sheet.covered[..., None]),
                              under.encoding, 1, under.exposure)
    assert _steps(img, expected) <= 1
    assert _steps(img, sheet, where=expected.reliable & sheet.covered) >= 20        # not drawn opaque
    assert _steps(img, under, where=expected.reliable & sheet.covered) >= 20        # nor left out
    assert _steps(img, ref.render_scene(preset, *SIZE, samples=1, shadows=False)) <= 1
    # with shadows, and through the shadow cache's passes, the same
    for light in preset.lights[1:]:
        light.cast_shadows = True
    renderer.mark_dirty()                          # (an edit in place, as the editor says it)
    shadowed = renderer.render_image(preset, SIZE)
    assert _steps(shadowed, ref.render_scene(preset, *SIZE, samples=1, shadows=True)) <= 1
    traced = type(renderer)(renderer.ctx)
    traced.shadow_cache_on = False
    assert np.array_equal(shadowed, traced.render_image(preset, SIZE))


def test_blend_passes_sum_and_edits_fall_back_to_full_frames(gl_ctx, tmp_path):
    from lighteditor.gpu.light_groups import render_passes
    from lighteditor.gpu.renderer import Renderer

    mat = {"alphaMode": "BLEND", "emissiveFactor": [0.1, 0.2, 0.0],
           "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.5, 0.9, 0.6], "metallicFactor": 0.0}}
    f = write_sheet(tmp_path / "glass.glb", mat, floor=-0.6)
    lights = [{"type": "ambient", "color": [0.1, 0.1, 0.1]}] + [
        {"type": "point", "color": [0.3, 0.25, 0.2], "position": [math.cos(k) * 0.8, 0.6, math.sin(k) * 0.8],
         "attenuation": {"constant": 1, "linear": 0.0, "quadratic": 0.0}, "group": f"g{k % 3}"} for k in range(12)]
    preset = _preset(f, colors=True, lights=lights)
    r = Renderer(gl_ctx)
    layers = render_passes(r, preset, SIZE)
    assert {"emission", "g0", "g1", "g2", "background"} <= set(layers)
    full = r.render_float(preset, SIZE)
    assert np.abs(layers["beauty"] - full).max() < 1e-4        # blending is linear: the layers still add up
    r.draw_edit(preset, SIZE, None)
    preset.lights[3].position = (0.1, 0.5, -0.2)
    edited = r.draw_edit(preset, SIZE, {3})
    data = np.frombuffer(edited.read(), np.float32).reshape(SIZE[1], SIZE[0], 4)[::-1, :, :3]
    assert np.abs(data - Renderer(gl_ctx).render_float(preset, SIZE)).max() < 1e-6
    assert r.stats.relights == 0                               # one surface a pixel does not hold a layer


def test_the_editor_says_what_is_not_drawn(ed, tmp_path):
    from lighteditor.scene.presets import dumps

    mat = {"extensions": {"KHR_materials_sheen": {}}}
    f = write_sheet(tmp_path / "sheen.glb", mat, used=["KHR_materials_sheen"])
    preset = _preset(f)
    path = tmp_path / "sheen.json"
    path.write_text(dumps(preset))
    assert ed.state.open(path)
    assert "not drawn: KHR_materials_sheen on 1 material" in ed.state.message.splitlines()
    ed.wnd.render(0.0, 1 / 60)                                     # and the frame draws


def test_picking_goes_through_cut_outs(tmp_path):
    from lighteditor.placement.picking import pixel_ray, cast

    leaf = _leaf_texture()
    mat = {"alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}
    f = write_sheet(tmp_path / "leaf.glb", mat, [leaf], textures=[{"source": 0, "sampler": 0}],
                    samplers=[{"magFilter": 9728}], floor=-0.6)
    preset = _preset(f)
    # straight down through a texel the test knows is cut out, and through one that is not
    hole = np.argwhere(leaf[..., 3] == 0)[0]              # (row, col): glTF u = (x + 1) / 2, v = (z + 1) / 2
    solid_ = np.argwhere(leaf[..., 3] == 255)[0]
    for (row, col), expect_y in ((hole, -0.6), (solid_, 0.0)):
        x, z = (col + 0.5) / 8 * 2 - 1, (row + 0.5) / 8 * 2 - 1
        hit = cast(preset, np.array([x, 2.0, z]), np.array([0.0, -1.0, 0.0]), t_min=0.0)
        assert hit is not None and abs(hit.point[1] - expect_y) < 1e-6, (row, col)


def test_obj_normal_map_and_emission(renderer, tmp_path):
    """OBJ/MTL: ``map_Bump -bm`` (as Blender writes it) and ``Ke`` x ``map_Ke``; OBJ's v is up."""
    from PIL import Image

    texel, c = _texel(_unit(TILT))
    Image.fromarray(solid(texel)).save(tmp_path / "n.png")
    Image.fromarray(solid([128, 200, 255, 255])).save(tmp_path / "e.png")
    (tmp_path / "m.mtl").write_text("newmtl m\nKd 0.6 0.6 0.6\nKe 0.3 0.2 0.1\nmap_Ke e.png\n"
                                    "map_Bump -bm 0.7 n.png\n")
    uv = sheet_uv()
    lines = ["mtllib m.mtl"] + [f"v {x} {y} {z}" for x, y, z in SHEET_P] + \
        [f"vt {u} {1 - v}" for u, v in uv] + ["vn 0 1 0", "usemtl m", "f 1/1/1 2/2/1 3/3/1", "f 1/1/1 3/3/1 4/4/1"]
    f = tmp_path / "sheet.obj"
    f.write_text("\n".join(lines) + "\n")
    preset = _preset(f)                                  # the map applies without the model's colours
    T, B = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, -1.0])      # dP/du, dP/dv (v up)
    n = _unit(T * c[0] * 0.7 + B * c[1] * 0.7 + np.array([0.0, 1.0, 0.0]) * c[2])
    img = renderer.render_image(preset, SIZE)
    assert _steps(img, _expected(preset, np.tile(n, (4, 1)))) <= 1
    assert _steps(img, _expected(preset, np.tile([0, 1, 0], (4, 1)))) >= 20
    lit = _preset(f, colors=True, exposure=-1.0)
    e = np.array([0.3, 0.2, 0.1]) * ref.srgb_decode(np.array([128, 200, 255]) / 255.0)
    expected = _expected(_preset(f, exposure=-1.0, material={"diffuse": [0.6] * 3}), np.tile(n, (4, 1)))
    expected.linear = expected.linear + np.where(expected.covered[..., None], e, 0.0)
    assert _steps(renderer.render_image(lit, SIZE), expected) <= 1
