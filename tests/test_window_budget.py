"""The frame budget in a real window under Xvfb (issue 43): a light's slider, its gizmo and an
orbit, each dragged with pauses, on the default preset with six lights and on hundred_short;
the editor's own whole-frame log (``--frame-log``) says what each frame drew and took.
Skipped where Xvfb or xdotool are missing."""

from __future__ import annotations

import copy
import json
import subprocess
import time

import numpy as np
import pytest

from tests.test_window import ROOT, display, needs_x, start  # noqa: F401 - display: the fixture

# (timings: the same on every Python, so under .ci/run's first only, as the other `once` tests)
pytestmark = [needs_x, pytest.mark.once]

BUDGET = 33.0                     # View > Navigation's default
AT_REST_WORK = ("refine", "prime", "footprints")
LIST_ROW = 52 + 23 * 2 + 8        # the third light in the list ("lamp", "point 2"), selected first
# where the default window (1280x800 at 100 %) shows them, and a step to drag by: the intensity
# slider of the light selected, the x arrow of its translate gizmo, floor with no light to orbit from
GESTURES = {"six": [("slider", (130, 348), (3, 0)), ("gizmo", (1012, 338), (4, 0)),
                    ("orbit", (1150, 720), (-8, 0))],
            "hundred_short": [("slider", (130, 414), (3, 0)), ("gizmo", (620, 193), (4, 0)),
                              ("orbit", (960, 640), (-8, 0))]}


def _six_lights(tmp_path):
    p = json.loads((ROOT / "presets" / "three_lights.json").read_text())
    point = copy.deepcopy(p["lights"][2])
    point.update(name="point 2", position=[-2.5, 1.2, 2.0])
    spot = copy.deepcopy(p["lights"][3])
    spot.update(name="spot 2", position=[2.5, 4.0, 2.0], direction=[-0.3, -1.0, -0.2])
    p["lights"] += [point, spot]
    path = tmp_path / "six.json"
    path.write_text(json.dumps(p))
    return path


def _drag(env, wid, start_xy, step, pauses):
    """Press at ``start_xy``, move by ``step`` 16 times (every fourth move after a pause of
    ``pauses`` s, longer than the editor's AT_REST), release; returns (press, release) times."""
    def xd(*a):
        subprocess.run(["xdotool", *map(str, a)], env=env, check=True, timeout=10)

    xd("mousemove", "--window", wid, *start_xy)
    time.sleep(0.4)
    down = time.perf_counter()
    xd("mousedown", "1")
    for i in range(16):
        xd("mousemove_relative", "--", *step)
        time.sleep(pauses if i % 4 == 3 else 0.04)
    up = time.perf_counter()
    xd("mouseup", "1")
    return down, up


def _end(xy, step):
    """Where a drag from ``xy`` by 16 ``step`` s ends."""
    return xy[0] + 16 * step[0], xy[1] + 16 * step[1]


def _frames(log, t0, t1):
    rows = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
    return [r for r in rows if t0 <= r["t"] <= t1]


def _parts(rows) -> dict:
    """The median of each part of ``rows`` (ms) and their smallest scale."""
    parts = {k: round(float(np.median([r.get(k, 0.0) for r in rows])), 1)
             for k in ("scene", "refine", "viewport", "gizmos", "ui", "swap")}
    return {**parts, "scale": min(r["scale"] for r in rows)}


def _check_gesture(log, name, down, up):
    """Inside the gesture (after the press reached a frame): nothing at rest, moving frames
    within the budget (or whole and under it)."""
    inside = _frames(log, down + 0.2, up)
    moving = [r for r in inside if r["kind"] == "scene"]
    assert len(moving) >= 8, (name, inside)
    rest = [r for r in inside if r["kind"] in AT_REST_WORK]
    assert not rest, f"{name}: work at rest inside the gesture: {rest}"
    ms = np.array([r["ms"] for r in moving])
    full = all(r["scale"] == 1.0 for r in moving)
    assert np.median(ms) <= 1.1 * BUDGET or (full and np.median(ms) <= BUDGET), (name, ms.tolist(), _parts(moving))
    return float(np.median(ms)), _parts(moving)


def _check_rest(log, name, t0, t1):
    """After the gesture: refinement in slices, each frame answering input within about the budget."""
    after = [r for r in _frames(log, t0, t1) if r["kind"] == "refine"]
    assert len(after) >= 3, (name, _frames(log, t0, t1))
    ms = np.array([r["ms"] for r in after])
    assert np.median(ms) <= 1.1 * BUDGET and np.percentile(ms, 90) <= 2.0 * BUDGET, (name, ms.tolist(), _parts(after))
    return float(np.median(ms)), _parts(after)


@pytest.mark.parametrize("preset", ["six", "hundred_short"])
def test_slider_gizmo_and_orbit_hold_the_frame_budget(display, tmp_path, preset):  # noqa: F811
    path = _six_lights(tmp_path) if preset == "six" else ROOT / "presets" / "hundred_short.json"
    log = tmp_path / "frames.jsonl"
    proc, wid, env = start(display, tmp_path, str(path), "--frame-log", str(log))
    report = {}
    try:
        time.sleep(4.0)
        subprocess.run(["xdotool", "mousemove", "--window", str(wid), "120", str(LIST_ROW), "click", "1"],
                       env=env, check=True, timeout=10)
        time.sleep(3.0)
        for name, xy, step in GESTURES[preset]:
            # timings on 2 shared cores under Xvfb are noisy: a gesture over its budget is
            # dragged once more (back the way it came), and that one must hold it
            for attempt, sign in enumerate((1, -1)):
                at = xy if sign > 0 or name == "orbit" else _end(xy, step)     # (the handle moved with it)
                down, up = _drag(env, wid, at, (sign * step[0], step[1]), 0.3)
                time.sleep(3.0)
                try:
                    report[name] = _check_gesture(log, f"{preset} {name}", down, up)
                    report[name + " at rest"] = _check_rest(log, f"{preset} {name}", up + 0.2, up + 3.0)
                    break
                except AssertionError:
                    if attempt:
                        raise
                    report[name + " (over, dragged again)"] = True
        print(preset, report)
    finally:
        proc.terminate()
        proc.wait(20)
