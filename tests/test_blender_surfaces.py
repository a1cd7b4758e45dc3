"""Surfaces as Blender 4.5's glTF exporter writes them (tests/blender/surfaces.py): a normal
map with and without TANGENT, its UVs straight and turned; an emissive sheet (strength above
1: KHR_materials_emissive_strength); one- and two-sided sheets. Each file is read here with
pygltflib and Pillow, the expected normal and material derived from that reading, and the
render held to the float64 reference of the sheet built by hand (tests/test_surfaces.py)."""

from __future__ import annotations

import io
import json
import subprocess

import numpy as np
import pytest
from test_blender import _bpy_python
from test_surfaces import SIZE, _expected, _preset, _steps, _unit

from lighteditor import reference as ref

SCRIPT = __import__("pathlib").Path(__file__).resolve().parent / "blender" / "surfaces.py"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    exe = _bpy_python()
    out = tmp_path_factory.mktemp("blender_surfaces")
    r = subprocess.run([exe, str(SCRIPT), str(out)], capture_output=True, text=True, timeout=600)
    line = [x for x in r.stdout.splitlines() if x.startswith("FILES ")]
    assert line, f"Blender wrote nothing: {r.stderr[-2000:]}"
    return json.loads(line[0][6:])


def _read(path):
    """(positions, normals, faces, uv, tangents or None, the GLTF2) read with pygltflib."""
    import pygltflib

    g = pygltflib.GLTF2().load(path)
    blob = g.binary_blob()
    prim = g.meshes[0].primitives[0]

    def get(i, width, dtype=np.float32):
        a = g.accessors[i]
        v = g.bufferViews[a.bufferView]
        start = (v.byteOffset or 0) + (a.byteOffset or 0)
        n = a.count * width
        return np.frombuffer(blob, dtype, count=n, offset=start).reshape(a.count, width).astype(np.float64)

    ctype = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32}[g.accessors[prim.indices].componentType]
    faces = get(prim.indices, 1, ctype).astype(int).reshape(-1, 3)
    at = prim.attributes
    tang = get(at.TANGENT, 4) if at.TANGENT is not None else None
    return get(at.POSITION, 3), get(at.NORMAL, 3), faces, get(at.TEXCOORD_0, 2), tang, g


def _image(g, index):
    from PIL import Image

    img = g.images[g.textures[index].source]
    v = g.bufferViews[img.bufferView]
    raw = g.binary_blob()[v.byteOffset or 0: (v.byteOffset or 0) + v.byteLength]
    return np.asarray(Image.open(io.BytesIO(raw)).convert("RGBA"))


@pytest.mark.parametrize("name", ["normal_t1_r0", "normal_t0_r0", "normal_t1_r1", "normal_t0_r1"])
def test_blenders_normal_maps(renderer, files, name):
    P, N, faces, uv, tang, g = _read(files[name])
    nt = g.materials[0].normalTexture
    c = _image(g, nt.index)[0, 0, :3] / 255.0 * 2.0 - 1.0
    s = nt.scale if nt.scale is not None else 1.0
    n0 = _unit(N[0])
    if tang is not None:
        T, w = tang[0, :3], tang[0, 3]
        B = np.cross(n0, T) * w
    else:                                        # dP/du and up the image (-dP/dv: glTF's v runs down)
        a, b, d = faces[0]
        e1, e2 = P[b] - P[a], P[d] - P[a]
        d1, d2 = uv[b] - uv[a], uv[d] - uv[a]
        M = np.linalg.solve(np.array([[d1[0], d1[1]], [d2[0], d2[1]]]), np.array([e1, e2]))
        T, B = M[0], -M[1]
    expected_n = _unit(_unit(T) * c[0] * s + _unit(B) * c[1] * s + n0 * c[2])
    preset = _preset(files[name])
    img = renderer.render_image(preset, SIZE)
    assert _steps(img, _expected(preset, np.tile(expected_n, (len(P), 1)), faces, P)) <= 1
    assert _steps(img, _expected(preset, N, faces, P)) >= 20


def test_blenders_emission(renderer, files):
    P, N, faces, _, _, g = _read(files["emissive"])
    m = g.materials[0]
    strength = (m.extensions or {}).get("KHR_materials_emissive_strength", {}).get("emissiveStrength", 1.0)
    assert strength > 1.0
    e = np.array(m.emissiveFactor) * strength
    pbr = m.pbrMetallicRoughness
    rough = pbr.roughnessFactor
    alpha = rough * rough
    preset = _preset(files["emissive"], colors=True, exposure=-2.0)
    img = renderer.render_image(preset, SIZE)
    expect = _preset(files["emissive"], exposure=-2.0, material={
        "diffuse": list(np.array(pbr.baseColorFactor[:3]) * (1 - pbr.metallicFactor)),
        "specular": list(0.04 * (1 - pbr.metallicFactor) + np.array(pbr.baseColorFactor[:3]) * pbr.metallicFactor),
        "shininess": (2 / alpha ** 2 - 2) / 4})
    expected = _expected(expect, N, faces, P)
    plain = _steps(img, expected)
    expected.linear = expected.linear + np.where(expected.covered[..., None], e, 0.0)
    assert _steps(img, expected) <= 1 and plain >= 40


def test_blenders_sides(renderer, files):
    P, N, faces, _, _, g = _read(files["one_sided"])
    assert not g.materials[0].doubleSided
    preset = _preset(files["one_sided"], below=True)
    img = renderer.render_image(preset, SIZE)
    bg = np.round(ref.encode_srgb(np.array(preset.background)) * 255).astype(int)
    assert np.abs(img.astype(int) - bg).max() <= 1
    P, N, faces, _, _, g = _read(files["two_sided"])
    assert g.materials[0].doubleSided
    preset = _preset(files["two_sided"], below=True)
    img = renderer.render_image(preset, SIZE)
    assert _steps(img, _expected(preset, -N, faces[:, ::-1], P)) <= 1
