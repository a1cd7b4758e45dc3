"""The model's own colours (material.model_colors): glTF baseColorFactor / baseColorTexture
and OBJ/MTL Kd / map_Kd per mesh, on the GPU against the float64 reference, the fallback
to the preset's diffuse, culling and incremental relighting with per-fragment kd."""

from __future__ import annotations

import json
import random

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.gpu.renderer import Renderer, read_rgb8
from lighteditor.io.models import load_mesh, srgb_decode
from lighteditor.io.preset_files import load
from lighteditor.scene.lights import AmbientLight, Attenuation, PointLight, SpotLight
from tests.test_shadows import compare

trimesh = pytest.importorskip("trimesh")
SIZE = (160, 96)
GREEN, RED = (0.13, 0.52, 0.21), (0.81, 0.17, 0.09)


def preset_doc(model: str, own: bool = True, **extra) -> dict:
    return {"format": "lighteditor-preset", "version": 2, "scene": {"model": model},
            "camera": {"position": [4, 4.5, 6], "target": [0, 0.5, 0]},
            "material": {"diffuse": [0.8, 0.8, 0.8], "specular": [0.3, 0.3, 0.3], "shininess": 24,
                         "model_colors": own},
            "lights": [{"type": "ambient", "color": [0.04, 0.04, 0.04]},
                       {"type": "point", "color": [1, 0.9, 0.8], "position": [-2, 4, 1], "cast_shadows": True,
                        "attenuation": {"constant": 1, "linear": 0.09, "quadratic": 0.032}},
                       {"type": "directional", "color": [0.3, 0.3, 0.4], "direction": [0.5, -1, -0.3]},
                       {"type": "spot", "color": [0.3, 0.5, 1], "position": [3, 4, 3],
                        "direction": [-0.5, -1, -0.5],
                        "inner_cone_deg": 30, "outer_cone_deg": 50}], **extra}


def write(folder, model: str, own: bool = True):
    path = folder / f"{model}.json"
    path.write_text(json.dumps(preset_doc(model, own)))
    return load(path)


def ground_and_ball():
    ground = trimesh.creation.box(extents=(6, 0.2, 6))
    ground.apply_translation((0, -0.1, 0))
    ball = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    ball.apply_translation((0, 1.0, 0))
    return ground, ball


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    from PIL import Image

    f = tmp_path_factory.mktemp("colours")
    ground, ball = ground_and_ball()
    for mesh, c in ((ground, GREEN), (ball, RED)):
        mesh.visual = trimesh.visual.TextureVisuals(
            material=trimesh.visual.material.PBRMaterial(baseColorFactor=[*c, 1.0]))
    trimesh.Scene([ground, ball]).export(f / "two.glb")
    # trimesh writes factors as 8 bits; put exact floats in the file, as other tools write them
    import pygltflib

    doc = pygltflib.GLTF2().load(str(f / "two.glb"))
    for m in doc.materials:
        q = np.asarray(m.pbrMetallicRoughness.baseColorFactor[:3])
        m.pbrMetallicRoughness.baseColorFactor = [*(GREEN if abs(q[0] - GREEN[0]) < 0.01 else RED), 1.0]
        m.pbrMetallicRoughness.metallicFactor = 0.0      # dielectrics (trimesh leaves glTF's default, metal)
        m.pbrMetallicRoughness.roughnessFactor = 0.5
    doc.save(str(f / "two.glb"))
    # OBJ + MTL: the same two meshes by material, Kd
    ground.visual = trimesh.visual.ColorVisuals(ground)
    ball.visual = trimesh.visual.ColorVisuals(ball)
    lines = ["mtllib two.mtl"]
    base = 0
    for mesh, name in ((ground, "floor"), (ball, "ball")):
        lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in mesh.vertices]
        lines.append(f"usemtl {name}")
        lines += [f"f {a + 1 + base} {b + 1 + base} {c + 1 + base}" for a, b, c in mesh.faces]
        base += len(mesh.vertices)
    (f / "two.obj").write_text("\n".join(lines) + "\n")
    (f / "two.mtl").write_text("newmtl floor\nKd 0.27 0.33 0.61\nnewmtl ball\nKd 0.9 0.75 0.12\n")
    # textured: a floor quad whose UVs repeat a 5x4 texture twice, and a ball with a factor only
    rng = np.random.default_rng(3)
    Image.fromarray(rng.integers(0, 256, (4, 5, 3), dtype=np.uint8)).save(f / "checks.png")
    quad = ["v -3 0 -3", "v 3 0 -3", "v 3 0 3", "v -3 0 3", "vt 0 2", "vt 2 2", "vt 2 0", "vt 0 0",
            "vn 0 1 0"]
    lines = ["mtllib tex.mtl", *quad, "usemtl checks", "f 1/1/1 3/3/1 2/2/1", "f 1/1/1 4/4/1 3/3/1"]
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in ball.vertices]
    lines.append("usemtl red")
    lines += [f"f {a + 5} {b + 5} {c + 5}" for a, b, c in ball.faces]
    (f / "tex.obj").write_text("\n".join(lines) + "\n")
    (f / "tex.mtl").write_text("newmtl checks\nKd 0.9 0.8 1.0\nmap_Kd checks.png\n"
                               "newmtl red\nKd 0.7 0.2 0.1\n")
    # no materials at all, and one mesh with a material beside one without
    bare_ground, bare_ball = ground_and_ball()
    trimesh.Scene([bare_ground, bare_ball]).export(f / "bare.glb")
    half = bare_ball.copy()
    half.visual = trimesh.visual.TextureVisuals(
        material=trimesh.visual.material.PBRMaterial(baseColorFactor=[0.2, 0.4, 0.9, 1.0]))
    trimesh.Scene([bare_ground, half]).export(f / "half.glb")
    doc = pygltflib.GLTF2().load(str(f / "half.glb"))
    for m in doc.materials:
        m.pbrMetallicRoughness.metallicFactor = 0.0
    doc.save(str(f / "half.glb"))
    return f


def test_gltf_factors_are_read_exactly_per_mesh(folder):
    mesh = load_mesh(folder / "two.glb")
    got = {tuple(np.round(c, 6)) for c in np.unique(mesh.colors, axis=0)}
    assert got == {tuple(np.round(np.float32(GREEN), 6)), tuple(np.round(np.float32(RED), 6))}
    assert (mesh.tex[:, 3] == 1).all() and (mesh.tex[:, 1] == 0).all() and not mesh.fallback
    assert np.allclose(mesh.kd_bounds((0.8,) * 3)[0], np.minimum(GREEN, RED))
    assert np.allclose(mesh.kd_bounds((0.8,) * 3)[1], np.maximum(GREEN, RED))


@pytest.mark.parametrize("model", ["two.glb", "two.obj"])
def test_meshes_drawn_with_their_own_colours_match_the_reference(renderer, folder, model):
    p = write(folder, model)
    _, img, _ = compare(renderer, p, size=SIZE)
    p.material.model_colors = False
    renderer.mark_dirty()
    plain = renderer.render_image(p, SIZE)
    # the ball is red (glTF) or yellow (OBJ) where the preset's grey is grey
    y, x = 30, 80
    assert img[y, x, 0] > img[y, x, 2] + 40 and abs(int(plain[y, x, 0]) - int(plain[y, x, 2])) < 40


def test_textures_sampled_and_decoded(renderer, folder):
    mesh = load_mesh(folder / "tex.obj")
    assert mesh.texels is not None and len(mesh.texels) == 20
    # OBJ's v is up: vt (0.1, 0.875) is the top-left texel; Kd times the decoded texel
    from PIL import Image

    img = np.asarray(Image.open(folder / "checks.png").convert("RGB"))
    quad = int(np.argmax(mesh.tex[:, 1] > 0))
    tri = np.array([[quad, quad, quad]])
    mesh.uvs[quad] = (0.1, 0.875)
    kd = ref.model_kd(mesh, tri, np.zeros((1, 2)), (0.5, 0.5, 0.5))
    assert np.allclose(kd[0], np.array([0.9, 0.8, 1.0]) * srgb_decode(img[0, 0] / 255.0))
    p = write(folder, "tex.obj")
    p.camera.position, p.camera.target = (0.5, 7.0, 3.0), (0.0, 0.0, 0.0)
    compare(renderer, p, size=SIZE)


def test_without_materials_the_preset_diffuse(renderer, folder):
    assert load_mesh(folder / "bare.glb").colors is None
    p = write(folder, "bare.glb")
    own = renderer.render_image(p, SIZE)
    p.material.model_colors = False
    renderer.mark_dirty()
    assert np.array_equal(own, renderer.render_image(p, SIZE))
    mixed = load_mesh(folder / "half.glb")
    assert mixed.fallback and set(np.unique(mixed.tex[:, 3])) == {0, 1}
    q = write(folder, "half.glb")
    q.material.diffuse = (0.6, 0.5, 0.3)
    compare(renderer, q, size=SIZE)


def many_lights(n: int, seed: int = 7):
    rnd = random.Random(seed)
    out = [AmbientLight(color=(0.02, 0.02, 0.02))]
    for k in range(n):
        pos = (rnd.uniform(-4, 4), rnd.uniform(0.5, 3.0), rnd.uniform(-4, 4))
        col = (rnd.uniform(0.2, 1), rnd.uniform(0.2, 1), rnd.uniform(0.2, 1))
        att = Attenuation.ogre(rnd.choice((7, 13, 20)))
        if k % 3:
            out.append(PointLight(color=col, intensity=1.5, position=pos, attenuation=att))
        else:
            out.append(SpotLight(color=col, intensity=2.0, position=pos, attenuation=att,
                                 direction=(rnd.uniform(-0.5, 0.5), -1, rnd.uniform(-0.5, 0.5)),
                                 inner_cone_deg=30, outer_cone_deg=45))
    return out


def test_culling_many_lights_within_budget(gl_ctx, folder):
    p = write(folder, "tex.obj")
    p.lights = many_lights(40)
    r = Renderer(gl_ctx, "culled")
    compare(r, p, size=SIZE, min_reliable=0.3)
    assert r.lists is not None and r.stats.culls >= 1


def relit_drag(gl_ctx, p, k: int, steps: int):
    """Drag light ``k`` ``steps`` times through relighting; (the renderer, the image shown)."""
    r = Renderer(gl_ctx)
    r.draw_edit(p, SIZE)
    x0 = p.lights[k].position
    for i in range(1, steps + 1):
        p.lights[k].position = (x0[0] + 0.3 * i, x0[1], x0[2] - 0.2 * i)
        r.draw_edit(p, SIZE, {k})
    out = r.offscreen_target(SIZE)
    r.encode_to(out, p.encoding)
    return r, read_rgb8(out)


def test_relighting_uses_the_colours_of_the_deep_framebuffer(gl_ctx, folder):
    p = write(folder, "tex.obj")
    p.lights = many_lights(24, seed=2)
    r, relit = relit_drag(gl_ctx, p, 5, 5)
    assert r.stats.relights >= 5 and r.stats.rebuilds == 1
    full = Renderer(gl_ctx).render_image(p, SIZE)
    assert np.abs(relit.astype(int) - full.astype(int)).max() <= 1
    expected = ref.render_scene(p, *SIZE)
    diff = np.abs(relit.astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert diff[expected.reliable].max() <= 1


def test_bounds_take_the_largest_kd_up_and_the_smallest_down():
    from lighteditor.gpu.culling import Culler, _bounds, floor_grid
    from lighteditor.gpu.one_light_bounds import OneLightBounds
    from lighteditor.scene.lights import Material

    pieces = floor_grid(4.0, 4)
    m = Material(diffuse=(0.5, 0.5, 0.5))
    light = PointLight(color=(1, 1, 1), position=(0.5, 1.0, 0.2))
    flat = np.any(pieces.normal != 0, axis=1)[None]
    up0, low0 = _bounds("point", [light], pieces, m, np.array([0.0, 5.0, 5.0]), flat)
    kd = (np.array([0.1, 0.2, 0.05]), np.array([0.9, 0.7, 0.95]))
    up, low = _bounds("point", [light], pieces, m, np.array([0.0, 5.0, 5.0]), flat, kd_range=kd)
    assert (up > up0).all() and (low < low0).all() and (low > 0).any()
    one = OneLightBounds(pieces, m, (0, 5, 5), kd[1]).up(light, "point")
    assert np.allclose(one, up[0])
    lists = Culler().cull([AmbientLight(color=(0.1,) * 3)], m, "srgb", pieces, kd_range=kd)
    assert np.allclose(lists.kept_low, 0.1 * 0.05)        # the ambient lower bound: the smallest kd
