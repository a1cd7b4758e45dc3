"""The view transform in the panel's output section (lighteditor/color/): the config (the
default: $OCIO or OCIO's built-in CG config; built-in; Blender's; a path typed in), its
views ("standard": our clip and sRGB) and looks, and a before/after switch that shows the
picture through standard without changing the preset. A view that cannot be applied says
why in one line, and the picture is drawn as standard (gpu/view_transform.py)."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from imgui_bundle import imgui

from ..color import ViewError, ViewSpec, resolve, spec_of, view_choices

__all__ = ["CONFIGS", "view_section"]

STANDARD_LABEL = "standard (clip at 1)"     # ours, not a config's "Standard"
CONFIGS = ("", "builtin", "blender")          # the config choices besides a typed path
_CONFIG_LABELS = {"": "default ($OCIO or built-in)", "builtin": "OCIO built-in (ACES 2.0)",
                  "blender": "Blender's (AgX, Filmic, ...)"}


@lru_cache(maxsize=32)
def _choices(config: str, base_dir: Path | None, display: str):
    try:
        views, looks, display = view_choices(config, base_dir, display)
        return views, looks, ""
    except ViewError as e:
        return ["standard"], [], str(e)


@lru_cache(maxsize=32)
def _problem(spec: ViewSpec) -> str:
    try:
        resolve(spec)
        return ""
    except ViewError as e:
        return str(e)


def _combo(label: str, now: int, items: list[str], rects: dict, rect_of, key: str | None = None):
    """A combo whose items' rectangles are kept (``rects``: "view.<label>.item<k>"): (changed, index)."""
    key = key or f"view.{label}"
    pick = now
    if imgui.begin_combo(label, items[now] if 0 <= now < len(items) else ""):
        for k, item in enumerate(items):
            if imgui.selectable(item, k == now)[0]:
                pick = k
            rects[f"{key}.item{k}"] = rect_of()
        imgui.end_combo()
    rects[key] = rect_of()
    return pick != now, pick


def view_section(state, rects: dict, rect_of) -> None:
    """Config, view, look and before/after for ``state.preset``; each choice one undo step."""
    p = state.preset
    labels = [_CONFIG_LABELS[c] for c in CONFIGS]
    at = CONFIGS.index(p.color_config) if p.color_config in CONFIGS else -1
    changed, idx = _combo("colour config", at if at >= 0 else len(CONFIGS),
                          labels + ([p.color_config] if at < 0 else []), rects, rect_of, "view.config")
    if changed and idx < len(CONFIGS) and CONFIGS[idx] != p.color_config:
        state.edit(f"colour config {labels[idx]}", "output.config").color_config = CONFIGS[idx]
    views, looks, problem = _choices(p.color_config, p.base_dir, p.display)
    shown = views if p.view in views else [*views, p.view]
    labels = [STANDARD_LABEL if v == "standard" else v for v in shown]
    now = shown.index(p.view)
    changed, idx = _combo("view", now, labels, rects, rect_of)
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
                              rects, rect_of, "view.look")
        if changed:
            look = "" if idx == 0 else names[idx] if idx < len(names) else p.look
            if look != p.look:
                state.edit(f"look {look or 'none'}", "output.look").look = look
        changed, before = imgui.checkbox("before (standard)", state.view_before)
        rects["view.before"] = rect_of()
        if imgui.is_item_hovered():
            imgui.set_tooltip("show the picture through standard, as it was before the view;\n"
                              "the preset keeps its view")
        if changed:
            state.view_before = before
            state.changed_view()
    problem = problem or (_problem(spec_of(p)) if p.view != "standard" else "")
    if problem:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(imgui.ImVec4(1.0, 0.6, 0.3, 1.0), f"{problem}; drawn as standard")
        imgui.pop_text_wrap_pos()
