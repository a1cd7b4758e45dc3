"""The panel's output section: the encoding, the exposure and the view transform
(lighteditor/color/): the config (the default: the settings' file, $OCIO or OCIO's built-in
CG config; built-in; Blender's; a path typed in), its views ("standard": our clip and sRGB)
and looks, and a before/after switch that shows the picture through standard without
changing the preset. A view that cannot be applied says
why in one line, and the picture is drawn as standard (gpu/view_transform.py)."""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from imgui_bundle import imgui

from ..color import (
    ViewError,
    ViewSpec,
    load_config,
    resolve,
    set_user_config,
    spec_of,
    user_config,
    view_choices,
)
from ..color.config import source_of
from ..scene.lights import ENCODINGS
from .widgets import RECTS, checkbox, item_rect

__all__ = ["CONFIGS", "output_section", "view_section"]

STANDARD_LABEL = "standard (clip at 1)"     # ours, not a config's "Standard"
CONFIGS = ("", "builtin", "blender")          # the config choices besides a typed path
_CONFIG_LABELS = {"": "default ($OCIO or built-in)", "builtin": "OCIO built-in (ACES 2.0)",
                  "blender": "Blender's (AgX, Filmic, ...)"}


def _choices(config: str, base_dir: Path | None, display: str):
    return _choices_in(config, base_dir, display, user_config(), os.environ.get("OCIO"))


@lru_cache(maxsize=32)
def _choices_in(config: str, base_dir: Path | None, display: str, user: str, env: str | None):
    try:
        views, looks, display = view_choices(config, base_dir, display)
        return views, looks, ""
    except ViewError as e:
        return ["standard"], [], str(e)


def _problem(spec: ViewSpec) -> str:
    return _problem_in(spec, user_config(), os.environ.get("OCIO"))


@lru_cache(maxsize=32)
def _problem_in(spec: ViewSpec, user: str, env: str | None) -> str:
    try:
        resolve(spec)
        return ""
    except ViewError as e:
        return str(e)


def _combo(label: str, now: int, items: list[str], key: str | None = None):
    """A combo whose items' rectangles are kept (RECTS: "view.<label>.item<k>"): (changed, index)."""
    key = key or f"view.{label}"
    pick = now
    if imgui.begin_combo(label, items[now] if 0 <= now < len(items) else ""):
        for k, item in enumerate(items):
            if imgui.selectable(item, k == now)[0]:
                pick = k
            RECTS[f"{key}.item{k}"] = item_rect()
        imgui.end_combo()
    RECTS[key] = item_rect()
    return pick != now, pick


def _settings_config(state) -> None:
    """The settings' config file (what a preset's default config means before $OCIO): typed,
    applied on Enter where it loads (else the message says why and the old one stays)."""
    s = state.settings
    changed, text = imgui.input_text("config file", s.ocio_config, imgui.InputTextFlags_.enter_returns_true)
    RECTS["view.config_file"] = item_rect()
    if imgui.is_item_hovered():
        imgui.set_tooltip("a config.ocio of your own (Enter to apply): what the default colour\n"
                          "config means, before $OCIO and OCIO's built-in one; empty for none")
    if changed and text.strip() != s.ocio_config:
        path = text.strip()
        if path:
            try:
                load_config(source_of(path))
            except ViewError as e:
                state.message = str(e)
                return
        s.ocio_config = path
        set_user_config(path)
        state.message = f"colour config file: {path or 'none'}"
        state.changed_view()


def output_section(state, track) -> None:
    """The output: encoding (standard's), exposure (a drag: one undo step, ``track``) and the
    view transform."""
    p = state.preset
    imgui.begin_disabled(p.view != "standard")       # a view encodes for its display itself
    changed, idx = imgui.combo("encoding", ENCODINGS.index(p.encoding), list(ENCODINGS))
    imgui.end_disabled()
    RECTS["encoding"] = item_rect()
    if changed:
        state.edit("output encoding").encoding = ENCODINGS[idx]
    changed, ev = imgui.drag_float("exposure", p.exposure_ev, 0.01, -32.0, 32.0, "%+.2f EV",
                                   imgui.SliderFlags_.always_clamp)      # the format's whole range
    track(state, "output.exposure_ev")
    if imgui.is_item_hovered():
        imgui.set_tooltip("radiance times 2^EV before the 8-bit encoding (PNG, the view);\n"
                          "EXR files record it and leave the radiance as it is.\n"
                          "View > Clipping shows what clips; double-click to type")
    if changed:
        state.edit("exposure", "output.exposure_ev").exposure_ev = max(-32.0, min(32.0, float(ev)))
    view_section(state)


def view_section(state) -> None:
    """Config, view, look and before/after for ``state.preset``; each choice one undo step."""
    p = state.preset
    labels = [_CONFIG_LABELS[c] for c in CONFIGS]
    at = CONFIGS.index(p.color_config) if p.color_config in CONFIGS else -1
    style = imgui.get_style()
    button = imgui.calc_text_size("file").x + 2 * style.frame_padding.x + style.item_inner_spacing.x
    imgui.set_next_item_width(imgui.calc_item_width() - button)
    changed, idx = _combo("##colour config", at if at >= 0 else len(CONFIGS),
                          labels + ([p.color_config] if at < 0 else []), "view.config")
    imgui.same_line(0.0, style.item_inner_spacing.x)
    if imgui.small_button("file"):
        imgui.open_popup("colour config file")
    RECTS["view.config_button"] = item_rect()
    if imgui.is_item_hovered():
        imgui.set_tooltip("a config.ocio of your own, kept in the settings: what the default\n"
                          "colour config means, before $OCIO and OCIO's built-in one")
    imgui.same_line(0.0, style.item_inner_spacing.x)
    imgui.text("colour config")
    if imgui.begin_popup("colour config file"):
        _settings_config(state)
        imgui.end_popup()
    elif user_config() != state.settings.ocio_config:      # the settings as loaded
        set_user_config(state.settings.ocio_config)
        state.changed_view()
    if changed and idx < len(CONFIGS) and CONFIGS[idx] != p.color_config:
        state.edit(f"colour config {labels[idx]}", "output.config").color_config = CONFIGS[idx]
    views, looks, problem = _choices(p.color_config, p.base_dir, p.display)
    shown = views if p.view in views else [*views, p.view]
    labels = [STANDARD_LABEL if v == "standard" else v for v in shown]
    now = shown.index(p.view)
    changed, idx = _combo("view", now, labels)
    if imgui.is_item_hovered():
        imgui.set_tooltip("the view transform after the exposure: \"standard\" clips at 1 and encodes\n"
                          "sRGB; AgX and Filmic (Blender's config) and ACES roll highlights off.\n"
                          "PNGs and the viewport go through it; EXRs stay scene-linear")
    if changed and shown[idx] != p.view:
        e = state.edit(f"view {shown[idx]}", "output.view")
        e.view = shown[idx]
        if e.look and e.look not in looks:
            e.look = ""
    if p.view != "standard":
        names = ["none", *looks]
        cur = names.index(p.look) if p.look in names else 0
        changed, idx = _combo("look", cur, names if p.look in names or not p.look else [*names, p.look],
                              "view.look")
        if changed:
            look = "" if idx == 0 else names[idx] if idx < len(names) else p.look
            if look != p.look:
                state.edit(f"look {look or 'none'}", "output.look").look = look
        changed, before = checkbox("before (standard)", state.view_before, "view.before",
                                   "show the picture through standard, as it was before the view;\n"
                                   "the preset keeps its view")
        if changed:
            state.view_before = before
            state.changed_view()
    problem = problem or (_problem(spec_of(p)) if p.view != "standard" else "")
    if problem:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(imgui.ImVec4(1.0, 0.6, 0.3, 1.0), f"{problem}; drawn as standard")
        imgui.pop_text_wrap_pos()
