"""A light's IES profile in the panel (issue 32): the file (Choose... through the editor's
file dialog, Clear), its peak candela and lumens, the turn about the light's direction, and
a polar plot of the profile (candela against vertical angle, a few horizontal planes, the
nadir down as photometric reports draw it). Picking a file that cannot be read says so in
the Status section and changes nothing."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from imgui_bundle import imgui

from ..io.ies.lights import ies_path, load_profile
from ..io.ies.lm63 import IesError
from ..scene.lights import PointLight, SpotLight
from .ui_scale import px

__all__ = ["PICKS", "pick_profile", "profile_plot", "profile_section", "serve_pick"]

PICKS: list[int] = []        # lights whose "Choose..." was pressed this frame (serve_pick opens the dialog)
RECTS: dict[str, tuple[float, float, float, float]] = {}


def _rect(key: str) -> None:
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    RECTS[key] = (a.x, a.y, b.x, b.y)


def profile_section(state, i: int, light, k: str, track) -> None:
    """The profile's widgets for point and spot lights (``track``: the panel's gesture tracker)."""
    if not isinstance(light, (PointLight, SpotLight)):
        return
    # one line without a profile: the panel stays as short as it was
    if imgui.small_button("Choose...##ies"):
        PICKS.append(i)
    _rect("ies_choose")
    if imgui.is_item_hovered():
        imgui.set_tooltip("an IES photometric file (.ies, LM-63) shapes the light as a real luminaire")
    if light.ies:
        imgui.same_line()
        if imgui.small_button("Clear##ies"):
            lt = state.edit("clear IES profile", f"{k}.ies").lights[i]
            lt.ies, lt.profile, lt.ies_rotation_deg = None, None, 0.0
            state.history.close()
            return
        _rect("ies_clear")
    imgui.same_line()
    imgui.text(f"IES profile: {Path(light.ies).name if light.ies else 'none'}"
               + (" (not read)" if light.ies and light.profile is None else ""))
    if light.profile is None:
        return
    prof = light.profile
    imgui.text(f"peak {prof.peak:,.0f} cd, {_lumens(prof):,.0f} lm ({prof.symmetry})")
    if imgui.is_item_hovered():
        imgui.set_tooltip("the file's candela over its peak multiply colour x intensity x falloff:\n"
                          "the profile shapes the light, its intensity keeps its meaning")
    changed, turn = imgui.drag_float("profile turn", float(light.ies_rotation_deg), 0.5, -360.0, 360.0, "%.1f deg",
                                     imgui.SliderFlags_.always_clamp)
    track(state, f"{k}.ies_rotation")
    if changed:
        state.edit("turn IES profile", f"{k}.ies_rotation").lights[i].ies_rotation_deg = float(turn)


_LUMENS: dict[int, tuple] = {}


def _lumens(prof) -> float:
    """The profile's lumens, integrated once per profile (kept with it: an id is reused)."""
    got = _LUMENS.get(id(prof))
    if got is None or got[0] is not prof:
        got = _LUMENS[id(prof)] = (prof, prof.lumens())
    return got[1]


def serve_pick(editor) -> None:
    """Open the file dialog for a light whose Choose... was pressed."""
    if not PICKS:
        return
    i = PICKS.pop()
    PICKS.clear()
    st = editor.state
    light = st.preset.lights[i] if 0 <= i < len(st.preset.lights) else None
    if light is None:
        return
    folder = ies_path(light.ies, st.preset.base_dir).parent if light.ies else (
        st.path.parent if st.path and not st.is_shipped else Path.cwd())
    editor.file_dialog("open", lambda path: pick_profile(st, i, path), folder, suffixes=(".ies",),
                       title=f"IES profile for {light.name or light.type}")


def pick_profile(state, i: int, path) -> bool:
    """Give light ``i`` the profile in ``path`` (one undo step); a file that cannot be read
    is the Status section's error and nothing changes."""
    try:
        prof = load_profile(path)
    except IesError as e:
        state.last_error = str(e)
        return False
    lt = state.edit("IES profile", f"light{i}.ies").lights[i]
    lt.ies, lt.profile = str(Path(path).resolve()), prof
    state.history.close()
    state.last_error = ""
    state.message = f"{lt.name or 'light'}: IES profile {Path(path).name}" + "".join(
        f"\n{n}" for n in prof.notes)
    return True


OPEN_PLOT = [False]      # hold the plot's header open (tests and screenshots open it)
_HELD_SCROLL: list[float | None] = [None]    # the panel's scroll before it was held open
PLANES = (0.0, 45.0, 90.0)


def profile_plot(light) -> None:
    """ImPlot: the polar curves of the profile in a few vertical planes through its axis
    (horizontal angle h on the right, h + 180 on the left), candela outwards, the nadir down."""
    prof = getattr(light, "profile", None)
    if prof is None:
        return
    from imgui_bundle import implot

    if OPEN_PLOT[0]:
        imgui.set_next_item_open(True, imgui.Cond_.always)
    elif _HELD_SCROLL[0] is not None:        # let go: the panel scrolls back to where it was
        imgui.set_scroll_y(_HELD_SCROLL[0])
        _HELD_SCROLL[0] = None
    if not imgui.collapsing_header("Profile plot"):
        return
    _rect("ies_header")
    if OPEN_PLOT[0]:                          # held open: scrolled into view (ImPlot draws nothing clipped)
        if _HELD_SCROLL[0] is None:
            _HELD_SCROLL[0] = imgui.get_scroll_y()
        imgui.set_scroll_here_y(0.0)
    theta = np.linspace(0.0, 180.0, 361)
    width = max(px(120), imgui.get_content_region_avail().x)
    if implot.begin_plot("profile##ies", imgui.ImVec2(width, width), implot.Flags_.equal):
        _rect("ies_plot")
        top = prof.peak * 1.08
        implot.setup_axes("candela", "candela")
        implot.setup_axes_limits(-top, top, -top, top, imgui.Cond_.always)
        implot.setup_legend(implot.Location_.north_east)
        planes = (0.0,) if prof.symmetry == "round" else PLANES
        for h in planes:
            right = prof.shape(theta, h) * prof.peak
            left = prof.shape(theta, h + 180.0) * prof.peak
            t = np.radians(theta)
            xs = np.concatenate([-(left * np.sin(t))[::-1], right * np.sin(t)])
            ys = np.concatenate([-(left * np.cos(t))[::-1], -right * np.cos(t)])
            implot.plot_line(f"{h:g} / {h + 180:g} deg", xs, ys, implot.Spec(line_weight=2.0))
        ring = np.linspace(0.0, 2 * math.pi, 97)
        for frac in (0.5, 1.0):
            implot.plot_line(f"##ring{frac}", frac * prof.peak * np.cos(ring), frac * prof.peak * np.sin(ring),
                             implot.Spec(line_weight=0.5))
        implot.end_plot()
