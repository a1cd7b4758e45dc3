#!/bin/bash
# Issue 44's figure of docs/benchmarks.md: what reading a stage in a worker process costs
# (io/usd/worker.py), on the 1,310,720-triangle sphere of make_production_files.py
# (/tmp/inst/sphere.usdc) and on the fuzzer's small seed stage: `lighteditor render` of its
# preset in a process of its own, worker against LIGHTEDITOR_USD_IN_PROCESS=1, five rounds,
# alternating; then load_mesh alone, in one process, five rounds each way.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
[ -f /tmp/inst/sphere.usdc.json ] || python docs/bench/make_production_files.py
mkdir -p /tmp/iso && python - <<'PY'
import sys
sys.path.insert(0, "tests")
from usd_mutants import PART, STAGE
from pathlib import Path
Path("/tmp/iso/model.usda").write_text(STAGE)
Path("/tmp/iso/part.usda").write_text(PART)
from lighteditor.scene.lights import DirectionalLight, Preset
from lighteditor.scene.presets import dumps
Path("/tmp/iso/seed.json").write_text(dumps(Preset(name="seed", scene="model", model="/tmp/iso/model.usda",
                                                   lights=[DirectionalLight()])))
PY
render() { /usr/bin/time -f "$1 %e s" lighteditor render "$2" -o /tmp/iso/out.png --size 640x360 --samples 1 2>&1 | grep " s$"; }
for r in 1 2 3 4 5; do
  render "sphere worker" /tmp/inst/sphere.usdc.json
  LIGHTEDITOR_USD_IN_PROCESS=1 render "sphere in-process" /tmp/inst/sphere.usdc.json
  render "seed worker" /tmp/iso/seed.json
  LIGHTEDITOR_USD_IN_PROCESS=1 render "seed in-process" /tmp/iso/seed.json
done
python - <<'PY'
import os, statistics, time
from lighteditor.io import models
for path in ("/tmp/inst/sphere.usdc", "/tmp/iso/model.usda"):
    got = {"worker": [], "in-process": []}
    for r in range(5):
        for how in ("worker", "in-process"):
            os.environ.pop("LIGHTEDITOR_USD_IN_PROCESS", None)
            if how == "in-process":
                os.environ["LIGHTEDITOR_USD_IN_PROCESS"] = "1"
            models._CACHE.clear()
            t = time.perf_counter()
            models.load_mesh(path)
            got[how].append(time.perf_counter() - t)
    w, i = statistics.median(got["worker"]), statistics.median(got["in-process"])
    print(f"load_mesh {path}: worker {w:.3f} s, in-process {i:.3f} s (medians of 5), {w / i:.2f}x, "
          f"+{w - i:.3f} s; worker {[round(x, 3) for x in got['worker']]}, in-process {[round(x, 3) for x in got['in-process']]}")
PY
