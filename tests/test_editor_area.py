"""The editor with lights that have a size (issue 41): added from the add row's "sized" menu,
resized by drags (each one undo step), turned, normalized without a jump, drawn as their
shape, looked through, saved and read back; the image shows them."""

from __future__ import annotations

import numpy as np
import pytest
from test_editor import click, drag, frames, key, screen


def add(ed, kind: str) -> None:
    """The add row's "sized" menu, then the kind."""
    click(ed, "add.sized")
    click(ed, f"add.{kind}")


@pytest.fixture(autouse=True)
def lambert(ed):
    """A Lambert material (the area lights' specular compiled out): llvmpipe's frames stay short."""
    ed.state.preset.material.specular = (0.0, 0.0, 0.0)
    frames(ed, 2)


@pytest.mark.parametrize("kind", ["rect", "disk", "sphere", "tube"])
def test_add_each_and_resize_in_one_step(ed, kind):
    n = len(ed.state.preset.lights)
    shot = screen(ed)
    add(ed, kind)
    assert len(ed.state.preset.lights) == n + 1 and ed.state.preset.lights[n].type == kind
    frames(ed, 4)
    view = slice(shot.shape[1] // 2, None)
    assert np.abs(screen(ed)[:, view].astype(int) - shot[:, view].astype(int)).max() >= 3   # it lights the scene
    field = "width" if kind == "rect" else "length" if kind == "tube" else "radius"
    before = ed.state.preset.copy()
    drag(ed, f"light{n}.{field}", 60, steps=10)
    assert getattr(ed.state.preset.lights[n], field) > getattr(before.lights[n], field)
    key(ed, "Z", ctrl=True)
    assert ed.state.preset == before                         # the drag: one step


def test_normalize_rescales_so_nothing_jumps(ed):
    from lighteditor.scene.area_lights import radiance

    add(ed, "rect")
    n = len(ed.state.preset.lights) - 1
    frames(ed, 2)
    light = ed.state.preset.lights[n]
    le = radiance(light).copy()
    click(ed, f"light{n}.normalize")
    light = ed.state.preset.lights[n]
    assert not light.normalize and np.allclose(radiance(light), le)
    key(ed, "Z", ctrl=True)
    assert ed.state.preset.lights[n].normalize


def test_turn_and_gizmo_and_look_through(ed):
    from lighteditor.editor.area_panel import turn_of
    from lighteditor.editor.gizmos import build_lines

    add(ed, "rect")
    n = len(ed.state.preset.lights) - 1
    frames(ed, 2)
    light = ed.state.preset.lights[n]
    t0 = turn_of(light.direction, light.tangent)
    drag(ed, f"light{n}.turn", 40, steps=8)
    light = ed.state.preset.lights[n]
    assert abs(turn_of(light.direction, light.tangent) - t0) > 5
    assert abs(np.dot(light.tangent, light.direction)) < 1e-9            # still across its face
    lines = build_lines(ed.state.preset, n, {"icons": True})
    assert len(lines) >= 2 * (4 + 2 + 5)                  # outline, diagonals, arrow
    ed.state.selected = n
    ed.toggle_look_through()
    frames(ed, 2)
    assert ed.state.look_through == n
    cam = ed.view_preset().camera
    assert cam.position == pytest.approx(light.position) and cam.fov_y_deg == 90.0
    ed.toggle_look_through()


def test_a_preset_with_every_shape_saves_and_reopens(ed, tmp_path):
    from lighteditor.scene.presets import loads

    for kind in ("rect", "disk", "sphere", "tube"):
        add(ed, kind)
    path = tmp_path / "shapes.json"
    assert ed.state.save(path), ed.state.last_error
    back = loads(path.read_text(), str(path))
    assert [x.type for x in back.lights[-4:]] == ["rect", "disk", "sphere", "tube"]
    assert back.lights == ed.state.preset.lights
