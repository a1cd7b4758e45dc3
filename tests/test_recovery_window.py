"""Crash recovery in a real window under Xvfb: edit, SIGKILL, start again, restore."""

from __future__ import annotations

import shutil
import subprocess
import time

from tests.test_window import ROOT, display, needs_x, press, start  # noqa: F401 - display is a fixture


def title(env, wid) -> str:
    return subprocess.run(["xdotool", "getwindowname", str(wid)], env=env, capture_output=True,
                          text=True).stdout.strip()


def orbit(env) -> None:
    subprocess.run(["xdotool", "mousemove", "900", "500", "mousedown", "1"], env=env, check=True)
    for i in range(8):
        subprocess.run(["xdotool", "mousemove", str(900 - 12 * i), "500"], env=env, check=True)
        time.sleep(0.05)
    subprocess.run(["xdotool", "mouseup", "1"], env=env, check=True)


def wait_for(predicate, seconds: float) -> float:
    t0 = time.monotonic()
    while not predicate():
        assert time.monotonic() - t0 < seconds, "timed out"
        time.sleep(0.1)
    return time.monotonic() - t0


@needs_x
def test_sigkill_then_restore(display, tmp_path):  # noqa: F811 - the fixture
    from lighteditor.io.preset_files import load

    preset = tmp_path / "scene.json"
    shutil.copy(ROOT / "presets" / "three_lights.json", preset)
    original = load(preset).camera.position
    recovery = tmp_path / "config" / "recovery"
    proc, wid, env = start(display, tmp_path, str(preset))
    try:
        orbit(env)
        time.sleep(0.5)
        assert title(env, wid) == "* scene.json - lighteditor"
        t_edit = time.monotonic()
        wait_for(lambda: any(recovery.glob("*.scene.json")), 15)
        waited = time.monotonic() - t_edit
        print(f"recovery copy written {waited:.1f} s after the edit")
        assert waited < 8
        copy = next(recovery.glob("*.scene.json"))
        time.sleep(3)                                        # the newest copy (debounced)
        recovered = load(copy).camera
        assert recovered.position != original
        proc.kill()                                          # SIGKILL: no chance to clean up
        proc.wait(10)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert copy.exists()
    proc, wid, env = start(display, tmp_path, str(preset))
    try:
        assert title(env, wid) == "scene.json - lighteditor"     # the saved file, and the question
        press(env, wid, "Return")                                # Restore
        wait_for(lambda: title(env, wid) == "* scene.json - lighteditor", 10)   # restored: unsaved
        assert not copy.exists()                                 # replaced by this session's own copy
        press(env, wid, "ctrl+s")
        wait_for(lambda: load(preset).camera.position != original, 10)
        assert load(preset).camera == recovered                  # the killed session's edit, saved
        wait_for(lambda: not any(recovery.glob("*.json")), 10)   # saved: nothing left to recover
        press(env, wid, "ctrl+q")
        assert proc.wait(20) == 0
        assert list(recovery.iterdir()) == []                    # clean quit: no copy, no lock
    finally:
        if proc.poll() is None:
            proc.kill()
