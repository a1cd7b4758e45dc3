"""Widgets the panels share: ``RECTS``, where the main widgets were drawn this frame (tests
click them), and the small wrappers that record it."""

from __future__ import annotations

from imgui_bundle import imgui

__all__ = ["RECTS", "checkbox", "item_rect"]

RECTS: dict[str, tuple[float, float, float, float]] = {}


def item_rect() -> tuple[float, float, float, float]:
    """The last item's rectangle (x0, y0, x1, y1)."""
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    return (a.x, a.y, b.x, b.y)


def checkbox(label: str, value: bool, rect: str, tooltip: str = "") -> tuple[bool, bool]:
    """imgui.checkbox, its rectangle kept as RECTS[rect] (tests click it), its tooltip shown
    on hover; returns (changed, value)."""
    changed, value = imgui.checkbox(label, value)
    RECTS[rect] = item_rect()
    if tooltip and imgui.is_item_hovered():
        imgui.set_tooltip(tooltip)
    return changed, value
