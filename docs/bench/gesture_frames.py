"""The editor's whole frames during gestures, as a user meets them: the editor in a real window
under Xvfb (llvmpipe), a light selected in the list, then each gesture dragged with xdotool
(16 moves, a 0.3 s pause after every fourth), and its own frame log (``--frame-log``) read
back: per gesture the median whole frame and scene part while it moves, the smallest
resolution scale, and in the 3 s after it the median and the longest frame (what input waits
for while the view refines). Runs the editor from ``--source`` (a checkout: the commit before
a change, or this one), so before and after run the same script on the same machine.

    python docs/bench/gesture_frames.py --source /tmp/before --preset six.json --scale 1 \\
        --select 120,106 --gesture slider:130,348:3 --gesture gizmo:1012,338:4 --gesture orbit:1150,720:-8
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _xd(env, *args) -> None:
    subprocess.run(["xdotool", *map(str, args)], env=env, check=True, timeout=10)


def _window(env, deadline: float) -> int:
    while time.monotonic() < deadline:
        out = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", "lighteditor"], env=env,
                             capture_output=True, text=True).stdout.split()
        if out:
            return int(out[-1])
        time.sleep(0.3)
    raise SystemExit("no editor window appeared")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", default=str(Path(__file__).resolve().parents[2]))
    ap.add_argument("--preset", required=True)
    ap.add_argument("--scale", default="1")
    ap.add_argument("--select", default="120,106", help="window point that selects a light (its list row)")
    ap.add_argument("--gesture", action="append", default=[], help="name:x,y:dx (16 moves of dx pixels)")
    ap.add_argument("--display", default=":71")
    ap.add_argument("--after", type=float, default=3.0, help="seconds after the release read as at rest")
    ap.add_argument("--log", help="keep the editor's frame log here")
    ap.add_argument("--budget", type=float, default=33.0, help="the frame budget (View > Navigation's)")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    xvfb = subprocess.Popen(["Xvfb", a.display, "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    env = dict(os.environ, DISPLAY=a.display, LIGHTEDITOR_CONFIG_DIR=str(tmp / "config"),
               LIGHTEDITOR_DIALOGS="imgui", PYTHONPATH=a.source)
    env.pop("PYOPENGL_PLATFORM", None)
    time.sleep(1.5)
    log = tmp / "frames.jsonl"
    editor = subprocess.Popen([sys.executable, "-m", "lighteditor", "--ui-scale", a.scale, "--frame-log", str(log),
                               str(Path(a.preset).resolve())], env=env, cwd=tmp,
                              stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        wid = _window(env, time.monotonic() + 60)
        time.sleep(5.0)
        _xd(env, "mousemove", "--window", wid, *a.select.split(","))
        _xd(env, "click", "1")
        time.sleep(4.0)
        rows = {}
        for g in a.gesture:
            name, xy, dx = g.split(":")
            x, y = (int(v) for v in xy.split(","))
            _xd(env, "mousemove", "--window", wid, x, y)
            time.sleep(0.4)
            down = time.perf_counter()
            _xd(env, "mousedown", "1")
            for i in range(16):
                _xd(env, "mousemove_relative", "--", dx, 0)
                time.sleep(0.3 if i % 4 == 3 else 0.04)
            up = time.perf_counter()
            _xd(env, "mouseup", "1")
            time.sleep(a.after)
            frames = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
            moving = [f for f in frames if down + 0.2 <= f["t"] <= up and f["kind"] == "scene"]
            after = [f for f in frames if up + 0.1 <= f["t"] <= up + a.after and f["kind"] not in ("ui", "still")]
            rows[name] = (moving, after)
        renderer = subprocess.run([sys.executable, "-c", "import moderngl; c = moderngl.create_standalone_context("
                                   "backend='egl'); print(c.info['GL_RENDERER'])"], capture_output=True, text=True,
                                  env=dict(os.environ)).stdout.strip()
        print(f"{Path(a.preset).name} at {float(a.scale):.0%}, source {a.source}, {renderer}, {os.cpu_count()} CPUs")
        print("| gesture | moving frames | median whole ms | median scene ms | smallest scale "
              f"| at rest: frames | median ms | p90 ms | longest ms | refine: median, longest ms | over {a.budget:g} ms |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for name, (moving, after) in rows.items():
            def med(fs, k):
                return float(np.median([f.get(k, 0.0) for f in fs])) if fs else float("nan")
            scales = [f["scale"] for f in moving] or [float("nan")]
            print(f"| {name} | {len(moving)} | {med(moving, 'ms'):.1f} | {med(moving, 'scene'):.1f} | "
                  f"{min(scales):.3f} | {len(after)} | {med(after, 'ms'):.1f} | "
                  f"{np.percentile([f['ms'] for f in after], 90) if after else float('nan'):.1f} | "
                  f"{max((f['ms'] for f in after), default=float('nan')):.1f} | {med(after, 'refine'):.1f}, "
                  f"{max((f.get('refine', 0.0) for f in after), default=float('nan')):.1f} | "
                  f"{np.mean([f['ms'] > a.budget for f in after]) if after else float('nan'):.0%} |")
    finally:
        editor.terminate()
        editor.wait(20)
        if a.log and log.exists():
            Path(a.log).write_text(log.read_text())
        xvfb.terminate()


if __name__ == "__main__":
    main()
