"""A ground under the user's model (issue 20): the square docs/preset-format.md defines, in
the format (version 3), drawn and shadowed as the float64 reference has it. The reference
reads the model with pygltflib (tests/test_normals.py's gltf_corners) and computes the
square from those vertices itself, so neither the loader nor scene/ground.py is shared."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.cli import main
from lighteditor.gpu.renderer import Renderer
from lighteditor.scene.presets import PresetError, dumps, loads
from test_normals import cube_authored, gltf_corners, quat, uv_sphere, write_glb

SIZE = (200, 120)


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    """A sphere over a tilted, moved cube under a parent node (transforms to apply)."""
    folder = tmp_path_factory.mktemp("ground")
    nodes = [{"children": [1, 2], "translation": [0.4, 0.7, -0.3]},
             {"mesh": 0, "rotation": quat((1, 0, 1), 30), "translation": [0.6, 0.0, 0.2], "scale": [0.8, 0.5, 1.2]},
             {"mesh": 1, "translation": [-0.6, 0.55, 0.3], "scale": [0.5, 0.5, 0.5]}]
    return write_glb(folder / "model.glb", [cube_authored(), uv_sphere(16, 24)], nodes, [0])


def preset(path, ground=True, shadows=True):
    doc = {"format": "lighteditor-preset", "version": 3, "name": "ground",
           "scene": {"model": str(path), "ground": ground},
           "camera": {"position": [3.2, 2.6, 4.0], "target": [0.3, 0.6, -0.1], "near": 0.05, "far": 100},
           "material": {"diffuse": [0.75, 0.75, 0.7], "specular": [0.3, 0.3, 0.3], "shininess": 24},
           "background": [0.02, 0.02, 0.03],
           "lights": [{"type": "ambient", "color": [0.04, 0.04, 0.04]},
                      {"type": "directional", "color": [0.6, 0.58, 0.55], "direction": [0.5, -1.0, -0.35],
                       "cast_shadows": shadows},
                      {"type": "point", "color": [0.5, 0.45, 0.4], "position": [-1.2, 2.6, 1.4], "cast_shadows": shadows,
                       "attenuation": {"constant": 1, "linear": 0.09, "quadratic": 0.032}},
                      {"type": "spot", "color": [0.3, 0.45, 0.9], "position": [1.8, 3.2, 1.6],
                       "direction": [-0.45, -1.0, -0.5], "inner_cone_deg": 30, "outer_cone_deg": 55,
                       "cast_shadows": shadows}]}
    return loads(json.dumps(doc))


def independent_square(P: np.ndarray) -> tuple[float, float, float, float]:
    lo, hi = P.min(axis=0), P.max(axis=0)
    return (0.5 * (lo[0] + hi[0]), 0.5 * (lo[2] + hi[2]), lo[1], max(5 * max(hi[0] - lo[0], hi[2] - lo[2]), 1e-3))


def test_ground_is_version_3_and_only_under_a_model(example_doc):
    example_doc["scene"] = {"model": "m.glb", "ground": True}
    with pytest.raises(PresetError, match=r'scene\.json: scene\.ground: needs "version": 3'):
        loads(json.dumps(example_doc), "scene.json")
    example_doc["version"] = 3
    p = loads(json.dumps(example_doc), "scene.json")
    assert p.ground and json.loads(dumps(p))["scene"] == {"model": "m.glb", "ground": True}
    example_doc["scene"]["ground"] = "yes"
    with pytest.raises(PresetError, match=r"scene\.ground: must be true or false"):
        loads(json.dumps(example_doc), "scene.json")
    example_doc["scene"] = {"model": "m.glb"}
    example_doc["version"] = 2
    assert not loads(json.dumps(example_doc)).ground                    # without the key: as today


def test_the_square_is_the_documented_one(gl_ctx, model):
    P, _ = gltf_corners(model)
    cx, cz, y, half = independent_square(P.reshape(-1, 3))
    r = Renderer(gl_ctx)
    g = r.scene_parts(preset(model)).ground
    assert abs(g.y - y) < 1e-6 and abs(g.centre[0] - cx) < 1e-6 and abs(g.centre[1] - cz) < 1e-6
    assert abs(g.half - half) < 1e-6 * half
    assert r.scene_parts(preset(model, ground=False)).ground is None
    from lighteditor.scene.ground import ground_under

    assert ground_under((0, 0, 0), (0, 5, 0)).half == 1e-3            # no x or z extent: the minimum


def test_model_on_a_ground_matches_the_reference_shadowed_ground_included(renderer, model):
    p = preset(model)
    P, N = gltf_corners(model)
    geom = ref.Geometry.of_triangles(P.reshape(-1, 3), N.reshape(-1, 3), np.arange(P.shape[0] * 3), ground=True)
    assert geom.ground == pytest.approx(independent_square(P.reshape(-1, 3)))
    expected = ref.render_scene(p, *SIZE, geometry=geom)
    img = renderer.render_image(p, SIZE, samples=1)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    compared = expected.reliable & expected.covered
    assert compared.mean() > 0.5
    assert diff[compared].max() <= 1
    # shadowed ground pixels are among those compared: the ground is much darker there
    lit = ref.render_scene(p, *SIZE, geometry=geom, shadows=False)
    hits = ref.primary_hits(p, geom, *SIZE)
    from lighteditor.scene.builtin import FLOOR_ID

    ground = hits.obj == FLOOR_ID
    shadowed = ground & compared & ((lit.image8.astype(int) - expected.image8.astype(int)).max(axis=-1) > 10)
    assert shadowed.sum() > 300
    # and the ground casts none: the model's underside is lit by nothing from below here,
    # but a light under the ground still reaches the model
    under = p.copy()
    under.lights = [under.lights[0], type(under.lights[2])(color=(0.8, 0.8, 0.8), position=(0.4, -1.0, 0.3),
                                                         cast_shadows=True)]
    below = ref.render_scene(under, *SIZE, geometry=geom)
    got = renderer.render_image(under, SIZE, samples=1)
    ok = below.reliable & below.covered
    assert np.abs(got.astype(int) - below.image8.astype(int)).max(axis=-1)[ok].max() <= 1


def test_relighting_a_model_on_a_ground_matches(gl_ctx, model):
    from lighteditor.bench import drag_light_index, run_drag
    from lighteditor.scene.lights import PointLight

    p = preset(model)
    for k in range(10):                                # enough lights for the relighter and culling
        p.lights.append(PointLight(color=(0.15, 0.1, 0.05), position=(-2 + 0.4 * k, 0.4, 2.0 - 0.3 * k),
                                   name=f"low {k}"))
    r = Renderer(gl_ctx)
    _, _, image, moved = run_drag(r, p, SIZE, 6, drag_light_index(p))
    assert r.stats.relights > 0
    P, N = gltf_corners(model)
    geom = ref.Geometry.of_triangles(P.reshape(-1, 3), N.reshape(-1, 3), np.arange(P.shape[0] * 3), ground=True)
    expected = ref.render_scene(moved, *SIZE, geometry=geom)
    ok = expected.reliable & expected.covered
    assert np.abs(image.astype(int) - expected.image8.astype(int)).max(axis=-1)[ok].max() <= 1


def test_picking_finds_the_ground(model):
    from lighteditor.placement.picking import pixel_ray, cast
    from lighteditor.scene.builtin import FLOOR_ID

    p = preset(model)
    origin, d = pixel_ray(p, 5, 110, SIZE)                 # a lower corner: the ground, not the model
    hit = cast(p, origin, d)
    P, _ = gltf_corners(model)
    assert hit is not None and hit.object_id == FLOOR_ID
    assert abs(hit.point[1] - P.reshape(-1, 3)[:, 1].min()) < 1e-6
    p.ground = False
    assert cast(p, origin, d) is None


def test_export_says_the_ground_is_left_out(model, tmp_path, capsys):
    f = tmp_path / "scene.json"
    f.write_text(dumps(preset(model)))
    assert main(["export-gltf", str(f), "-o", str(tmp_path / "lights.gltf")]) == 0
    assert "the ground under the model is not exported" in capsys.readouterr().err
    doc = json.loads((tmp_path / "lights.gltf").read_text())
    assert "meshes" not in doc or not doc["meshes"]


def test_open_model_puts_it_on_a_ground_that_shows_its_shadow(ed, model):
    from test_editor import frames

    st = ed.state
    assert ed.open_model(model)
    assert st.preset.scene == "model" and st.preset.ground
    for x in st.preset.lights:
        if hasattr(x, "cast_shadows"):
            x.cast_shadows = True
    st.changed_view()
    frames(ed, 3)
    parts = ed.renderer.scene_parts(st.preset)
    assert parts.ground is not None and parts.ground.half > 1.0
    # the camera frames the model, not the ground, and the ground reaches to the far plane
    c = st.preset.camera
    assert np.linalg.norm(np.subtract(c.position, c.target)) < parts.ground.half
    img = ed.renderer.render_image(st.preset, (160, 100))
    st.preset.ground = False
    bare = ed.renderer.render_image(st.preset, (160, 100))
    assert (np.abs(img.astype(int) - bare.astype(int)).max(axis=-1) > 10).mean() > 0.2   # the ground is drawn
    key_undo = st.preset.ground
    assert key_undo is False
