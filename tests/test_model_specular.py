"""The model's own specular (material.model_colors, issue 16): OBJ/MTL ``Ks`` and ``Ns`` as
written, glTF metallic-roughness through one mapping to Phong (docs/lighting-model.md),
the preset's where a mesh has none. The files are written here and their materials read
back independently (a few lines of MTL, the glTF JSON by pygltflib), then the GPU is held
to the float64 reference, with culling and relighting."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.gpu.renderer import Renderer
from lighteditor.io.models import load_mesh
from tests.test_model_colors import SIZE, ground_and_ball, many_lights, relit_drag, write
from tests.test_shadows import compare

trimesh = pytest.importorskip("trimesh")
pygltflib = pytest.importorskip("pygltflib")

MTL = """newmtl shiny
Kd 0.6 0.2 0.1
Ks 0.9 0.8 0.5
Ns 80
newmtl plain
Kd 0.2 0.5 0.3
newmtl rough
Kd 0.3 0.3 0.7
Ks 0.4 0.4 0.4
Ns 0.25
"""
# (base colour, metallic, roughness) per mesh of the glTF
PBR = [((0.13, 0.52, 0.21), 0.0, 0.45), ((0.81, 0.57, 0.29), 1.0, 0.3)]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    f = tmp_path_factory.mktemp("specular")
    ground, ball = ground_and_ball()
    ring = trimesh.creation.torus(major_radius=1.0, minor_radius=0.25, major_sections=24, minor_sections=10)
    ring.apply_translation((2.2, 0.25, 1.2))
    lines, base = ["mtllib s.mtl"], 0
    for mesh, name in ((ground, "plain"), (ball, "shiny"), (ring, "rough")):
        lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in mesh.vertices]
        lines += ["s 1", f"usemtl {name}"]
        lines += [f"f {a + 1 + base} {b + 1 + base} {c + 1 + base}" for a, b, c in mesh.faces]
        base += len(mesh.vertices)
    (f / "s.obj").write_text("\n".join(lines) + "\n")
    (f / "s.mtl").write_text(MTL)
    for mesh, (colour, _, _) in zip((ground, ball), PBR):
        mesh.visual = trimesh.visual.TextureVisuals(
            material=trimesh.visual.material.PBRMaterial(baseColorFactor=[*colour, 1.0]))
    trimesh.Scene([ground, ball]).export(f / "pbr.glb")
    doc = pygltflib.GLTF2().load(str(f / "pbr.glb"))
    for m in doc.materials:
        q = m.pbrMetallicRoughness.baseColorFactor[:3]
        colour, metal, rough = min(PBR, key=lambda x: abs(x[0][0] - q[0]))
        m.pbrMetallicRoughness.baseColorFactor = [*colour, 1.0]
        m.pbrMetallicRoughness.metallicFactor = metal
        m.pbrMetallicRoughness.roughnessFactor = rough
    doc.save(str(f / "pbr.glb"))
    return f


def read_mtl(text: str) -> dict[str, dict]:
    out, cur = {}, None
    for line in text.splitlines():
        t = line.split()
        if t and t[0] == "newmtl":
            cur = out.setdefault(t[1], {})
        elif t and cur is not None and t[0] in ("Kd", "Ks"):
            cur[t[0]] = [float(x) for x in t[1:4]]
        elif t and cur is not None and t[0] == "Ns":
            cur["Ns"] = float(t[1])
    return out


def test_obj_ks_and_ns_as_written(folder):
    mats = read_mtl((folder / "s.mtl").read_text())
    mesh = load_mesh(folder / "s.obj")
    got = {tuple(np.round(row.astype(float), 4)) for row in mesh.spec}
    shiny, rough = mats["shiny"], mats["rough"]
    assert got == {(-1.0, -1.0, -1.0, -1.0),                                   # "plain": the preset's
                   tuple(np.round([*shiny["Ks"], shiny["Ns"]], 4)),
                   tuple(np.round([*rough["Ks"], 1.0], 4))}                     # Ns 0.25 is read as 1
    assert mesh.ks_bound((0.3, 0.3, 0.3)).tolist() == pytest.approx([0.9, 0.8, 0.5])


def test_gltf_metallic_roughness_mapped_to_phong(folder):
    doc = pygltflib.GLTF2().load(str(folder / "pbr.glb"))
    expected = []
    for m in doc.materials:
        p = m.pbrMetallicRoughness
        base, metal, rough = np.array(p.baseColorFactor[:3]), p.metallicFactor, p.roughnessFactor
        alpha = rough ** 2
        expected.append((tuple(np.round(base * (1 - metal), 4)),
                         tuple(np.round([*(0.04 * (1 - metal) + base * metal),
                                         max(1.0, (2 / alpha ** 2 - 2) / 4)], 2))))
    mesh = load_mesh(folder / "pbr.glb")
    got = {(tuple(np.round(c.astype(float), 4)), tuple(np.round(s.astype(float), 2)))
           for c, s in zip(mesh.colors, mesh.spec)}
    assert got == set(expected)
    metal = [e for e in expected if e[0] == (0.0, 0.0, 0.0)]
    assert metal and metal[0][1][3] == pytest.approx((2 / 0.3 ** 4 - 2) / 4, rel=1e-4)


@pytest.mark.parametrize("model", ["s.obj", "pbr.glb"])
def test_own_specular_matches_the_reference_and_shows(renderer, folder, model):
    p = write(folder, model)
    _, img, _ = compare(renderer, p, size=SIZE, min_reliable=0.3)
    plain = write(folder, model, own=False)
    assert np.abs(renderer.render_image(plain, SIZE).astype(int) - img.astype(int)).max() > 20


def test_culling_with_own_specular_within_budget(gl_ctx, folder):
    p = write(folder, "s.obj")
    p.lights = many_lights(40)
    r = Renderer(gl_ctx, "culled")
    compare(r, p, size=SIZE, min_reliable=0.3)
    assert r.lists is not None


def test_relighting_with_own_specular(gl_ctx, folder):
    p = write(folder, "pbr.glb")
    p.lights = many_lights(24, seed=4)
    r, relit = relit_drag(gl_ctx, p, 2, 4)
    assert r.stats.relights >= 4
    assert np.abs(relit.astype(int) - Renderer(gl_ctx).render_image(p, SIZE).astype(int)).max() <= 1
    expected = ref.render_scene(p, *SIZE)
    diff = np.abs(relit.astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert diff[expected.reliable].max() <= 1
    assert math.isfinite(float(expected.linear.max()))


def test_a_material_with_only_ks_keeps_the_presets_diffuse(tmp_path):
    (tmp_path / "k.mtl").write_text("newmtl k\nKs 0.5 0.5 0.5\n")
    (tmp_path / "k.obj").write_text("mtllib k.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl k\nf 1 2 3\n")
    mesh = load_mesh(tmp_path / "k.obj")
    assert (mesh.tex[:, 3] == 0).all()                     # kd: the preset's
    assert mesh.spec[:, :3].tolist() == [[0.5, 0.5, 0.5]] * 3 and (mesh.spec[:, 3] == -1).all()
    assert json.loads(json.dumps(mesh.notes)) == []
