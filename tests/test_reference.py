"""The float64 reference against closed-form values."""

import math

import numpy as np
import pytest

from lighteditor import reference as ref
from lighteditor.scene.attenuation import OGRE_TABLE
from lighteditor.scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    Material,
    PointLight,
    Preset,
    SpotLight,
)

P0 = np.array([[0.0, 0.0, 0.0]])
N0 = np.array([[0.0, 1.0, 0.0]])
MAT = Material(diffuse=(0.6, 0.5, 0.4), specular=(0.3, 0.2, 0.1), shininess=16)


def preset(*lights, eye=(0.0, 10.0, 0.0)):
    return Preset(scene="plane", camera=Camera(position=eye, target=(0, 0, 0), up=(0, 0, -1)),
                  material=MAT, lights=list(lights))


def test_ambient_is_intensity_color_kd():
    c = ref.shade(preset(AmbientLight(color=(0.5, 1.0, 0.2), intensity=2.0)), P0, N0)
    assert np.allclose(c, [[0.6, 1.0, 0.16]])


def test_directional_head_on_gives_kd_plus_ks():
    c = ref.shade(preset(DirectionalLight(color=(1, 1, 1), direction=(0, -3, 0))), P0, N0)
    assert np.allclose(c, [[0.9, 0.7, 0.5]])


def test_directional_at_60_degrees_and_behind():
    d = (math.sin(math.radians(60)), -math.cos(math.radians(60)), 0.0)
    c = ref.shade(preset(DirectionalLight(color=(1, 1, 1), direction=d)), P0, N0)
    # diffuse cos 60 = 0.5; R points away at 60 deg from V (straight up): spec = 0.5^16
    assert np.allclose(c, [np.multiply(MAT.diffuse, 0.5) + np.multiply(MAT.specular, 0.5**16)])
    c = ref.shade(preset(DirectionalLight(color=(1, 1, 1), direction=(0, 1, 0))), P0, N0)
    assert np.all(c == 0.0)


@pytest.mark.parametrize("row", OGRE_TABLE, ids=lambda r: f"ogre{r.distance}")
def test_point_at_the_ogre_rows_distance(row):
    att = Attenuation(row.constant, row.linear, row.quadratic)
    light = PointLight(color=(1, 1, 1), position=(0, row.distance, 0), attenuation=att)
    c = ref.shade(preset(light, eye=(0, 2 * row.distance, 0)), P0, N0)
    expected = 1.0 / (1.0 + row.linear * row.distance + row.quadratic * row.distance**2)
    assert np.allclose(c, [np.add(MAT.diffuse, MAT.specular) * expected], rtol=1e-12)


def test_spot_factor_at_cone_edges():
    ci, co = math.cos(math.radians(12.5)), math.cos(math.radians(17.5))
    f = ref.spot_factor(np.array([1.0, ci, co, 0.5 * (ci + co), co - 1e-9]), 25, 35)
    assert np.allclose(f, [1.0, 1.0, 0.0, 0.5, 0.0])
    hard = ref.spot_factor(np.array([co, co - 1e-9, 1.0]), 35, 35)
    assert list(hard) == [1.0, 0.0, 1.0]


def test_spot_on_the_floor_at_angles():
    # a spot straight down from height h lights the point at angle a off its axis:
    # inside the inner cone like the same point light, outside the outer one not at all
    h = 4.0
    for angle, expected in ((0.0, 1.0), (12.0, 1.0), (17.6, 0.0), (30.0, 0.0)):
        pos = (h * math.tan(math.radians(angle)), h, 0.0)
        att = Attenuation(1, 0.1, 0.01)
        s = SpotLight(color=(1, 1, 1), position=pos, direction=(0, -1, 0), attenuation=att,
                      inner_cone_deg=25, outer_cone_deg=35)
        pt = PointLight(color=(1, 1, 1), position=pos, attenuation=att)
        c_spot = ref.shade(preset(s, eye=(0, 100, 0)), P0, N0)
        c_point = ref.shade(preset(pt, eye=(0, 100, 0)), P0, N0)
        assert c_point[0, 0] > 0.01
        assert np.allclose(c_spot, expected * c_point, rtol=1e-12, atol=0)


def test_light_on_the_surface_uses_normal_and_constant():
    light = PointLight(color=(1, 1, 1), position=(0, 0, 0), attenuation=Attenuation(2.0, 5, 5))
    c = ref.shade(preset(light), P0, N0)
    assert np.allclose(c, [np.add(MAT.diffuse, MAT.specular) / 2.0])
    assert np.all(np.isfinite(c))


def test_light_below_surface_is_dark():
    light = PointLight(color=(1, 1, 1), position=(0, -1, 0))
    assert np.all(ref.shade(preset(light), P0, N0) == 0.0)


def test_disabled_and_black_lights_add_nothing():
    lights = [DirectionalLight(color=(1, 1, 1), direction=(0, -1, 0), enabled=False),
              PointLight(color=(0, 0, 0), position=(0, 1, 0)),
              PointLight(color=(1, 1, 1), intensity=0.0, position=(0, 1, 0))]
    assert np.all(ref.shade(preset(*lights), P0, N0) == 0.0)


def test_srgb_transfer_function():
    x = np.array([0.0, 0.0031308, 0.5, 1.0, 0.001])
    y = ref.encode_srgb(x)
    assert y[0] == 0.0 and abs(y[3] - 1.0) < 1e-12
    assert abs(y[1] - 0.0031308 * 12.92) < 1e-6
    assert abs(y[2] - (1.055 * 0.5 ** (1 / 2.4) - 0.055)) < 1e-15
    assert abs(y[4] - 0.01292) < 1e-15
    assert np.array_equal(ref.to_8bit(ref.encode(np.array([-1.0, 2.0]), "linear")), [0, 255])


def test_pixel_rays_centre_looks_at_target():
    p = preset(eye=(3.0, 4.0, 5.0))
    p.camera.up = (0, 1, 0)
    rays = ref.pixel_rays(p, 2, 2)
    centre = rays.mean(axis=(0, 1))
    fwd = -np.array([3.0, 4.0, 5.0]) / math.sqrt(50)
    assert np.allclose(centre / np.linalg.norm(centre), fwd)
