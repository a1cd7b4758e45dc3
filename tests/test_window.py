"""The editor in a real window under Xvfb (skipped where Xvfb or xdotool are missing)."""

from __future__ import annotations

import contextlib
import ctypes
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tests.xserver import start_x, stop_x

ROOT = Path(__file__).resolve().parent.parent
needs_x = pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xdotool") and shutil.which("import")),
                             reason="Xvfb, xdotool and ImageMagick are needed (.ci/run installs them)")


@pytest.fixture(scope="module")
def display():
    proc, name = start_x("1400x900x24")
    yield name
    stop_x(proc)


def start(display, tmp_path, *args):
    env = dict(os.environ, DISPLAY=display, LIGHTEDITOR_CONFIG_DIR=str(tmp_path / "config"),
               PYTHONPATH=os.pathsep.join([str(ROOT)] + os.environ.get("PYTHONPATH", "").split(os.pathsep)))
    env.pop("PYOPENGL_PLATFORM", None)
    log = open(tmp_path / "editor.log", "w")
    proc = subprocess.Popen([sys.executable, "-m", "lighteditor", *args], env=env, cwd=tmp_path,
                            stdout=log, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 60
    wid, seen = None, None
    while time.monotonic() < deadline:
        assert proc.poll() is None, (tmp_path / "editor.log").read_text()
        out = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", "lighteditor"], env=env,
                             capture_output=True, text=True)
        ids = out.stdout.split()
        # the same window twice, 0.3 s apart, that answers to its name: on a loaded machine the
        # first visible window can be replaced (a window re-made at the display's scale)
        named = ids and subprocess.run(["xdotool", "getwindowname", ids[-1]], env=env, capture_output=True,
                                       text=True).returncode == 0
        if named and ids[-1] == seen:
            wid = int(seen)
            break
        seen = ids[-1] if named else None
        time.sleep(0.3)
    assert wid is not None, "no editor window appeared"
    time.sleep(2.0)
    return proc, wid, env


def window_title(env, wid, expected: str, seconds: float = 30.0) -> str:
    """The window's title once it reads ``expected`` (the editor sets it after its first
    frame, which on a loaded machine may come after ``start`` returns), or the last one read."""
    deadline = time.monotonic() + seconds
    while True:
        title = subprocess.run(["xdotool", "getwindowname", str(wid)], env=env, capture_output=True,
                               text=True, check=False).stdout.strip()
        if title == expected or time.monotonic() > deadline:
            return title
        time.sleep(0.3)


def press(env, wid, combo):
    """Focus the window and type a key combination through XTEST, as a user would."""
    r = subprocess.run(["xdotool", "windowfocus", "--sync", str(wid)], env=env, timeout=10,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr + subprocess.run(["xdotool", "search", "--name", "lighteditor"],
                                                         env=env, capture_output=True, text=True).stdout
    subprocess.run(["xdotool", "key", combo], env=env, check=True, timeout=10)
    time.sleep(0.5)


def grab(env, path):
    subprocess.run(["import", "-window", "root", str(path)], env=env, check=True, timeout=30)
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"))


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def send_wm_delete(display: str, wid: int) -> None:
    """What a window manager's close button sends: a WM_DELETE_WINDOW client message."""
    x = ctypes.cdll.LoadLibrary("libX11.so.6")
    x.XOpenDisplay.restype = ctypes.c_void_p
    x.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x.XInternAtom.restype = ctypes.c_ulong
    x.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]

    class ClientMessage(ctypes.Structure):
        _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong), ("send_event", ctypes.c_int),
                    ("display", ctypes.c_void_p), ("window", ctypes.c_ulong),
                    ("message_type", ctypes.c_ulong), ("format", ctypes.c_int),
                    ("data", ctypes.c_long * 5), ("pad", ctypes.c_long * 12)]

    d = x.XOpenDisplay(display.encode())
    ev = ClientMessage(type=33, window=wid, message_type=x.XInternAtom(d, b"WM_PROTOCOLS", 0), format=32)
    ev.data[0] = x.XInternAtom(d, b"WM_DELETE_WINDOW", 0)
    ev.data[1] = 0
    x.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long, ctypes.c_void_p]
    x.XSendEvent(d, wid, 0, 0, ctypes.byref(ev))
    x.XFlush.argtypes = [ctypes.c_void_p]
    x.XFlush(d)
    x.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x.XCloseDisplay(d)


@contextlib.contextmanager
def editor(display, tmp_path, shipped: str):
    """The editor on a copy of a shipped preset; killed at the end if it is still running."""
    preset = tmp_path / "scene.json"
    shutil.copy(ROOT / "presets" / shipped, preset)
    proc, wid, env = start(display, tmp_path, str(preset))
    try:
        yield proc, wid, env, preset
    finally:
        if proc.poll() is None:
            proc.kill()


@needs_x
def test_window_draws_scene_and_panel_idles_and_quits_on_ctrl_q(display, tmp_path):
    with editor(display, tmp_path, "spot_stage.json") as (proc, wid, env, _):
        img = grab(env, tmp_path / "shot.png")
        panel = img[100:700, 20:300]
        view = img[100:780, 500:1250]
        assert panel.std() > 10 and view.std() > 10
        # the scene's green spot pool is there (spot_stage.json) and the panel is ImGui grey
        g = view.astype(int)
        assert ((g[..., 1] - g[..., 0] > 40) & (g[..., 1] - g[..., 2] > 40)).sum() > 500
        # idle: no redraws, next to no CPU
        time.sleep(1.0)
        c0 = cpu_seconds(proc.pid)
        time.sleep(10.0)
        idle = cpu_seconds(proc.pid) - c0
        print(f"CPU seconds over 10 s idle: {idle:.3f}")
        assert idle < 1.0
        press(env, wid, "ctrl+q")
        assert proc.wait(20) == 0


@needs_x
def test_window_close_button_and_unsaved_question(display, tmp_path):
    with editor(display, tmp_path, "three_lights.json") as (proc, wid, env, preset):
        # an edit (orbit the camera), then close: the editor asks instead of quitting
        subprocess.run(["xdotool", "mousemove", "900", "500", "mousedown", "1"], env=env, check=True)
        for i in range(8):
            subprocess.run(["xdotool", "mousemove", str(900 - 12 * i), "500"], env=env, check=True)
            time.sleep(0.05)
        subprocess.run(["xdotool", "mouseup", "1"], env=env, check=True)
        title = window_title(env, wid, "* scene.json - lighteditor")
        assert title == "* scene.json - lighteditor"        # the unsaved marker
        send_wm_delete(display, wid)
        time.sleep(2.0)
        assert proc.poll() is None, "closed without asking about unsaved changes"
        press(env, wid, "Escape")                # cancel the question
        press(env, wid, "ctrl+s")
        time.sleep(0.5)
        send_wm_delete(display, wid)
        assert proc.wait(20) == 0
        from lighteditor.io.preset_files import load

        assert load(preset).camera.position != (0.0, 6.0, 12.0)      # the orbit was saved


def test_no_display_prints_one_line(tmp_path):
    env = dict(os.environ, LIGHTEDITOR_CONFIG_DIR=str(tmp_path), PYTHONPATH=str(ROOT))
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    r = subprocess.run([sys.executable, "-m", "lighteditor"], env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 1
    assert r.stderr.strip() == "lighteditor: no display: use `lighteditor render`, or set DISPLAY"


@needs_x
def test_window_geometry_and_layout_persist(display, tmp_path):
    import json

    with editor(display, tmp_path, "three_lights.json") as (proc, wid, env, _):
        subprocess.run(["xdotool", "windowsize", str(wid), "1100", "700"], env=env, check=True)
        time.sleep(1.0)
        press(env, wid, "ctrl+q")
        assert proc.wait(20) == 0
    config = tmp_path / "config"
    settings = json.loads((config / "settings.json").read_text())
    assert settings["window_size"] == [1100, 700]
    assert str((tmp_path / "scene.json").resolve()) in settings["recent"]
    assert "[Window][Lights]" in (config / "imgui.ini").read_text()
    with editor(display, tmp_path, "three_lights.json") as (proc, wid, env, _):
        out = subprocess.run(["xdotool", "getwindowgeometry", str(wid)], env=env, capture_output=True,
                             text=True).stdout
        assert "1100x700" in out                       # the next run opens at the saved size
        press(env, wid, "ctrl+q")
        assert proc.wait(20) == 0


def _ground_scene(tmp_path: Path) -> Path:
    """A cube over nothing, as a GLB (tests/test_normals.py), and a preset that stands it
    on its ground under a shadow-casting sun."""
    import json

    from test_normals import cube_authored, write_glb

    write_glb(tmp_path / "cube.glb", [cube_authored()], [{"mesh": 0, "translation": [0, 0.5, 0]}], [0])
    doc = {"format": "lighteditor-preset", "version": 3, "name": "cube on its ground",
           "scene": {"model": "cube.glb", "ground": True},
           "camera": {"position": [2.6, 2.2, 3.4], "target": [0.3, 0.2, -0.2], "near": 0.05, "far": 100},
           "background": [0.02, 0.02, 0.03],
           "lights": [{"type": "ambient", "color": [0.05, 0.05, 0.05]},
                      {"type": "directional", "color": [0.9, 0.85, 0.8], "direction": [0.7, -1.0, 0.4],
                       "cast_shadows": True}]}
    (tmp_path / "scene.json").write_text(json.dumps(doc))
    return tmp_path / "scene.json"


@needs_x
def test_a_model_stands_on_a_ground_that_shows_its_shadow(display, tmp_path):
    preset = _ground_scene(tmp_path)
    proc, wid, env = start(display, tmp_path, str(preset))
    try:
        img = grab(env, tmp_path / "ground.png")
        shutil.copy(tmp_path / "ground.png", ROOT / "docs" / "bench" / "editor_ground.png") \
            if os.environ.get("LIGHTEDITOR_KEEP_SHOTS") else None
        ground = img[560:780, 420:1250].astype(int)     # below the cube: only the ground is there
        lum = ground.mean(axis=-1)
        lit = lum > 120                                 # the sunlit ground
        shade = lum < 70                                # its shadow: the ambient light only
        assert lit.mean() > 0.3, f"no lit ground ({lit.mean():.2f})"
        assert shade.mean() > 0.03, f"no shadow on the ground ({shade.mean():.3f})"
    finally:
        proc.kill()


@needs_x
def test_a_gltf_scene_opens_through_its_own_camera(display, tmp_path):
    import json
    import struct

    from test_normals import cube_authored, write_glb

    f = write_glb(tmp_path / "shot.glb", [cube_authored()], [{"mesh": 0}], [0])
    data = f.read_bytes()
    n = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + n])
    doc["nodes"].append({"name": "cam", "camera": 0, "translation": [0.0, 0.0, 3.0]})
    doc["scenes"][0]["nodes"].append(1)
    doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1, "zfar": 20}}]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + data[20 + n:]
    f.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    proc, wid, env = start(display, tmp_path, str(f))
    try:
        title = window_title(env, wid, "* untitled - lighteditor")
        assert title == "* untitled - lighteditor"           # a new, unsaved preset of the scene
        img = grab(env, tmp_path / "scene.png")
        view = img[120:780, 420:1380].astype(int)
        # head-on through the file's camera: the cube's front face, one flat colour, fills the middle
        mid = view[250:400, 380:580]
        assert mid.mean() > 30 and mid.std(axis=(0, 1)).max() < 8
    finally:
        proc.kill()


@needs_x
def test_lights_with_no_visible_effect_are_greyed_selected_and_deleted_in_one_step(display, tmp_path):
    """The rig of tests/test_audit.py in a real window: at rest the light list greys the six
    lights that change nothing; Edit > Select lights with no visible effect, Delete, Ctrl+S
    leaves the four that matter in the file; Ctrl+Z, Ctrl+S brings all ten back."""
    import lighteditor as le
    from tests.test_audit import rig

    preset = tmp_path / "rig.json"
    le.save(rig(), preset)
    names = [x.name for x in rig().lights]
    proc, wid, env = start(display, tmp_path, str(preset))
    try:
        time.sleep(6.0)                                   # at rest: the footprints are measured
        img = grab(env, tmp_path / "list.png").astype(int)
        row = {n: img[52 + 23 * i: 70 + 23 * i, 60:250].max() for i, n in enumerate(names[:9])}
        assert all(row[n] > 200 for n in ("fill", "key", "spot", "sun")), row          # white text
        assert all(row[n] < 170 for n in ("far", "zero", "off", "sky", "faint")), row  # greyed
        subprocess.run(["xdotool", "mousemove", "--window", str(wid), "68", "10", "click", "1"], env=env,
                       check=True)
        time.sleep(1.0)
        grab(env, tmp_path / "menu.png")
        subprocess.run(["xdotool", "mousemove", "--window", str(wid), "150", "102", "click", "1"], env=env,
                       check=True)
        time.sleep(1.0)
        subprocess.run(["xdotool", "mousemove", "--window", str(wid), "900", "600"], env=env, check=True)
        press(env, wid, "Delete")
        press(env, wid, "ctrl+s")
        assert window_title(env, wid, "rig.json - lighteditor") == "rig.json - lighteditor"
        kept = [x.name for x in le.load(preset).lights]
        assert kept == ["fill", "key", "spot", "sun"], (tmp_path / "editor.log").read_text()
        press(env, wid, "ctrl+z")
        press(env, wid, "ctrl+s")
        assert window_title(env, wid, "rig.json - lighteditor") == "rig.json - lighteditor"
        assert [x.name for x in le.load(preset).lights] == names         # one undo step
        press(env, wid, "ctrl+q")
        assert proc.wait(20) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
