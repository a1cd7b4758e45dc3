"""Issue 43's rough edges, each as a user meets it, in the headless editor: a panel's bug is a
message and not a crash; F1's help fits and Esc closes it; Save As names the preset after its
new file; Open starts where the last dialog picked and a double-click opens; a new document
nobody touched asks nothing; the panel's width is kept at 100 %."""

from __future__ import annotations

import json
import shutil

import numpy as np

from tests.test_editor import ROOT, click, frames, key


def test_a_panel_that_raises_is_a_message_and_the_editor_goes_on(ed, monkeypatch):
    from lighteditor.editor import panel
    from lighteditor.editor.guard import error_log
    from lighteditor.editor.widgets import RECTS

    log = error_log()
    before = log.read_text() if log.is_file() else ""
    real = panel._material

    def broken(state):
        panel.imgui.push_id("half-drawn")          # leaves ImGui's stacks unbalanced, as a real bug would
        panel.imgui.begin_child("half a child")
        raise ZeroDivisionError("a bug in the material section")

    monkeypatch.setattr(panel, "_material", broken)
    failures = ed.guard.failures
    frames(ed, 5)                                     # five frames, each failing in the panel
    assert ed.guard.failures == failures + 5
    err = ed.state.last_error
    assert "the panel failed" in err and "ZeroDivisionError: a bug in the material section" in err
    assert str(log) in err
    written = log.read_text()[len(before):]
    assert written.count("Traceback") == 1 and "in broken" in written   # once, with where it was
    assert ed.guard.notice == err and "error.ok" in RECTS
    click(ed, "error.ok")                             # the notice goes; the editor still answers
    assert ed.guard.notice == ""
    monkeypatch.setattr(panel, "_material", real)
    RECTS.clear()
    frames(ed, 2)
    assert "add.point" in RECTS and "row0" in RECTS   # the panel draws again, whole
    n = len(ed.state.preset.lights)
    click(ed, "add.point")
    assert len(ed.state.preset.lights) == n + 1


def test_a_shortcut_that_raises_is_a_message(ed, monkeypatch):
    def broken():
        raise RuntimeError("frame_scene broke")

    monkeypatch.setattr(ed, "frame_scene", broken)
    key(ed, "F")
    assert "the shortcut failed (RuntimeError: frame_scene broke)" in ed.state.last_error
    frames(ed, 2)
    click(ed, "error.ok")
    assert ed.guard.notice == ""


def test_help_fits_the_window_and_esc_closes_it(ed):
    from lighteditor.editor.widgets import RECTS

    key(ed, "F1")
    frames(ed, 3)
    assert ed.show_help
    W, H = ed.wnd.size
    x0, y0, x1, y1 = ed.layout.rects["help"]
    assert 0 <= x0 and x1 <= W and 0 <= y0 and y1 <= H
    for name, rect in RECTS.items():                  # every description inside the window, wrapped
        if name.startswith("help."):
            assert x0 <= rect[0] and rect[2] <= x1, name
    key(ed, "ESCAPE")
    frames(ed, 2)
    assert not ed.show_help


def test_save_as_names_the_preset_after_its_new_file(ed, tmp_path):
    from lighteditor.io.resources import data_dir

    assert ed.state.open(data_dir("presets") / "spot_stage.json")
    shipped_name = ed.state.preset.name
    assert ed.state.save(tmp_path / "my_stage.json")
    doc = json.loads((tmp_path / "my_stage.json").read_text())
    assert doc["name"] == "my_stage" != shipped_name and not ed.state.dirty
    ed.state.undo()                                    # the rename is a step of its own
    assert ed.state.preset.name == shipped_name
    ed.state.redo()
    # a user's own name stays through Save As
    ed.state.edit("rename").name = "Evening, warm"
    assert ed.state.save(tmp_path / "copy.json")
    assert json.loads((tmp_path / "copy.json").read_text())["name"] == "Evening, warm"


def test_a_failed_save_as_keeps_the_name(ed, tmp_path):
    ed.state.new()
    assert not ed.state.dirty                          # nobody changed anything: nothing to save
    blocked = tmp_path / "a_file"
    blocked.write_text("x")
    assert not ed.state.save(blocked / "inside.json")  # its folder is a file
    assert ed.state.preset.name == "Untitled" and ed.state.last_error
    assert not ed.state.history.can_redo()


def test_open_starts_where_the_last_dialog_picked_and_a_double_click_opens(ed, tmp_path):
    from lighteditor.editor.widgets import RECTS

    folder = tmp_path / "shots"
    folder.mkdir()
    shutil.copy(ROOT / "presets" / "ogre_rows.json", folder / "rows.json")
    ed.state.settings.last_folder = ""
    ed.state.open(ROOT / "presets" / "three_lights.json")     # a shipped preset
    key(ed, "O", ctrl=True)
    assert ed.browser.folder != (ROOT / "presets").resolve()  # not the shipped presets' folder
    ed.browser.folder = folder
    frames(ed, 2)
    x0, y0, x1, y1 = RECTS["browser.entry.rows.json"]
    x, y = (x0 + x1) / 2, (y0 + y1) / 2
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed)
    for _ in range(2):                                 # a double-click
        ed.on_mouse_button(x, y, 1, True)
        frames(ed)
        ed.on_mouse_button(x, y, 1, False)
        frames(ed)
    frames(ed, 2)
    assert ed.browser.mode == "" and ed.state.path == folder / "rows.json"
    assert ed.state.settings.last_folder == str(folder.resolve())
    ed.state.open(ROOT / "presets" / "three_lights.json")
    key(ed, "O", ctrl=True)
    assert ed.browser.folder == folder.resolve()       # the next Open starts there
    ed.browser.close()
    frames(ed, 2)


def test_the_panel_width_is_kept_at_100_percent(ed, tmp_path, monkeypatch):
    """The width the user gave the panel is kept in settings.json at 100 % and drawn times
    the scale in use (imgui.ini's pixels, at 200 %, made the next run's panel twice as wide)."""
    from lighteditor.editor import settings as settings_mod
    from lighteditor.editor.layout import Layout
    from lighteditor.editor.ui_scale import px

    monkeypatch.setattr(settings_mod, "config_dir", lambda: tmp_path)
    s = settings_mod.Settings(panel_width=400.0)
    s.save()
    assert settings_mod.Settings.load().panel_width == 400.0
    assert Layout(None).panel_base is None and Layout(-3.0).panel_base is None
    keep = ed.layout
    try:
        ed.layout = Layout(400.0)
        frames(ed, 3)
        x0, _, x1, _ = ed.layout.rects["panel"]
        assert abs((x1 - x0) - 400.0 * px(1.0)) < 1.0 and abs(ed.panel_width - 400.0 * px(1.0)) < 1.0
    finally:
        ed.layout = keep
        frames(ed, 3)


def test_the_frame_log_has_every_frame_whole_and_the_status_its_median(ed, tmp_path):
    """``--frame-log``: a JSON line a frame, its parts adding up to its whole; a change draws
    the scene, the frames after it only the interface (nothing to redraw) or refine."""
    from lighteditor.cli import _parser
    from lighteditor.editor.frame_clock import FrameClock

    assert _parser().parse_args(["edit", "--frame-log", "f.jsonl"]).frame_log == "f.jsonl"
    log = tmp_path / "frames.jsonl"
    keep = ed.frame_clock
    ed.frame_clock = FrameClock(log)
    try:
        ed.state.edit("brighter", key="light1.intensity").lights[1].intensity *= 1.1
        frames(ed, 6)
        ed.frame_clock.begin()                      # closes the last (a headless window has no swap)
        ed.frame_clock.close()
    finally:
        ed.frame_clock = keep
    rows = [json.loads(x) for x in log.read_text().splitlines()]
    assert len(rows) == 6
    assert rows[0]["kind"] == "scene" and rows[0]["scene"] > 0
    assert {r["kind"] for r in rows[1:]} <= {"ui", "refine", "prime", "footprints"}
    for r in rows:
        parts = sum(v for k, v in r.items() if k in ("scene", "refine", "viewport", "gizmos", "ui", "swap"))
        assert parts <= r["ms"] + 0.05 and parts >= 0.9 * r["ms"] - 0.5, r
        assert {"viewport", "gizmos", "ui"} <= set(r)
    assert len(ed.frame_clock.recent(60.0)) >= 1


def test_many_lights_draw_icons_and_the_selected_and_hovered_whole(ed, monkeypatch):
    """hundred_short: a hundred cones hid the scene; now the selected light and the one
    under the mouse (its row) draw their cone, the rest their icon; View's toggle draws all."""
    from lighteditor.editor.gizmos import build_lines
    from lighteditor.io.preset_files import load
    from tests.test_editor import centre

    p = load(ROOT / "presets" / "hundred_short.json")
    spots = [i for i, x in enumerate(p.lights) if x.type == "spot"]
    show = {"icons": True, "cones": True, "directions": True, "ranges": False}
    icons = len(build_lines(p, None, {**show, "all": False}))
    every = len(build_lines(p, None, {**show, "all": True}))
    one = len(build_lines(p, spots[0], {**show, "all": False}))
    two = len(build_lines(p, spots[0], {**show, "all": False}, hovered=spots[1]))
    assert every > 4 * icons and icons < one < two           # a spot's cone: its lines, only its
    assert two - one == one - icons
    from lighteditor.editor.settings import Settings

    monkeypatch.setattr(ed.state.settings, "gizmos", dict(Settings().gizmos))   # (another test's toggles)
    assert ed.state.open(ROOT / "presets" / "hundred_short.json")
    frames(ed, 2)
    ed.state.selected = None
    x, y = centre(f"row{spots[2]}")
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed, 3)
    assert ed.state.hovered == spots[2]
    assert len(ed._gizmo_lines.get(ed.state)) == one


def test_a_frame_of_the_interface_only_copies_the_kept_viewport(ed):
    """Hovering redraws the interface; the viewport's 8 bits are copied from the last encode
    (gpu/screen_cache.py), pixel for pixel what an encode pass writes, and a change encodes again."""
    from tests.test_editor import screen, settle

    settle(ed)
    cache = ed.renderer.screen_cache
    vx, vy, w, h = ed.viewport()
    hits = cache.hits
    ed.still.on = False                                # every frame drawn (none left still: test_still_frame.py)
    try:
        ed.on_mouse_move(vx + w / 2, vy + h / 2, 1, 0)
        frames(ed, 3)
    finally:
        ed.still.on = True
    assert cache.hits >= hits + 3                      # no encode pass in these frames
    kept = screen(ed)[vy:, vx:].copy()
    cache.forget()                                     # the same frame, encoded afresh
    frames(ed)
    assert np.array_equal(kept, screen(ed)[vy:, vx:])
    ed.state.edit("dimmer", key="light1.intensity").lights[1].intensity *= 0.5
    hits = cache.hits
    frames(ed)
    assert cache.hits == hits                         # a change: encoded, not copied
    assert not np.array_equal(kept, screen(ed)[vy:, vx:])


def test_the_light_list_builds_only_its_rows_in_view_and_scrolls_to_a_light_selected_elsewhere(ed):
    """hundred_short: the list builds the rows its window shows (ImGui's list clipper), not a
    hundred; a light selected in the viewport (its gizmo) or by an undo is scrolled into view
    once, and a click on a row in view does not move the list."""
    from lighteditor.editor.panel import RECTS
    from tests.test_editor import click

    assert ed.state.open(ROOT / "presets" / "hundred_short.json")
    ed.state.selected = None
    frames(ed, 2)

    def rows():
        return {int(k[3:]) for k in RECTS if k.startswith("row") and k[3:].isdigit()}

    for k in [k for k in RECTS if k.startswith("row")]:
        del RECTS[k]
    frames(ed, 2)
    built = rows()
    assert 0 in built and 5 < len(built) < 30, sorted(built)
    top, bottom = RECTS["add.point"][3], RECTS["duplicate"][1]
    ed.state.selected = 80                       # as a click on its gizmo selects it
    frames(ed, 3)
    y0, y1 = RECTS["row80"][1], RECTS["row80"][3]
    assert top < y0 < y1 < bottom, (top, y0, y1, bottom)
    before = RECTS["row82"]
    click(ed, "row82")
    assert ed.state.selected == 82 and RECTS["row82"] == before
