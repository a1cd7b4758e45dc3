"""A frame where only the interface changes (the mouse hovering over the viewport), in the
headless editor on a preset, side by side in one process: as before issue 43 (the viewport
encoded every frame, every light's cone and reach drawn) against now (the viewport's kept
8 bits copied in: gpu/screen_cache.py; among many lights, icons: editor/gizmos.py; the
interface beside the viewport copied in: editor/ui_layer.py), and each change alone. Whole
frames, wall clock around ``ctx.finish()``; medians of alternating rounds. (Finishing each
frame leaves llvmpipe's rasterising no overlap with the next frame's Python, as a window's
frames have: docs/benchmarks.md gives the real window's figures beside these.)

    python docs/bench/ui_frames.py presets/hundred_short.json 1280x800 1     # ui scale 1
    python docs/bench/ui_frames.py presets/hundred_short.json 1280x800 2     # 200 %
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

import numpy as np


def main() -> None:
    preset, size, scale = sys.argv[1], sys.argv[2], sys.argv[3]
    w, h = (int(v) for v in size.split("x"))
    os.environ["LIGHTEDITOR_CONFIG_DIR"] = tempfile.mkdtemp()
    os.environ["LIGHTEDITOR_DIALOGS"] = "imgui"
    from lighteditor.editor.app import create_app

    app = create_app(preset, window="headless", size=(w, h), ui_scale=scale)
    for _ in range(400):                     # at rest: refined, footprints measured
        app.wnd.render(0.0, 1 / 60)
        if not app.needs_frame():
            break
    app._last_input -= 100.0
    vx, vy, vw, vh = app.viewport()
    serve = app.renderer.screen_cache.serve
    gizmos = app.state.settings.gizmos
    configs = {"before (encode, every cone)": (False, True, False), "kept viewport only": (True, True, False),
               "icons only": (False, False, False), "kept viewport and icons": (True, False, False),
               "now (... and the interface beside the viewport kept)": (True, False, True)}
    times: dict[str, list[float]] = {k: [] for k in configs}
    step = 0
    for _ in range(5):
        for name, (cache, every, layer) in configs.items():
            app.renderer.screen_cache.serve = serve if cache else (lambda *a: False)
            gizmos["all"] = every
            app.ui.on = layer
            for i in range(12):
                step += 1
                app.on_mouse_move(vx + vw * (0.3 + 0.4 * (step % 17) / 17), vy + vh * 0.5, 1, 0)
                app._last_input -= 100.0           # a hover: no scene work
                app.ctx.finish()
                t0 = time.perf_counter()
                app.wnd.render(0.0, 1 / 60)
                app.ctx.finish()
                if i >= 2:                         # (the first frames rebuild the gizmo lines)
                    times[name].append(1000 * (time.perf_counter() - t0))
    base = np.median(times["before (encode, every cone)"])
    print(f"{preset} {w}x{h}, ui scale {app.ui_scale.scale:.0%}, viewport {vw}x{vh}, "
          f"{len(app.state.preset.lights)} lights, {app.ctx.info['GL_RENDERER']}")
    print("| frame of the interface only | median ms | against before |")
    print("|---|---|---|")
    for name, ts in times.items():
        print(f"| {name} | {np.median(ts):.1f} | {np.median(ts) / base:.2f}x |")


if __name__ == "__main__":
    main()
