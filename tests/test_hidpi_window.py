"""The real window at 96 and 192 dpi (issue 30): an X server at that dpi with ``Xft.dpi`` set
as desktops set it (what pyglet reads), and ``--ui-scale`` over it. The menu bar and a line
of text are measured in screenshots of the window; a click on the View menu at 200 % opens
it. The layout at every size and scale: tests/test_ui_scale.py."""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from test_window import ROOT, grab, start

from tests.xserver import start_x, stop_x

needs_x = pytest.mark.skipif(not all(shutil.which(t) for t in ("Xvfb", "xdotool", "import", "xrdb")),
                             reason="Xvfb, xdotool, ImageMagick and xrdb are needed (.ci/run installs them)")


def x_server(dpi: int):
    """An X server at ``dpi`` with Xft.dpi set; -noreset keeps the resource once xrdb leaves."""
    proc, name = start_x("2000x1300x24", "-dpi", str(dpi))
    env = dict(os.environ, DISPLAY=name)
    subprocess.run(["xrdb", "-nocpp", "-merge"], input=f"Xft.dpi: {dpi}\n", text=True, env=env, check=True)
    assert f"Xft.dpi:\t{dpi}" in subprocess.run(["xrdb", "-query"], env=env, capture_output=True, text=True, check=False).stdout
    return proc, name


def menu_bar(img: np.ndarray) -> tuple[int, int, list]:
    """(the menu bar's height, the height of its first word "File", the column spans of its
    words) in a screenshot whose window is at the screen's top-left: the rows from the top
    with the bar's colour right of the menus' names, the bright pixels (text) over it."""
    col = img[:, 600].astype(int)
    bar = col[3]
    rows = 3
    while rows < len(col) and np.abs(col[rows] - bar).max() <= 3:
        rows += 1
    bright = img[:rows, :500].astype(int).min(axis=2) > 150
    xs = np.flatnonzero(bright.any(axis=0))
    words = np.split(xs, np.flatnonzero(np.diff(xs) > rows // 2) + 1)     # File, Edit, View, Help, ...
    ys = np.flatnonzero(bright[:, words[0][0]:words[0][-1] + 1].any(axis=1))
    return rows, int(ys[-1] - ys[0] + 1), words


def shoot(tmp_path: Path, dpi: int, *args) -> tuple[np.ndarray, object, int, dict]:
    proc_x, display = x_server(dpi)
    preset = tmp_path / "scene.json"
    shutil.copy(ROOT / "presets" / "three_lights.json", preset)
    proc, wid, env = start(display, tmp_path, *args, str(preset))
    subprocess.run(["xdotool", "windowmove", "--sync", str(wid), "0", "0"], env=env, timeout=10, check=False)
    time.sleep(1.5)
    return grab(env, tmp_path / f"shot{dpi}.png"), (proc, proc_x), wid, env


def stop(procs) -> None:
    editor, x = procs
    if editor.poll() is None:
        editor.kill()
        editor.wait(10)
    stop_x(x)


@needs_x
def test_the_interface_follows_xft_dpi_and_the_override(tmp_path):
    sizes = {}
    for key, dpi, args in (("96", 96, ()), ("192", 192, ()), ("96 --ui-scale 2", 96, ("--ui-scale", "2"))):
        run = tmp_path / key.replace(" ", "_")
        run.mkdir()
        img, procs, wid, env = shoot(run, dpi, *args)
        try:
            bar, text, words = menu_bar(img)
            sizes[key] = (bar, text)
            if key == "192":
                # a click on the View menu at 200 %: its menu opens under it
                x, y = int(words[2].mean()), bar // 2
                subprocess.run(["xdotool", "mousemove", "--window", str(wid), str(x), str(y), "click", "1"],
                               env=env, check=True, timeout=10)
                time.sleep(1.5)
                after = grab(env, run / "menu.png")
                below = np.abs(after[sizes[key][0] + 10:sizes[key][0] + 200, x:x + 200].astype(int)
                               - img[sizes[key][0] + 10:sizes[key][0] + 200, x:x + 200].astype(int))
                assert below.max() > 40, "the View menu did not open"
        finally:
            stop(procs)
    print(sizes)
    (bar1, text1), (bar2, text2), (bar3, text3) = sizes["96"], sizes["192"], sizes["96 --ui-scale 2"]
    assert 14 <= bar1 <= 24
    assert abs(bar2 - 2 * bar1) <= 2 and abs(bar3 - 2 * bar1) <= 2, sizes
    assert abs(text2 - 2 * text1) <= 2 and abs(text3 - 2 * text1) <= 2, sizes
