"""Placing lights by their effect (issue 17): picking against the float64 reference's own
ray caster, and the exactness of each tool on the plane, the showcase and a model."""

from __future__ import annotations

import math

import numpy as np
import pytest

import lighteditor as le
from lighteditor import reference as ref
from lighteditor.placement.picking import pick, pixel_ray
from lighteditor.placement.tools import directional_anchor
from lighteditor.scene.builtin import BUILTIN

SIZE = (160, 90)


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def showcase(*lights, eye=(6.0, 5.0, 9.0), target=(0.0, 0.5, 0.0)) -> le.Preset:
    return le.Preset(scene="showcase", camera=le.Camera(position=eye, target=target),
                     material=le.Material(diffuse=(0.5, 0.5, 0.5), specular=(0.5, 0.5, 0.5), shininess=64),
                     lights=list(lights))


def plane(*lights) -> le.Preset:
    return le.Preset(scene="plane", camera=le.Camera(position=(0.0, 6.0, 12.0)),
                     material=le.Material(diffuse=(0.0, 0.0, 0.0), specular=(1.0, 1.0, 1.0), shininess=900),
                     background=(0.0, 0.0, 0.0), lights=list(lights))


def point(pos=(3.0, 4.0, 1.0), **kw):
    return le.PointLight(position=pos, attenuation=le.Attenuation(1.0, 0.0, 0.0), **kw)


def spot(pos=(-2.0, 5.0, 2.0), **kw):
    return le.SpotLight(position=pos, direction=(0.3, -1.0, -0.2), inner_cone_deg=30, outer_cone_deg=50,
                        attenuation=le.Attenuation(1.0, 0.0, 0.0), **kw)


# ---- picking -------------------------------------------------------------------------------
def test_picking_agrees_with_the_reference_ray_caster():
    p = showcase(point())
    hits = ref.primary_hits(p, ref.Geometry.of(p), *SIZE)
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(200):
        i, j = int(rng.integers(0, SIZE[1])), int(rng.integers(0, SIZE[0]))
        hit = pick(p, j + 0.5, i + 0.5, SIZE)
        if hits.obj[i, j] < 0:
            assert hit is None
            continue
        assert hit is not None and hit.object_id == hits.obj[i, j]
        assert np.abs(hit.point - hits.P[i, j]).max() < 1e-9
        assert np.abs(hit.normal - hits.N[i, j]).max() < 1e-9
        checked += 1
    assert checked > 100


def test_pixel_rays_are_the_reference_pixel_centres():
    p = showcase(point())
    rays = ref.pixel_rays(p, *SIZE)
    for i, j in ((0, 0), (44, 80), (89, 159)):
        _, d = pixel_ray(p, j + 0.5, i + 0.5, SIZE)
        assert np.abs(d - _unit(rays[i, j])).max() < 1e-12


# ---- the tools, exactly ------------------------------------------------------------------
def _view(p, P):
    return _unit(np.asarray(p.camera.position) - P)


def _pixel_of(p, world) -> tuple[float, float]:
    """The continuous pixel of a world point (the inverse of pixel_ray)."""
    from lighteditor.scene import camera as cam

    r, u, b = cam.basis(p.camera)
    d = np.asarray(world, dtype=np.float64) - cam.eye(p.camera)
    z = -float(d @ b)
    t = math.tan(math.radians(p.camera.fov_y_deg) / 2)
    x = (float(d @ r) / z / (t * SIZE[0] / SIZE[1]) + 1) / 2 * SIZE[0]
    y = (1 - float(d @ u) / z / t) / 2 * SIZE[1]
    return x, y


@pytest.mark.parametrize("scene", ["plane", "showcase sphere", "showcase box"])
@pytest.mark.parametrize("kind", ["point", "spot", "directional"])
def test_specular_mirrors_the_view_and_keeps_the_distance(scene, kind):
    light = {"point": point(), "spot": spot(), "directional": le.DirectionalLight(direction=(0.2, -1, 0.1))}[kind]
    p = plane(light) if scene == "plane" else showcase(light)
    at = {"plane": (60.5, 60.5), "showcase sphere": _pixel_of(p, (0.0, 1.9, 0.4)),
          "showcase box": _pixel_of(p, (3.5, 1.0, 1.7))}[scene]
    hit = pick(p, *at, SIZE)
    assert hit is not None
    q = le.place_light(p, 0, "specular", at, SIZE)
    V, N = _view(p, hit.point), hit.normal
    new = q.lights[0]
    if kind == "directional":
        L = -_unit(new.direction)
    else:
        L = _unit(np.asarray(new.position) - hit.point)
        assert np.linalg.norm(np.asarray(new.position) - hit.point) == pytest.approx(
            np.linalg.norm(np.asarray(light.position) - hit.point), rel=1e-12)
    assert np.abs(2 * np.dot(N, L) * N - L - V).max() < 1e-9
    if kind == "spot":
        assert np.abs(_unit(new.direction) + L).max() < 1e-9          # it aims at the point
    assert p.lights[0] == light                                          # the input is unchanged


@pytest.mark.parametrize("kind", ["point", "spot", "directional"])
def test_diffuse_puts_the_light_on_the_normal(kind):
    light = {"point": point(), "spot": spot(), "directional": le.DirectionalLight(direction=(0.2, -1, 0.1))}[kind]
    p = showcase(light)
    at = _pixel_of(p, (-1.5, 0.8, 3.1))                                 # the small sphere
    hit = pick(p, *at, SIZE)
    q = le.place_light(p, 0, "diffuse", at, SIZE).lights[0]
    L = -_unit(q.direction) if kind == "directional" else _unit(np.asarray(q.position) - hit.point)
    assert np.abs(L - hit.normal).max() < 1e-9


def test_target_aims_a_spot_and_a_directional_light():
    p = showcase(spot(), le.DirectionalLight(direction=(0.2, -1, 0.1)))
    at = (100.5, 60.5)
    hit = pick(p, *at, SIZE)
    s = le.place_light(p, 0, "target", at, SIZE).lights[0]
    assert np.abs(_unit(s.direction) - _unit(hit.point - np.asarray(s.position))).max() < 1e-12
    assert s.position == p.lights[0].position
    d = le.place_light(p, 1, "target", at, SIZE).lights[1]
    anchor = directional_anchor(p.lights[1], p)
    assert np.abs(_unit(d.direction) - _unit(hit.point - anchor)).max() < 1e-12


@pytest.mark.parametrize("kind", ["point", "spot", "directional"])
def test_shadow_lines_up_light_occluder_and_shadow_and_it_is_dark_there(renderer, kind):
    box = BUILTIN["showcase"].boxes[0]                     # (-3, 0.75, -1), edge 1.5
    light = {"point": point(cast_shadows=True), "spot": spot(cast_shadows=True),
             "directional": le.DirectionalLight(direction=(0.2, -1, 0.1), cast_shadows=True)}[kind]
    p = showcase(le.AmbientLight(color=(0.05, 0.05, 0.05)), light, eye=(2.0, 7.0, 9.0), target=(-2.5, 0.0, -1.0))
    occluder = _pixel_of(p, (box.centre[0], box.hi[1], box.centre[2]))      # the top of the box
    shadow = _pixel_of(p, (-1.2, 0.0, 0.6))                                  # the floor beside it
    O, S = pick(p, *occluder, SIZE), pick(p, *shadow, SIZE)
    assert O.object_id == BUILTIN["showcase"].box_id(0) and S.object_id == 0
    q = le.place_light(p, 1, "shadow", (occluder, shadow), SIZE)
    new = q.lights[1]
    if kind == "directional":
        assert np.abs(_unit(new.direction) - _unit(S.point - O.point)).max() < 1e-12
    else:
        a, b = np.asarray(new.position) - O.point, S.point - O.point
        assert np.linalg.norm(np.cross(_unit(a), _unit(b))) < 1e-9 and np.dot(a, b) < 0   # one line, past O
        assert np.linalg.norm(a) == pytest.approx(np.linalg.norm(np.asarray(light.position) - O.point))
    if kind == "spot":
        new.outer_cone_deg = 120.0                         # the whole box and floor in its cone
        new.inner_cone_deg = 110.0
    img = renderer.render_image(q, SIZE, samples=1).astype(int)
    unlit = q.copy()
    unlit.lights[1].enabled = False
    dark = renderer.render_image(unlit, SIZE, samples=1).astype(int)
    x, y = int(shadow[0]), int(shadow[1])
    assert np.abs(img[y, x] - dark[y, x]).max() <= 1                 # the shadow point gets none of it
    q.lights[1].cast_shadows = False
    assert (renderer.render_image(q, SIZE, samples=1).astype(int)[y, x] - dark[y, x]).max() > 10


def test_specular_highlight_lands_on_the_clicked_pixel(renderer):
    p = plane(point((2.0, 3.0, -1.0)))
    for at in ((40.5, 50.5), (120.5, 70.5), (81.5, 40.5)):
        q = le.place_light(p, 0, "specular", at, SIZE)
        img = renderer.render_float(q, SIZE, samples=1)[..., 0]
        y, x = divmod(int(np.argmax(img)), SIZE[0])
        assert abs(x + 0.5 - at[0]) <= 1 and abs(y + 0.5 - at[1]) <= 1, (at, (x, y))


def test_placement_on_a_model(tmp_path):
    from lighteditor.bench.model import sphere_glb

    sphere_glb(tmp_path / "ball.glb", 4000)
    p = le.Preset(scene="model", model=str(tmp_path / "ball.glb"),
                  camera=le.Camera(position=(0.5, 1.0, 3.5), target=(0.0, 0.0, 0.0)), lights=[point((2.0, 2.0, 2.0))])
    at = (90.5, 40.5)
    hit = pick(p, *at, SIZE)
    assert hit is not None and abs(np.linalg.norm(hit.point) - 1.0) < 2e-3     # on the unit sphere
    assert np.abs(hit.normal - _unit(hit.point)).max() < 5e-3                   # the interpolated normal
    q = le.place_light(p, 0, "specular", at, SIZE).lights[0]
    L = _unit(np.asarray(q.position) - hit.point)
    assert np.abs(2 * np.dot(hit.normal, L) * hit.normal - L - _view(p, hit.point)).max() < 1e-9
    d = le.place_light(p, 0, "diffuse", at, SIZE).lights[0]
    assert np.abs(_unit(np.asarray(d.position) - hit.point) - hit.normal).max() < 1e-9


def test_clear_errors():
    p = plane(le.AmbientLight(), point())
    with pytest.raises(ValueError, match=r"pixel \(80\.5, 1\.5\) of 160x90 hits nothing"):
        le.place_light(p, 1, "specular", (80.5, 1.5), SIZE)
    with pytest.raises(ValueError, match="light 0 is ambient"):
        le.place_light(p, 0, "diffuse", (80.5, 60.5), SIZE)
    with pytest.raises(ValueError, match="target aims a spot, directional, rect or disk light; light 1 is a point light"):
        le.place_light(p, 1, "target", (80.5, 60.5), SIZE)
    with pytest.raises(ValueError, match="mode must be one of"):
        le.place_light(p, 1, "glow", (80.5, 60.5), SIZE)
    with pytest.raises(ValueError, match="no light 5"):
        le.place_light(p, 5, "diffuse", (80.5, 60.5), SIZE)
    with pytest.raises(ValueError, match=r"size must be \(width, height\) in whole pixels > 0"):
        le.place_light(p, 1, "diffuse", (80.5, 60.5), (0, 90))
    with pytest.raises(ValueError, match="shadow: at must be"):
        le.place_light(p, 1, "shadow", (80.5, 60.5), SIZE)
