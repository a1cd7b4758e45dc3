"""Incremental relighting (lighteditor/gpu/relight.py): cheap paths, no drift, the error bound,
lights beyond the uniform-block cap, and the drag benchmark."""

from __future__ import annotations

import json
import random

import numpy as np
import pytest

from lighteditor import bench
from lighteditor import reference as ref
from lighteditor.gpu.renderer import Renderer, read_rgb8
from lighteditor.io.preset_files import load
from lighteditor.scene.attenuation import OGRE_TABLE
from lighteditor.scene.lights import (
    AmbientLight,
    Attenuation,
    Camera,
    DirectionalLight,
    PointLight,
    Preset,
    SpotLight,
)

SIZE = (120, 72)


def shown(r: Renderer, preset: Preset, size=SIZE) -> np.ndarray:
    out = r.offscreen_target(size)
    r.encode_to(out, preset.encoding)
    return read_rgb8(out)


def fresh(gl_ctx, preset: Preset, size=SIZE, strategy="culled") -> np.ndarray:
    return Renderer(gl_ctx, strategy).render_image(preset, size)


def scene(n=24, showcase=False, seed=5, area=14.0, ambient=0.02) -> Preset:
    p = bench.generated_scene(n, (7, 13, 20), area=area, seed=seed)
    p.lights.insert(0, AmbientLight(color=(ambient,) * 3))
    if showcase:
        p.scene = "showcase"
        p.camera = Camera(position=(0.0, 11.0, 9.0), target=(0.0, 0.0, 0.0))
        for k, x in enumerate(p.lights[1:]):
            x.position = (x.position[0], x.position[1] + 2.0, x.position[2])
            x.cast_shadows = k % 3 == 0
    return p


def test_dragging_one_light_relights_only_it(gl_ctx):
    r = Renderer(gl_ctx)
    p = scene(60, area=40.0, ambient=0.2)
    k = bench.drag_light_index(p)
    start = p.lights[k].position
    r.draw_edit(p, SIZE)
    assert r.stats.full_frames == 1
    for i in range(1, 11):
        bench.drag_step(p, k, i, start)
        r.draw_edit(p, SIZE, {k})
    assert r.stats.rebuilds == 1 and r.stats.relights == 10 and r.stats.full_frames == 1
    # only where the light can matter: a short-range light covers part of the image
    assert r.stats.relit_pixels < 0.5 * 10 * SIZE[0] * SIZE[1]
    assert np.abs(shown(r, p).astype(int) - fresh(gl_ctx, p).astype(int)).max() <= 1


def test_every_kind_of_light_edit_takes_the_cheap_path(gl_ctx):
    r = Renderer(gl_ctx)
    p = scene()
    k = bench.drag_light_index(p)
    spot = next(i for i, x in enumerate(p.lights) if isinstance(x, SpotLight))
    r.draw_edit(p, SIZE)
    r.draw_edit(p, SIZE) and None
    assert r.stats.unchanged == 1                       # nothing changed: nothing drawn

    def edit(change, index=None):
        before = (r.stats.rebuilds, r.stats.full_frames)
        change()
        r.draw_edit(p, SIZE, None if index is None else {index})
        return (r.stats.rebuilds - before[0], r.stats.full_frames - before[1])

    x = p.lights[spot]
    assert edit(lambda: setattr(x, "position", (0.3, 2.5, 0.1)), spot) == (1, 0)     # switching: one rebuild
    for change in (lambda: setattr(x, "direction", (0.2, -1.0, 0.0)),
                   lambda: setattr(x, "color", (1.0, 0.2, 0.2)),
                   lambda: setattr(x, "intensity", 3.0),
                   lambda: setattr(x, "attenuation", Attenuation.ogre(OGRE_TABLE[3].distance)),
                   lambda: setattr(x, "outer_cone_deg", 80.0),
                   lambda: setattr(x, "cast_shadows", True),
                   lambda: setattr(x, "enabled", False),
                   lambda: setattr(x, "enabled", True)):
        assert edit(change, spot) == (0, 0)
        assert edit(change) == (0, 0)                   # also when the caller does not say which
    assert edit(lambda: p.lights.append(p.lights[k].copy() if hasattr(p.lights[k], "copy")
                                        else PointLight(color=(0.5, 0.5, 1.0), position=(1.0, 1.0, 1.0)))) == (0, 0)
    assert edit(lambda: p.lights.pop()) == (0, 0)      # deleting the light just added (the active one)
    assert edit(lambda: setattr(p.camera, "position", (0.5, 12.0, 9.0))) == (0, 1)    # camera: a full frame
    assert np.abs(shown(r, p).astype(int) - fresh(gl_ctx, p).astype(int)).max() <= 1


def _random_edit(rng: random.Random, p: Preset, history: list) -> set | None:
    """One random edit of the kinds the editor makes; returns the changed indices (or None)."""
    direct = [i for i, x in enumerate(p.lights) if not isinstance(x, AmbientLight)]
    what = rng.random()
    if what < 0.05 and history:                             # undo: back to an earlier preset
        old = history.pop()
        p.lights[:] = [x for x in old]
        return None
    history.append([type(x)(**{f: getattr(x, f) for f in vars(x) if f != "type"}) for x in p.lights])
    del history[:-20]
    if what < 0.10 and len(direct) < 40:                    # add or duplicate
        src = p.lights[rng.choice(direct)]
        p.lights.append(type(src)(**{f: getattr(src, f) for f in vars(src) if f != "type"}))
        if rng.random() < 0.5:
            p.lights[-1].position = (rng.uniform(-6, 6), rng.uniform(0.5, 3), rng.uniform(-6, 6)) \
                if not isinstance(src, DirectionalLight) else None
        return None
    if what < 0.14 and len(direct) > 9:                     # delete
        del p.lights[rng.choice(direct)]
        return None
    i = rng.choice(direct[:3]) if rng.random() < 0.8 else rng.choice(direct)   # mostly one light at a time
    x = p.lights[i]
    kind = rng.random()
    if kind < 0.5 and not isinstance(x, DirectionalLight):
        px, py, pz = x.position
        x.position = (px + rng.uniform(-0.3, 0.3), max(0.2, py + rng.uniform(-0.2, 0.2)), pz + rng.uniform(-0.3, 0.3))
    elif kind < 0.6:
        x.color = tuple(rng.uniform(0, 1) for _ in range(3))
    elif kind < 0.7:
        x.intensity = rng.uniform(0, 3)
    elif kind < 0.78:
        x.enabled = not x.enabled
    elif kind < 0.84 and not isinstance(x, DirectionalLight):
        row = rng.choice(OGRE_TABLE[:6])
        x.attenuation = Attenuation(row.constant, row.linear, row.quadratic)
    elif kind < 0.9 and isinstance(x, SpotLight):
        x.inner_cone_deg = rng.uniform(0, 60)
        x.outer_cone_deg = x.inner_cone_deg + rng.choice([0.0, 10.0, 40.0])
        x.direction = (rng.uniform(-0.5, 0.5), -1.0, rng.uniform(-0.5, 0.5))
    else:
        x.cast_shadows = not x.cast_shadows
    return {i}


@pytest.mark.parametrize("showcase", [False, True])
def test_thousand_random_edits_do_not_drift(gl_ctx, showcase):
    rng = random.Random(11 + showcase)
    r = Renderer(gl_ctx)
    r.chooser.force = "relight"                      # the relighter's own drift (gpu/chooser.py may draw whole)
    p = scene(20, showcase=showcase)
    history: list = []
    r.draw_edit(p, SIZE)
    worst = 0
    for n in range(1, 1001):
        changed = _random_edit(rng, p, history)
        r.draw_edit(p, SIZE, changed if rng.random() < 0.7 else None)
        if n % 100 == 0:
            diff = np.abs(shown(r, p).astype(int) - fresh(gl_ctx, p).astype(int)).max()
            worst = max(worst, int(diff))
            assert diff <= 1, f"after {n} edits the image is {diff} steps from a fresh render"
    assert r.stats.relights > 500, "most edits should relight one light"
    # and the final image against the float64 reference
    expected = ref.render_scene(p, *SIZE)
    diff = np.abs(shown(r, p).astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert expected.reliable.mean() > 0.2 and diff[expected.reliable].max() <= 1


def test_relit_image_matches_reference_with_shadows(gl_ctx):
    r = Renderer(gl_ctx)
    p = scene(16, showcase=True)
    k = bench.drag_light_index(p)
    p.lights[k].cast_shadows = True
    r.draw_edit(p, SIZE)
    for i in range(1, 6):
        bench.drag_step(p, k, i, p.lights[k].position)
        r.draw_edit(p, SIZE, {k})
    expected = ref.render_scene(p, *SIZE)
    diff = np.abs(shown(r, p).astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert diff[expected.reliable].max() <= 1


def test_ten_thousand_lights_render_within_one_step(gl_ctx):
    p = bench.generated_scene(10_000, (7, 13, 20), area=400.0, seed=10_000)
    r = Renderer(gl_ctx)
    img = r.render_image(p, (96, 64))
    assert r.light_textures
    expected = ref.render_plane(p, 96, 64)
    diff = np.abs(img.astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert diff[expected.reliable].max() <= 1
    # and a drag of one of them
    k = bench.drag_light_index(p)
    for i in range(1, 4):
        bench.drag_step(p, k, i, p.lights[k].position)
        r.draw_edit(p, (96, 64), {k})
    assert r.stats.rebuilds == 1
    assert np.abs(shown(r, p, (96, 64)).astype(int) - fresh(gl_ctx, p, (96, 64)).astype(int)).max() <= 1


def test_bench_drag_prints_one_json_line(tmp_path, capsys):
    from lighteditor.cli import main

    out, out_preset = tmp_path / "last.png", tmp_path / "last.json"
    assert main(["bench", "presets/hundred_short.json", "--drag", "--frames", "4", "--size", "160x90",
                 "--out", str(out), "--out-preset", str(out_preset)]) == 0
    d = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert {"ms_per_frame", "first_frame_ms", "max_error_steps", "psnr_db", "light"} <= set(d)
    assert d["max_error_steps"] <= 1 and d["rebuilds"] == 1 and d["relights"] == 5
    moved = load(out_preset)
    assert moved.lights[d["light"]].position != load("presets/hundred_short.json").lights[d["light"]].position
    assert out.is_file()
    assert main(["bench", "presets/hundred_short.json", "--drag", "--frames", "4", "--size", "160x90"]) == 0
    again = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert again["rebuilds"] == 1 and again["relights"] == 5     # this run's counts (the renderer is shared)
    assert main(["bench", "presets/hundred_short.json", "--drag", "--light", "9999"]) == 1
    assert "--light 9999" in capsys.readouterr().err


def test_relighting_a_model_with_shadows(gl_ctx, tmp_path):
    trimesh = pytest.importorskip("trimesh")
    ground = trimesh.creation.box(extents=(8, 0.2, 8))
    ground.apply_translation((0, -0.1, 0))
    ball = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    ball.apply_translation((0, 1.0, 0))
    trimesh.util.concatenate([ground, ball]).export(tmp_path / "m.glb")
    p = scene(12, area=7.0)
    p.scene, p.model = "model", str(tmp_path / "m.glb")
    p.camera = Camera(position=(5.0, 6.0, 7.0), target=(0.0, 0.5, 0.0))
    for k, x in enumerate(p.lights[1:]):
        x.position = (x.position[0], x.position[1] + 1.5, x.position[2])
        x.cast_shadows = k % 2 == 0
    r = Renderer(gl_ctx)
    r.draw_edit(p, SIZE)
    k = bench.drag_light_index(p)
    p.lights[k].cast_shadows = True
    for i in range(1, 5):
        bench.drag_step(p, k, i, p.lights[k].position)
        r.draw_edit(p, SIZE, {k})
    assert r.stats.rebuilds == 1 and r.stats.shadow_builds == 1
    assert np.abs(shown(r, p).astype(int) - fresh(gl_ctx, p).astype(int)).max() <= 1
    expected = ref.render_scene(p, *SIZE)
    diff = np.abs(shown(r, p).astype(int) - expected.image8.astype(int)).max(axis=-1)
    assert expected.reliable.mean() > 0.2 and diff[expected.reliable].max() <= 1


def test_priming_the_selected_light_makes_its_first_drag_frame_a_relight(gl_ctx):
    r = Renderer(gl_ctx)
    p = scene(30, area=30.0)
    k = bench.drag_light_index(p)
    r.draw_edit(p, SIZE)
    before = shown(r, p)
    assert r.prime_edit(p, SIZE, k)                 # at rest, after the selection
    assert np.abs(shown(r, p).astype(int) - before.astype(int)).max() <= 1   # the same image, within 1
    assert not r.prime_edit(p, SIZE, k)             # once
    rebuilds = r.stats.rebuilds
    bench.drag_step(p, k, 1, p.lights[k].position)
    r.draw_edit(p, SIZE, {k})
    assert r.stats.rebuilds == rebuilds             # the first drag frame relights
    assert np.abs(shown(r, p).astype(int) - fresh(gl_ctx, p).astype(int)).max() <= 1

