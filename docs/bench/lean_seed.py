"""Ours against the seed design as its users write it (issue 43 item 7): the seed's shader
drawn straight into an 8-bit framebuffer, its uniforms set by name every frame, one pass
(gpu/seed.py ``draw_lean``: ``bench --strategy seed``), against our renderer (culled) on the
seed's own scene, full frames and one light's drag, side by side in one process: each round
times 30 frames of each (the order turned every round), five rounds; ``--busy`` runs a
CPU-bound process beside it throughout (another program on the user's machine).

    python docs/bench/lean_seed.py [--busy] [--size 640x360] [--rounds 5]
"""

from __future__ import annotations

import argparse
import multiprocessing
import os


def _spin() -> None:
    while True:
        pass


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--busy", action="store_true")
    ap.add_argument("--size", default="640x360")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=30)
    a = ap.parse_args()
    size = tuple(int(v) for v in a.size.split("x"))
    from lighteditor.bench import drag_light_index
    from lighteditor.bench.frames import median, side_by_side, time_frames
    from lighteditor.bench.scenes import few_lights
    from lighteditor.gpu.renderer import Renderer, create_headless_context

    busy = multiprocessing.Process(target=_spin, daemon=True) if a.busy else None
    if busy:
        busy.start()
    try:
        ctx = create_headless_context()
        p = few_lights(3)
        renderers = {"seed": Renderer(ctx, strategy="seed"), "ours": Renderer(ctx)}
        for r in renderers.values():           # (programs compiled, scene built)
            time_frames(r, p, size, 3)
        full = side_by_side(renderers, {"seed": p, "ours": p}, size, a.frames, a.rounds)
        k = drag_light_index(p)

        def move(q, i):                        # one light dragged a step each frame, as the editor does
            x = q.lights[k]
            x.position = (x.position[0] + 0.01 * (1 if i % 2 else -1), x.position[1], x.position[2])

        drag = {name: [] for name in renderers}
        for rnd in range(a.rounds):
            for name in (list(renderers) if rnd % 2 == 0 else list(reversed(renderers))):
                drag[name].append(median(time_frames(renderers[name], p, size, a.frames, edit=move)))
    finally:
        if busy:
            busy.terminate()
    print(f"{p.name} at {size[0]}x{size[1]}, {ctx.info['GL_RENDERER']}, {os.cpu_count()} CPUs, "
          f"{'a CPU-bound process beside it' if a.busy else 'nothing else running'}; ms per frame, medians of "
          f"{a.frames}")
    print("| round | full: lean seed / ours | drag: lean seed / ours |")
    print("|---|---|---|")
    for i in range(a.rounds):
        fs, fo, ds, do = 1000 * full["seed"][i], 1000 * full["ours"][i], 1000 * drag["seed"][i], 1000 * drag["ours"][i]
        print(f"| {i + 1} | {fs:.2f} / {fo:.2f} ({fs / fo:.2f}x) | {ds:.2f} / {do:.2f} ({ds / do:.2f}x) |")


if __name__ == "__main__":
    main()
