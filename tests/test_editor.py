"""The editor driven through ImGui's io (mouse and keys injected) in a headless window."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def frames(app, n=1):
    for _ in range(n):
        app.wnd.render(0.0, 1 / 60)


def centre(key):
    from lighteditor.editor.panel import RECTS

    x0, y0, x1, y1 = RECTS[key]
    return (x0 + x1) / 2, (y0 + y1) / 2


def click(app, key=None, at=None):
    x, y = centre(key) if key else at
    app.on_mouse_move(x, y, 0, 0)
    frames(app)
    app.on_mouse_button(x, y, 1, True)
    frames(app)
    app.on_mouse_button(x, y, 1, False)
    frames(app, 2)


def drag(app, key, dx, steps=8, start_dx=0.0):
    x, y = centre(key)
    x += start_dx
    app.on_mouse_move(x, y, 0, 0)
    frames(app)
    app.on_mouse_button(x, y, 1, True)
    frames(app)
    for i in range(1, steps + 1):
        app.on_mouse_drag(x + dx * i / steps, y, dx / steps, 0)
        frames(app)
    app.on_mouse_button(x + dx, y, 1, False)
    frames(app, 2)


def key(app, name, ctrl=False, shift=False):
    k = app.keys

    class Mods:
        pass

    m = Mods()
    m.ctrl, m.shift, m.alt = ctrl, shift, False
    app.on_key(getattr(k, name), k.ACTION_PRESS, m)
    frames(app)
    m.ctrl = m.shift = False                         # keys and modifiers released together
    app.on_key(getattr(k, name), k.ACTION_RELEASE, m)
    frames(app)


def screen(app):
    fbo = app.wnd.fbo
    w, h = fbo.size
    return np.frombuffer(fbo.read(components=3, alignment=1), np.uint8).reshape(h, w, 3)[::-1]


def test_add_spot_and_drag_outer_below_inner(ed):
    n = len(ed.state.preset.lights)
    click(ed, "add.spot")
    assert len(ed.state.preset.lights) == n + 1
    spot = ed.state.preset.lights[-1]
    assert spot.type == "spot" and ed.state.selected == n
    frames(ed, 2)
    k = f"light{n}"
    before = (spot.inner_cone_deg, spot.outer_cone_deg)
    drag(ed, f"{k}.outer", -400)                 # far left: below the inner cone
    spot = ed.state.preset.lights[-1]
    assert spot.outer_cone_deg < before[1]
    assert spot.inner_cone_deg <= spot.outer_cone_deg
    assert spot.inner_cone_deg < before[0]       # inner was pushed down with it
    drag(ed, f"{k}.inner", +400)                 # inner far right: outer pushed up
    spot = ed.state.preset.lights[-1]
    assert spot.inner_cone_deg <= spot.outer_cone_deg
    assert spot.outer_cone_deg > 90


def test_a_spot_takes_blenders_smooth_edge_and_blend_one_step_each(ed):
    """The cone edge combo (linear, smooth), then Blender's blend slider: each one undo step;
    the blend moves the inner cone where Cycles' smoothstep reaches full; the image changes."""
    from lighteditor.scene.lighting import blend_of_cone

    click(ed, "add.spot")
    n = len(ed.state.preset.lights) - 1
    frames(ed, 2)
    k = f"light{n}"
    before = ed.state.preset.copy()
    shot = screen(ed)
    click(ed, f"{k}.cone_falloff")                        # opens the combo
    click(ed, f"{k}.cone_falloff.item1")                  # smooth (Blender)
    spot = ed.state.preset.lights[n]
    assert spot.cone_falloff == "smooth" and spot.inner_cone_deg == before.lights[n].inner_cone_deg
    frames(ed, 4)
    view = slice(shot.shape[1] // 2, None)                # the viewport's right half: no panel there
    assert np.abs(screen(ed)[:, view].astype(int) - shot[:, view].astype(int)).max() >= 3
    smooth = ed.state.preset.copy()
    blend = blend_of_cone(spot.inner_cone_deg, spot.outer_cone_deg)
    drag(ed, f"{k}.blend", 80, steps=10)
    spot = ed.state.preset.lights[n]
    assert blend_of_cone(spot.inner_cone_deg, spot.outer_cone_deg) > blend + 0.05
    assert spot.outer_cone_deg == before.lights[n].outer_cone_deg
    key(ed, "Z", ctrl=True)
    assert ed.state.preset == smooth                       # the drag: one step
    key(ed, "Z", ctrl=True)
    assert ed.state.preset == before                       # the edge: one step


def test_slider_drag_is_one_undo_step(ed):
    click(ed, "add.spot")
    n = len(ed.state.preset.lights) - 1
    frames(ed, 2)
    before = ed.state.preset.copy()
    drag(ed, f"light{n}.outer", 60, steps=10)
    after = ed.state.preset.copy()
    assert after.lights[n].outer_cone_deg != before.lights[n].outer_cone_deg
    key(ed, "Z", ctrl=True)
    assert ed.state.preset == before
    key(ed, "Y", ctrl=True)
    assert ed.state.preset == after
    key(ed, "Z", ctrl=True)
    key(ed, "Z", ctrl=True, shift=True)          # Ctrl+Shift+Z redoes too
    assert ed.state.preset == after


def test_pick_ogre_row_fills_coefficients(ed):
    from lighteditor.editor.panel import ATT_ITEMS
    from lighteditor.scene.attenuation import row_for_distance

    lamp = [i for i, x in enumerate(ed.state.preset.lights) if x.type == "point"][0]
    click(ed, f"row{lamp}")
    assert ed.state.selected == lamp
    frames(ed, 2)
    click(ed, f"light{lamp}.attenuation")        # opens the combo
    assert ed.state.preset.lights[lamp].attenuation.linear == 0.09   # shows "Ogre 50"
    click(ed, f"light{lamp}.attenuation.item1")  # item 0 is "custom", then the rows
    att = ed.state.preset.lights[lamp].attenuation
    assert ATT_ITEMS[1].startswith("Ogre 7")
    assert (att.constant, att.linear, att.quadratic) == row_for_distance(7).coefficients
    key(ed, "Z", ctrl=True)
    assert ed.state.preset.lights[lamp].attenuation.linear == 0.09
    # editing a coefficient by hand shows "custom" (no row matches)
    from lighteditor.editor.panel import RECTS
    from lighteditor.scene.attenuation import match_row

    x0, _, x1, _ = RECTS[f"light{lamp}.coefficients"]
    drag(ed, f"light{lamp}.coefficients", 30, start_dx=x0 + 15 - (x0 + x1) / 2)   # the Kc field
    att = ed.state.preset.lights[lamp].attenuation
    assert match_row(att.constant, att.linear, att.quadratic) is None
    assert att.constant > 1.0
    assert (att.linear, att.quadratic) == (0.09, 0.032)      # the other fields stay exact


def test_save_and_reload_round_trip(ed):
    from lighteditor.io.preset_files import load

    click(ed, "add.point")
    assert ed.state.dirty and ed.state.title.startswith("* ")
    key(ed, "S", ctrl=True)
    assert not ed.state.dirty, ed.state.last_error
    on_disk = load(ed.state.path)
    assert on_disk == ed.state.preset
    assert ed.state.open(ed.state.path)
    assert ed.state.preset == on_disk


def settle(app, limit=40):
    """Frames until the viewport's anti-aliasing has all its passes (as at rest)."""
    app._last_input = -1e9
    for _ in range(limit):
        frames(app)
        app._last_input = -1e9
        if not app.needs_frame():
            break


def test_viewport_refines_to_the_anti_aliased_image_at_rest(ed):
    ed.state.settings.samples = 4
    ed.state.settings.gizmos = {k: False for k in ed.state.settings.gizmos}
    ed.state.changed_view()
    frames(ed)
    vx, vy, w, h = ed.viewport()
    first = screen(ed)[vy:vy + h, vx:vx + w].copy()
    assert ed.aa.pending(4)                           # a change shows the exact pass first
    settle(ed)
    assert not ed.aa.pending(4) and not ed.needs_frame()
    done = screen(ed)[vy:vy + h, vx:vx + w]
    gx, gy, gw, gh = ed.gl_viewport()
    want = ed.renderer.render_image(ed.state.render_preset(), (gw, gh), samples=4)
    ed._drawn = None
    settle(ed)
    if (gw, gh) == (w, h):                           # away from the windows over the viewport
        diff = np.abs(done.astype(int) - want.astype(int)).max(axis=2)
        for x0, y0, x1, y1 in ed.layout.rects.values():
            diff[max(0, int(y0) - vy - 2):max(0, int(y1) - vy + 2), max(0, int(x0) - vx - 2):max(0, int(x1) - vx + 2)] = 0
        assert diff.max() <= 1
    assert not np.array_equal(first, done)


def test_viewport_changes_with_a_light_and_not_otherwise(ed):
    settle(ed)
    draws = ed.scene_draws
    a = screen(ed).copy()
    frames(ed, 3)
    assert ed.scene_draws == draws                  # nothing changed: no 3D redraw
    vx, vy, w, h = ed.viewport()
    assert np.array_equal(a[vy:, vx:], screen(ed)[vy:, vx:])   # (the panel's Status shows the frames' time)
    lamp = [i for i, x in enumerate(ed.state.preset.lights) if x.type == "point"][0]
    ed.state.edit("test colour").lights[lamp].color = (0.0, 0.0, 1.0)
    settle(ed)
    assert ed.scene_draws == draws + 1
    b = screen(ed)
    assert not np.array_equal(a[vy:, vx:], b[vy:, vx:])


def test_bad_file_keeps_scene(ed, tmp_path):
    bad = tmp_path / "bad.json"
    doc = json.loads((ROOT / "presets" / "three_lights.json").read_text())
    doc["lights"][0]["colr"] = [1, 1, 1]
    bad.write_text(json.dumps(doc))
    before = ed.state.preset.copy()
    click(ed, "add.point")
    edited = ed.state.preset.copy()
    ed.open_path(bad)                                # unsaved work: asks first
    assert ed.confirm.open
    frames(ed, 2)
    click(ed, "confirm.discard")
    assert ed.state.preset == edited                 # failed load keeps the scene
    assert "bad.json: lights[0].colr: unknown key" in ed.state.last_error
    assert ed.state.dirty and before != edited


def test_delete_duplicate_reorder_solo_and_shortcuts(ed):
    st = ed.state
    n = len(st.preset.lights)
    click(ed, "row2")
    key(ed, "D", ctrl=True)
    assert len(st.preset.lights) == n + 1 and st.preset.lights[3].name.endswith("copy")
    key(ed, "DELETE")
    assert len(st.preset.lights) == n
    st.toggle_solo(1)
    assert [x.type for x in st.render_preset().lights] == ["directional"]
    click(ed, "row1.enabled")
    assert st.preset.lights[1].enabled is False
    st.move_light(1, 1)
    assert st.preset.lights[2].enabled is False and st.solo == 2


def test_colour_picker_is_perceptual_file_is_linear(ed):
    from lighteditor.scene.colour import linear_to_srgb, srgb_to_linear

    assert abs(linear_to_srgb(0.2140) - 0.5) < 1e-3
    assert abs(srgb_to_linear(linear_to_srgb(0.37)) - 0.37) < 1e-12


def test_quit_with_unsaved_changes_asks(ed):
    click(ed, "add.point")
    key(ed, "Q", ctrl=True)
    assert ed.confirm.open and not ed.quit_requested
    frames(ed, 2)
    click(ed, "confirm.cancel")
    assert not ed.confirm.open and not ed.quit_requested
    ed.on_window_close()                             # the window's close button
    ed._keep_open()
    assert ed.confirm.open and not ed.wnd.is_closing


def test_screenshot_has_no_gizmos(ed, tmp_path):
    from PIL import Image

    from lighteditor.gpu.renderer import Renderer

    path = ed.screenshot()
    assert path is not None and path.parent == tmp_path and path.name.startswith("lighteditor-")
    shot = np.asarray(Image.open(path))
    vx, vy, w, h = ed.viewport()
    assert shot.shape == (h, w, 3)
    samples = ed.state.settings.screenshot_samples
    assert samples > 1                               # anti-aliased by default
    clean = Renderer(ed.ctx).render_image(ed.state.preset, (w, h), samples=samples)
    assert np.array_equal(shot, clean)               # exactly the scene: no UI, no gizmos
    view = screen(ed)[vy:, vx:]
    assert not np.array_equal(view, shot)            # the window shows gizmos and UI over it


def test_click_gizmo_selects_light(ed):
    from lighteditor.editor.gizmos import anchor, project

    st = ed.state
    lamp = [i for i, x in enumerate(st.preset.lights) if x.type == "point"][0]
    st.selected = 0
    vx, vy, w, h = ed.viewport()
    vp = ed.renderer.view_proj(st.preset, (w, h))
    sx, sy = project(anchor(st.preset.lights[lamp], st.preset), st.preset, vp, (w, h))
    click(ed, at=(vx + sx, vy + sy))
    assert st.selected == lamp


def test_orbit_is_one_undo_step(ed):
    st = ed.state
    vx, vy, w, h = ed.viewport()
    x, y = vx + w - 40, vy + h - 40
    before = st.preset.camera.position
    ed.on_mouse_move(x, y, 0, 0)
    frames(ed)
    ed.on_mouse_button(x, y, 1, True)
    for i in range(5):
        ed.on_mouse_drag(x - 10 * i, y, -10, 0)
        frames(ed)
    ed.on_mouse_button(x - 50, y, 1, False)
    frames(ed)
    assert st.preset.camera.position != before
    key(ed, "Z", ctrl=True)
    assert st.preset.camera.position == before


def test_shipped_preset_saves_as_through_the_browser(ed, tmp_path):
    from lighteditor.io.preset_files import load
    from lighteditor.io.resources import data_dir

    shipped = data_dir("presets") / "spot_stage.json"
    before = shipped.read_bytes()
    assert ed.state.open(shipped)
    click(ed, "add.point")
    key(ed, "S", ctrl=True)                          # a shipped preset: Save goes to Save As
    assert ed.browser.mode == "save" and shipped.read_bytes() == before
    ed.browser.folder = tmp_path
    frames(ed, 2)
    click(ed, "browser.name")
    key(ed, "A", ctrl=True)                          # select the suggested name, type another
    for ch in "mine":
        ed.on_char(ch)
    frames(ed, 2)
    assert ed.browser.name == "mine"
    click(ed, "browser.ok")
    saved = tmp_path / "mine.json"
    assert saved.is_file() and ed.state.path == saved and not ed.state.dirty
    assert load(saved) == ed.state.preset
    assert shipped.read_bytes() == before
    # Save As onto an existing file asks before replacing it
    ed.save_as_dialog()
    frames(ed, 2)
    ed.browser.folder = tmp_path
    ed.browser.name = "mine.json"
    frames(ed)
    click(ed, "browser.ok")
    assert "exists" in ed.browser.error and ed.browser.mode == "save"
    click(ed, "browser.ok")
    assert ed.browser.mode == ""


def test_open_through_the_browser_and_recent(ed, tmp_path):
    other = tmp_path / "other.json"
    shutil.copy(ROOT / "presets" / "ogre_rows.json", other)
    key(ed, "O", ctrl=True)
    assert ed.browser.mode == "open"
    ed.browser.folder = tmp_path
    ed.browser.name = "other.json"
    frames(ed, 2)
    click(ed, "browser.ok")
    assert ed.state.path == other and ed.state.preset.scene == "plane"
    assert ed.state.settings.recent[0] == str(other.resolve())


def test_budget_and_heat_map_controls(ed, tmp_path):
    many = tmp_path / "many.json"
    shutil.copy(ROOT / "presets" / "hundred_short.json", many)
    assert ed.state.open(many)
    frames(ed, 3)
    assert ed.renderer.lists is not None and ed.renderer.budget == ed.state.settings.budget
    before = screen(ed).copy()
    click(ed, "complexity")
    assert ed.state.settings.complexity == "shaded" and ed.renderer.heatmap
    frames(ed, 2)
    assert not np.array_equal(before, screen(ed))
    click(ed, "complexity")
    assert ed.state.settings.complexity == "off"
    mean_before = ed.renderer.lists.counts().mean()
    drag(ed, "budget", 200)                           # a larger budget drops more lights
    assert ed.state.settings.budget > 0.9
    assert ed.renderer.lists.counts().mean() < mean_before
    assert not ed.state.dirty                         # view settings are not edits of the file


def test_open_model_and_a_broken_one(ed, tmp_path):
    good = tmp_path / "cube.obj"
    from test_models import CUBE_OBJ

    good.write_text(CUBE_OBJ)
    bad = tmp_path / "broken.obj"
    bad.write_text("garbage")
    before = ed.state.preset.copy()
    assert not ed.open_model(bad)
    assert ed.state.preset == before and "broken.obj" in ed.state.last_error   # the scene stays
    assert ed.open_model(good)
    assert ed.state.preset.scene == "model" and ed.state.dirty
    frames(ed, 2)
    key(ed, "Z", ctrl=True)
    assert ed.state.preset.scene == before.scene


def test_import_gltf_lights_into_the_editor(ed, tmp_path):
    from lighteditor.io.gltf.lights import export_lights
    from lighteditor.io.preset_files import load

    stage = load(ROOT / "presets" / "spot_stage.json")
    export_lights(stage.lights, tmp_path / "l.gltf")
    n = len(ed.state.preset.lights)
    assert ed.import_gltf(tmp_path / "l.gltf")
    assert ed.state.preset.lights[n:] == stage.lights
    key(ed, "Z", ctrl=True)                              # one undo step
    assert len(ed.state.preset.lights) == n
    assert ed.export_gltf(tmp_path / "out.glb") and (tmp_path / "out.glb").stat().st_size > 100


def test_colour_by_temperature(ed):
    from lighteditor.scene.colour import kelvin_to_linear_srgb

    lamp = [i for i, x in enumerate(ed.state.preset.lights) if x.type == "point"][0]
    click(ed, f"row{lamp}")
    frames(ed, 2)
    from lighteditor.editor.panel import RECTS

    assert f"light{lamp}.temperature" in RECTS
    drag(ed, f"light{lamp}.temperature", -60)          # a drag field: left is warmer (fewer kelvin)
    light = ed.state.preset.lights[lamp]
    assert light.temperature_k is not None and light.temperature_k < 6500
    assert light.color == kelvin_to_linear_srgb(light.temperature_k)
    path = ed.state.path
    key(ed, "S", ctrl=True)
    from lighteditor.io.preset_files import load

    assert load(path).lights[lamp].temperature_k == light.temperature_k


# ---- broken files and crash recovery (issue 11) -------------------------------------------
def test_bad_files_leave_the_scene_and_say_why(ed, tmp_path):
    st = ed.state
    before, path = st.preset.copy(), st.path
    (tmp_path / "deep.json").write_text("[" * 200_000)
    (tmp_path / "nul.json").write_bytes(b"\0" * 100)
    (tmp_path / "folder.glb").mkdir()
    (tmp_path / "nan.obj").write_text("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "cut.glb").write_bytes(b"glTF\x02\x00\x00\x00\xff\xff\x00\x00")
    doc = {"asset": {"version": "2.0"}, "nodes": [{"children": [1]}, {"children": [0]}]}
    (tmp_path / "cycle.gltf").write_text(json.dumps(doc))
    model_preset = json.loads((Path(path)).read_text())
    model_preset["scene"] = {"model": "nan.obj"}
    (tmp_path / "with_model.json").write_text(json.dumps(model_preset))
    attempts = [lambda: st.open(tmp_path / "deep.json"), lambda: st.open(tmp_path / "nul.json"),
                lambda: st.open(tmp_path / "with_model.json"),
                lambda: ed.open_model(tmp_path / "folder.glb"), lambda: ed.open_model(tmp_path / "nan.obj"),
                lambda: ed.open_model(tmp_path / "cut.glb"), lambda: ed.import_gltf(tmp_path / "cycle.gltf"),
                lambda: ed.import_gltf(tmp_path / "cut.glb")]
    names = ["deep.json", "nul.json", "with_model.json", "folder.glb", "nan.obj", "cut.glb", "cycle.gltf", "cut.glb"]
    for attempt, name in zip(attempts, names):
        st.last_error = ""
        assert attempt() is False
        frames(ed, 2)                                       # drawn in the Status section, no exception
        assert name in st.last_error and "\n" not in st.last_error, st.last_error
        assert st.preset == before and st.path == path and not st.dirty


def test_unsaved_work_found_is_offered_in_the_editor(ed, tmp_path):
    from lighteditor.editor.panel import RECTS
    from lighteditor.editor.recovery import Recovery
    from tests.test_recovery import crash_leaving

    folder = tmp_path / "recovery"
    crash_leaving(ed.state.path, folder, 6.5)
    own = ed.recovery
    ed.recovery = Recovery.start(ed.state, folder=folder)
    try:
        assert ed.recovery.asking
        frames(ed, 3)
        assert "recovery.restore" in RECTS
        key(ed, "F")                                        # shortcuts wait for the answer
        click(ed, "recovery.restore")
        assert not ed.recovery.asking
        assert ed.state.preset.lights[0].intensity == 6.5 and ed.state.dirty
        assert "restored unsaved work" in ed.state.message
        assert ed.recovery.file is not None and ed.recovery.file.parent == folder
        ed.state.undo()                                     # nothing to undo: the restore is the start
        assert ed.state.dirty
    finally:
        ed.recovery.close()
        ed.recovery = own
        ed.state.open(ed.state.path)


def test_falloff_plots_and_range(ed):
    """The selected light's falloff and cone plots (ImPlot) draw and edit nothing; the range
    checkbox gives a light glTF's window and undo takes it away."""
    from lighteditor.editor import panel

    spot = next(i for i, x in enumerate(ed.state.preset.lights) if x.type == "spot")
    ed.state.selected = spot
    panel.OPEN_PLOTS[0] = True
    try:
        before = ed.state.history.state_id
        frames(ed, 3)
        assert "falloff_plot" in panel.RECTS and "cone_plot" in panel.RECTS
        assert ed.state.history.state_id == before          # the plots read the state only
        panel.OPEN_PLOTS[0] = False
        frames(ed, 2)
        click(ed, f"light{spot}.range_on")
        light = ed.state.preset.lights[spot]
        assert light.range is not None and light.range > 0
        ed.state.undo()
        assert ed.state.preset.lights[spot].range is None
    finally:
        panel.OPEN_PLOTS[0] = False


def test_selected_light_is_primed_at_rest_so_its_drag_starts_with_a_relight(ed):
    lamp = [i for i, x in enumerate(ed.state.preset.lights) if x.type == "point"][0]
    for k in range(10):                                   # enough lights for relighting
        ed.state.edit("add").lights.append(type(ed.state.preset.lights[lamp])(
            color=(0.2, 0.2, 0.2), position=(k - 5.0, 1.0, 2.0)))
    ed.state.selected = lamp
    settle(ed)
    stats = ed.renderer.stats
    rebuilds = stats.rebuilds
    assert rebuilds >= 1                                  # primed while at rest
    ed.state.edit("move light", f"light{lamp}.position").lights[lamp].position = (2.5, 1.5, 1.0)
    frames(ed)
    assert stats.rebuilds == rebuilds and stats.relights >= 1


def test_view_timings_shows_the_split_and_costs_nothing_closed(ed):
    """View > Timings: the pass clock on while the window is open (frames measured, their
    split adding up), off and emptied when it closes; the editor keeps drawing either way."""
    from lighteditor.editor.timings import set_timings

    clock = ed.renderer.clock
    assert not clock.on and not clock.frames
    set_timings(ed, True)
    ed.state.preset.lights[1].intensity *= 1.01
    ed.state.changed_view()
    frames(ed, 4)
    assert len(clock.frames) >= 4 and clock.on
    last = clock.frames[-1]
    assert "ui" in last and abs(sum(v for k, v in last.items() if k != "total") - last["total"]) < 1e-9
    assert any("phong" in f for f in clock.frames)       # the frame that drew the scene
    set_timings(ed, False)
    frames(ed, 2)
    assert not clock.on and not clock.frames


def test_view_transform_in_the_output_section(ed):
    """Config, then view: each one undo step saying what changed; the viewport changes; the
    before switch shows standard without touching the preset; undo walks back."""
    ed.state.edit("exposure", "output.exposure_ev").exposure_ev = 2.0      # the floor clips in standard
    frames(ed, 4)
    start = ed.state.preset.copy()
    view = slice(screen(ed).shape[1] // 2, None)
    shot = screen(ed)[:, view].astype(int)
    click(ed, "view.config")
    click(ed, "view.config.item1")                          # OCIO's built-in config
    assert ed.state.preset.color_config == "builtin" and ed.state.preset.view == "standard"
    click(ed, "view.view")
    click(ed, "view.view.item1")                            # its first view: ACES 2.0 SDR
    p = ed.state.preset
    assert p.view.startswith("ACES 2.0") and ed.state.history.undo_label.endswith(p.view)
    frames(ed, 6)
    through = screen(ed)[:, view].astype(int)
    assert np.abs(through - shot).max() >= 20
    assert (shot >= 255).all(axis=-1).mean() > (through >= 255).all(axis=-1).mean() + 0.05
    click(ed, "view.before")
    frames(ed, 6)
    assert ed.state.view_before and ed.state.preset.view.startswith("ACES 2.0")
    back = np.abs(screen(ed)[:, view].astype(int) - shot).max(axis=-1)
    assert (back > 2).mean() < 0.02, (back > 2).mean()          # standard again (outlines: the AA passes)
    click(ed, "view.before")
    key(ed, "Z", ctrl=True)
    assert ed.state.preset.view == "standard" and ed.state.preset.color_config == "builtin"
    key(ed, "Z", ctrl=True)
    assert ed.state.preset == start
