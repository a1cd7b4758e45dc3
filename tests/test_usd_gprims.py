"""USD's implicit surfaces and point instancers drawn (issue 44, io/usd/gprims.py and
io/usd/instancer.py): each shape where usd-core's own bounds put it, its tessellation within
its stated depth of the true surface, and the built-in showcase written as a stage of a
Plane, Cubes and Spheres drawn as the showcase's exact ray-cast spheres are, within 1 code
at every pixel, outlines too (a coarser tessellation is far off)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import lighteditor as le
from lighteditor.io.preset_files import load
from lighteditor.io.resources import data_dir
from lighteditor.io.usd import gprims, mesh
from lighteditor.io.usd.mesh import usd_parts
from lighteditor.reference.encode import encode
from lighteditor.scene.builtin import BUILTIN
from lighteditor.scene.lights import PointLight

pxr = pytest.importorskip("pxr")
from pxr import Gf, Usd, UsdGeom, Vt  # noqa: E402

SHAPES = [("Cube", None, {"size": 1.5}), ("Sphere", None, {"radius": 0.7}), ("Plane", "X", {"width": 2, "length": 3}),
          ("Plane", "Z", {}), ("Cylinder", "X", {"height": 3, "radius": 0.4}), ("Cone", "Y", {"height": 1.2}),
          ("Cone", "Z", {}), ("Capsule", "X", {"height": 2, "radius": 0.3}), ("Capsule", "Y", {}),
          ("Cylinder_1", "Z", {"radiusTop": 0.2, "radiusBottom": 0.6})]


def _codes(a):
    return np.round(encode(np.clip(a, 0.0, 1.0), "srgb") * 255.0)


def _define(stage, path, kind, axis, attrs, at=(0.0, 0.0, 0.0)):
    g = getattr(UsdGeom, kind).Define(stage, path)
    if axis:
        g.GetAxisAttr().Set(axis)
    for name, v in attrs.items():
        g.GetPrim().GetAttribute(name).Set(float(v))
    UsdGeom.XformCommonAPI(g).SetTranslate(Gf.Vec3d(*at))
    return g


@pytest.mark.parametrize("kind,axis,attrs", SHAPES, ids=[f"{k}-{a}-{len(d)}" for k, a, d in SHAPES])
def test_each_shape_is_where_usd_bounds_it_and_on_its_surface(tmp_path, kind, axis, attrs):
    path = tmp_path / "one.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, "Y")
    g = _define(stage, "/shape", kind, axis, attrs, at=(1.0, 2.0, -3.0))
    stage.Save()
    notes = []
    (pos, nrm, tri, *_), = usd_parts(path, notes)
    box = UsdGeom.BBoxCache(Usd.TimeCode.Default(), ["default"]).ComputeWorldBound(g.GetPrim()).ComputeAlignedRange()
    assert np.allclose(pos.min(0), box.GetMin(), atol=1e-6) and np.allclose(pos.max(0), box.GetMax(), atol=1e-6), \
        (pos.min(0), pos.max(0), box)
    # every triangle's points lie between the true surface and SAG of its radius inside it, and
    # face outward; the normals are unit and, on a sphere, the true ones at the corners
    rng = np.random.default_rng(1)
    w = rng.dirichlet(np.ones(3), len(tri))
    p = np.einsum("tk,tkj->tj", w, pos[tri]) - [1.0, 2.0, -3.0]
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)
    face = np.cross(pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]])
    assert (np.einsum("ij,ij->i", face, nrm[tri].sum(1)) > 0).all(), "a triangle wound against its normals"
    if kind == "Sphere":
        d = np.linalg.norm(p, axis=1) / 0.7
        assert d.max() <= 1 + 1e-9 and d.min() >= 1 - gprims.SAG
        assert np.allclose(nrm, (pos - [1.0, 2.0, -3.0]) / 0.7)
    if kind == "Cylinder":
        side = np.abs(p[:, 0]) < 1.5 - 1e-9                   # (axis X)
        d = np.linalg.norm(p[side][:, 1:], axis=1) / 0.4
        assert d.max() <= 1 + 1e-9 and d.min() >= 1 - gprims.SAG
    assert not any("not drawn" in n for n in notes), notes


def test_a_point_instancers_instances(tmp_path):
    """Its prototypes at protoIndices, positions, orientations and scales (the prototype's own
    transform in), invisibleIds left out; against usd-core's own instance bounds."""
    path = tmp_path / "inst.usda"
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, "Y")
    pi = UsdGeom.PointInstancer.Define(stage, "/inst")
    UsdGeom.XformCommonAPI(pi).SetTranslate(Gf.Vec3d(0, 1, 0))
    box = _define(stage, "/inst/protos/box", "Cube", None, {"size": 0.5})
    ball = _define(stage, "/inst/protos/ball", "Sphere", None, {"radius": 0.25}, at=(0, 1, 0))
    pi.CreatePrototypesRel().SetTargets([box.GetPath(), ball.GetPath()])
    pi.CreateProtoIndicesAttr().Set(Vt.IntArray([0, 1, 0, 1]))
    pi.CreatePositionsAttr().Set(Vt.Vec3fArray([Gf.Vec3f(0, 5, 0), Gf.Vec3f(2, 5, 0), Gf.Vec3f(4, 5, 0),
                                                 Gf.Vec3f(6, 5, 0)]))
    pi.CreateScalesAttr().Set(Vt.Vec3fArray([Gf.Vec3f(1), Gf.Vec3f(2), Gf.Vec3f(1, 2, 1), Gf.Vec3f(1)]))
    half = float(np.sqrt(0.5))
    pi.CreateOrientationsAttr().Set(Vt.QuathArray([Gf.Quath(half, 0, half, 0), Gf.Quath(1), Gf.Quath(1),
                                                   Gf.Quath(1)]))
    pi.CreateInvisibleIdsAttr().Set(Vt.Int64Array([3]))
    stage.Save()
    notes = []
    parts = usd_parts(path, notes)
    assert len(parts) == 2, notes
    boxes, balls = parts
    assert len(boxes[2]) == 2 * 12 and len(balls[0]) == len(gprims._unit_sphere(gprims.SAG)[0].reshape(-1, 3))
    # the boxes: one turned 90 degrees about y (still a box of 0.5), one stretched twice in y
    assert np.allclose(boxes[0].min(0), [-0.25, 5.5, -0.25]) and np.allclose(boxes[0].max(0), [4.25, 6.5, 0.25])
    # the one ball left: scaled 2 about the instance, its own translate (0, 1, 0) scaled too
    assert np.allclose((balls[0].min(0) + balls[0].max(0)) / 2, [2.0, 8.0, 0.0], atol=1e-6)
    assert np.allclose(balls[0].max(0) - balls[0].min(0), 1.0)
    bound = UsdGeom.BBoxCache(Usd.TimeCode.Default(), ["default"]).ComputeWorldBound(pi.GetPrim()).ComputeAlignedRange()
    every = np.concatenate([boxes[0], balls[0]])
    assert (every.min(0) >= np.array(bound.GetMin()) - 1e-6).all()
    assert (every.max(0) <= np.array(bound.GetMax()) + 1e-6).all()


def _showcase_stage(path):
    """The built-in showcase (scene/builtin.py) written as a stage of implicit surfaces."""
    sc = BUILTIN["showcase"]
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, "Y")
    _define(stage, "/floor", "Plane", "Y", {"width": 2 * sc.floor_half, "length": 2 * sc.floor_half})
    for k, b in enumerate(sc.boxes):
        _define(stage, f"/box{k}", "Cube", None, {"size": b.size}, at=b.centre)
    for k, s in enumerate(sc.spheres):
        _define(stage, f"/ball{k}", "Sphere", None, {"radius": s.radius}, at=s.centre)
    stage.Save()
    return path


def test_the_showcase_as_a_stage_is_the_showcase(tmp_path, monkeypatch):
    base = load(data_dir("presets") / "three_lights.json")
    assert base.scene == "showcase"
    base.lights.append(PointLight(name="near", position=(0.0, 1.0, 1.35), intensity=0.6))  # 0.35 r off the ball
    for light in base.lights:
        if hasattr(light, "cast_shadows"):
            light.cast_shadows = False
    stage = copy.deepcopy(base)
    stage.scene, stage.model = "model", str(_showcase_stage(tmp_path / "showcase.usda"))
    size = (320, 180)
    exact = _codes(le.render_linear(base, size, samples=1).astype(np.float64))
    drawn = _codes(le.render_linear(stage, size, samples=1).astype(np.float64))
    diff = np.abs(drawn - exact).max(-1)
    assert diff.max() <= 1, (int(diff.max()), int((diff > 1).sum()))       # outlines too (SAG of a radius:
    # 0.01 pixel here); a tessellation sixteen times as deep (a 64-gon about the equator) is not
    real = gprims.gprim_triangles
    monkeypatch.setattr(mesh, "gprim_triangles", lambda prim, sag=None: real(prim, 16 * gprims.SAG))
    coarse = copy.deepcopy(stage)
    coarse.model = str(_showcase_stage(tmp_path / "coarse.usda"))
    rough = np.abs(_codes(le.render_linear(coarse, size, samples=1).astype(np.float64)) - exact).max(-1)
    assert (rough > 1).sum() > 20 and rough.max() > 50, (int((rough > 1).sum()), int(rough.max()))
