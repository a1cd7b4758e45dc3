"""The footprints audit's cost (issue 43 item 8): each light drawn alone over only its own
rectangle (footprints/footprint.py) against the same audit drawing each light alone over the
whole frame (the tree before, ``--before``: a checkout of an earlier commit), side by side:
each round runs both, one process each (the order turned every round), on each scene.

    python docs/bench/audit_rects.py --before /path/to/older/checkout [--rounds 3] [--size 640x360]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

ONE = r"""
import json, sys, time
from lighteditor.bench.scenes import generated_scene
from lighteditor.footprints.footprint import audit
from lighteditor.gpu.renderer import Renderer, create_headless_context
from lighteditor.io.preset_files import load
from lighteditor.io.resources import data_dir
name, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
p = load(data_dir("presets") / "hundred_short.json") if name == "hundred_short" else \
    generated_scene(int(name.split("_")[1]), seed=int(name.split("_")[1]))
ctx = create_headless_context()
r = Renderer(ctx)
r.render_float(p, (w, h))                   # the programs compiled before the clock starts
t0 = time.perf_counter()
a = audit(r, p, (w, h))
s = time.perf_counter() - t0
drawn = [x for x in a.lights if x.drawn]
shaded = sum(getattr(x, "shaded", 0) or w * h for x in drawn) / max(1, len(drawn)) / (w * h)
print(json.dumps({"s": s, "drawn": len(drawn), "shaded": shaded, "renderer": ctx.info["GL_RENDERER"],
                  "footprints": [(x.pixels, x.max_steps) for x in a.lights]}))
"""


def run(root: str, name: str, size) -> dict:
    env = dict(os.environ, PYTHONPATH=root)
    out = subprocess.run([sys.executable, "-c", ONE, name, str(size[0]), str(size[1])], env=env, cwd=root,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--before", required=True)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--size", default="640x360")
    ap.add_argument("--scenes", default="hundred_short,plane_100")
    a = ap.parse_args()
    size = tuple(int(v) for v in a.size.split("x"))
    print("| scene | lights drawn alone | frame shaded per light, rectangles | audit s, whole frames | "
          "audit s, rectangles | x faster | footprints equal |")
    print("|---|---:|---:|---:|---:|---:|---|")
    renderer = None
    for name in a.scenes.split(","):
        times = {"before": [], "after": []}
        seen = {}
        for k in range(a.rounds):
            order = [("before", a.before), ("after", str(ROOT))]
            for tag, root in order if k % 2 == 0 else order[::-1]:
                got = run(root, name, size)
                times[tag].append(got["s"])
                seen[tag] = got
        renderer = seen["after"]["renderer"]
        b, f = statistics.median(times["before"]), statistics.median(times["after"])
        same = seen["before"]["footprints"] == seen["after"]["footprints"]
        print(f"| {name} | {seen['after']['drawn']} | {seen['after']['shaded']:.2f} | {b:.1f} | {f:.1f} | "
              f"{b / f:.2f} | {'yes' if same else 'NO'} |", flush=True)
    print(f"\n{a.rounds} rounds each, medians; {size[0]}x{size[1]}; {renderer}; {os.cpu_count()} CPUs")


if __name__ == "__main__":
    main()
