"""The main menu bar and the help window (F1) with the table of shortcuts."""

from __future__ import annotations

from pathlib import Path

from .complexity_view import complexity_menu
from .files import preset_menu
from .footprint_view import select_label, select_silent
from .gizmos import FEW
from .ui_scale import px

__all__ = ["SHORTCUTS", "draw_help", "draw_menu"]

SHORTCUTS = [
    ("Ctrl+N", "new preset"), ("Ctrl+O", "open"), ("Ctrl+S", "save"), ("Ctrl+Shift+S", "save as"),
    ("Ctrl+Z", "undo"), ("Ctrl+Y / Ctrl+Shift+Z", "redo"), ("Ctrl+D", "duplicate the selected light"),
    ("Delete", "delete the selected light (the lights Edit > Select lights with no visible effect chose)"), ("F", "frame the scene"), ("F12", "screenshot"),
    ("F1", "this help"), ("Ctrl+Q", "quit"),
    ("left drag", "orbit (on empty viewport) / move the selected light (on its gizmo)"),
    ("middle drag or Shift+left drag", "pan"), ("wheel", "zoom"), ("click a gizmo", "select its light"),
    ("drag the aim handle", "aim the selected spot or directional light at what is under the cursor"),
    ("Esc", "Select tool"), ("T", "Target tool: click a point, the light aims at it"),
    ("H", "Specular tool: click a point, the highlight peaks there (hold and move to slide it)"),
    ("N", "Diffuse tool: click a point, the light shines down its normal"),
    ("B", "Shadow tool: press on an object, release where its shadow should fall"),
    ("L (View > Look through selected light)", "the viewport looks through the selected spot or "
     "directional light; orbit, pan, zoom steer it; L again gives the camera back"),
]


def draw_menu(editor) -> None:
    """The main menu bar: File, Edit, View, Help and the file's name (* when unsaved)."""
    imgui = editor.imgui
    if not imgui.begin_main_menu_bar():
        return
    editor.menu_height = imgui.get_window_size().y
    if imgui.begin_menu("File"):
        if imgui.menu_item_simple("New", "Ctrl+N"):
            editor.new()
        if imgui.menu_item_simple("Open...", "Ctrl+O"):
            editor.open_dialog()
        preset_menu(editor.state.settings.user_presets, editor.open_path)
        if imgui.begin_menu("Open recent", bool(editor.state.settings.recent)):
            for r in editor.state.settings.recent:
                if imgui.menu_item_simple(r):
                    editor.open_path(Path(r))
            imgui.end_menu()
        imgui.separator()
        if imgui.menu_item_simple("Save", "Ctrl+S"):
            editor.save()
        if imgui.menu_item_simple("Save As...", "Ctrl+Shift+S"):
            editor.save_as_dialog()
        imgui.separator()
        if imgui.menu_item_simple("Open Model..."):
            editor.open_model_dialog()
        if imgui.menu_item_simple("Import glTF lights..."):
            editor.import_gltf_dialog()
        if imgui.menu_item_simple("Export glTF lights..."):
            editor.export_gltf_dialog()
        if imgui.menu_item_simple("Export lights into..."):
            editor.export_into_dialog()
        if imgui.is_item_hovered():
            imgui.set_tooltip("glTF: a copy of the model's own file with its lights replaced by these;\n"
                              "everything else in it kept as it was. USD: a layer over the stage\n"
                              "holding only the lighting (the stage's file untouched)")
        imgui.separator()
        if imgui.menu_item_simple("Screenshot", "F12"):
            editor.screenshot()
        imgui.separator()
        if imgui.menu_item_simple("Quit", "Ctrl+Q"):
            editor.request_quit()
        imgui.end_menu()
    if imgui.begin_menu("Edit"):
        h = editor.state.history
        if imgui.menu_item_simple(f"Undo {h.undo_label}", "Ctrl+Z", False, h.can_undo()):
            editor.state.undo()
        if imgui.menu_item_simple(f"Redo {h.redo_label}", "Ctrl+Y", False, h.can_redo()):
            editor.state.redo()
        st = editor.state
        has = st.selected is not None
        if imgui.menu_item_simple("Duplicate light", "Ctrl+D", False, has):
            st.duplicate_light(st.selected)
        marked = f"Delete {len(st.marked)} selected lights" if st.marked else "Delete light"
        if imgui.menu_item_simple(marked, "Delete", False, has):
            st.delete_selection()
        label, ready = select_label(st)
        if imgui.menu_item_simple(label, "", False, ready):
            select_silent(st)
        if imgui.is_item_hovered():
            imgui.set_tooltip("the lights whose removal would move no pixel of this view by half a step of 8 bits\n"
                              "(measured at rest: lighteditor audit); Delete then removes them, one undo step")
        imgui.end_menu()
    if imgui.begin_menu("View"):
        g = editor.state.settings.gizmos
        for key, label in (("icons", "Light icons"), ("cones", "Spot cones"),
                           ("directions", "Directions"), ("ranges", "Light reach (1 step of 8 bits)"),
                           ("all", "Cones and reach for every light")):
            clicked, g[key] = imgui.menu_item(label, "", g.get(key, key not in ("ranges", "all")))
            if key == "all" and imgui.is_item_hovered():
                imgui.set_tooltip(f"off: with more than {FEW} lights, only the selected and the hovered light "
                                  "draw their cone, reach and direction; the others their icon")
        s = editor.state.settings
        clicked, shadows = imgui.menu_item("Shadows", "", s.shadows)
        if clicked:
            s.shadows = shadows
            editor.state.changed_view()
        if imgui.begin_menu("Anti-aliasing"):
            for n in (1, 2, 4, 8, 16):
                if imgui.menu_item(f"{n} sample{'s' if n > 1 else ''}" + (" (off)" if n == 1 else ""),
                                   "", s.samples == n)[0]:
                    s.samples = n
                    editor.state.changed_view()
            imgui.end_menu()
        clicked, clip = imgui.menu_item("Clipping", "", s.clipping)
        if imgui.is_item_hovered():
            imgui.set_tooltip("magenta and black stripes where the 8-bit output clips\n"
                              "(a channel at 255 before the clamp): lower the exposure there")
        if clicked:
            s.clipping = clip
        complexity_menu(editor)
        if imgui.menu_item_simple("Frame scene", "F"):
            editor.frame_scene()
        if imgui.menu_item("Look through selected light", "L", editor.state.look_through is not None)[0]:
            editor.toggle_look_through()
        if imgui.menu_item("Timings", "", editor.show_timings)[0]:
            from .timings import set_timings

            set_timings(editor, not editor.show_timings)
        if imgui.begin_menu("Navigation"):
            s = editor.state.settings
            s.adaptive = imgui.menu_item("Lower resolution while moving", "", s.adaptive)[1]
            changed, ms = imgui.slider_float("frame budget (ms)", float(s.frame_budget_ms), 5.0, 200.0, "%.0f")
            if changed:
                s.frame_budget_ms = float(ms)
            imgui.end_menu()
        interface_size_menu(editor)
        imgui.end_menu()
    if imgui.begin_menu("Help"):
        if imgui.menu_item_simple("Shortcuts", "F1"):
            editor.show_help = True
        imgui.end_menu()
    mark = " *" if editor.state.dirty else ""
    imgui.text_disabled(f"   {editor.state.path.name if editor.state.path else 'untitled'}{mark}")
    imgui.end_main_menu_bar()


def interface_size_menu(editor) -> None:
    """View > Interface size: Auto (the display's scale) or a fixed size, kept in the settings."""
    from .ui_scale import SIZES

    imgui = editor.imgui
    if not imgui.begin_menu("Interface size"):
        return
    s = editor.state.settings
    ui = editor.ui_scale
    if imgui.menu_item("Auto (the display's)", "", s.ui_scale == "auto")[0]:
        s.ui_scale = "auto"
    for v in SIZES:
        if imgui.menu_item(f"{v:.0%}", "", s.ui_scale != "auto" and abs(float(s.ui_scale) - v) < 1e-6)[0]:
            s.ui_scale = v
    imgui.separator()
    imgui.text_disabled(f"now {ui.scale:.0%}: {ui.source}")
    if ui.override is not None:
        imgui.text_disabled("(this run's --ui-scale or LIGHTEDITOR_UI_SCALE wins)")
    imgui.end_menu()


def draw_help(editor) -> None:
    """F1's window: every shortcut, its descriptions wrapped to the window (which fits the
    screen at any interface scale and scrolls when short); Esc or its close box closes it."""
    from .widgets import RECTS
    from .widgets import item_rect as _rect

    imgui = editor.imgui
    W, H = editor.wnd.size
    margin = px(16)
    wide = max(px(200), min(px(640), W - 2 * margin))
    imgui.set_next_window_pos(imgui.ImVec2(W / 2, H / 2), imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
    imgui.set_next_window_size(imgui.ImVec2(wide, 0), imgui.Cond_.appearing)
    imgui.set_next_window_size_constraints(imgui.ImVec2(px(200), px(80)),
                                           imgui.ImVec2(W - 2 * margin, H - editor.menu_height - 2 * margin))
    _, editor.show_help = imgui.begin("Help", True)
    editor.layout.record(imgui, "help")
    if imgui.is_window_focused(imgui.FocusedFlags_.root_and_child_windows) and imgui.is_key_pressed(imgui.Key.escape):
        editor.show_help = False
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.sizing_stretch_prop
    if imgui.begin_table("shortcuts", 2, flags):
        imgui.table_setup_column("keys", imgui.TableColumnFlags_.width_stretch, 1.0)
        imgui.table_setup_column("what", imgui.TableColumnFlags_.width_stretch, 2.0)
        for keys, what in SHORTCUTS:
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text_wrapped(keys)
            imgui.table_next_column()
            imgui.push_style_color(imgui.Col_.text, imgui.get_style_color_vec4(imgui.Col_.text_disabled))
            imgui.text_wrapped(what)
            imgui.pop_style_color()
            RECTS[f"help.{keys}"] = _rect()
        imgui.end_table()
    imgui.end()

