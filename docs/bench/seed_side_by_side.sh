#!/bin/bash
# Issue 29's figures: the seed's three lights over the plane (bench/scenes.py few_lights(3),
# written to /tmp/seed3.json) and many_short_range (the shipped hundred_short.json) with its
# one-light twin (bench/scenes.py only_light: the moved light alone): full frames and drags,
# each command once a round, five rounds, medians of 30 frames, 640x360, this machine's llvmpipe.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
python - <<'PY'
from lighteditor.bench import drag_light_index
from lighteditor.bench.scenes import few_lights, only_light
from lighteditor.io.preset_files import load
from lighteditor.scene.presets import dumps
open("/tmp/seed3.json", "w").write(dumps(few_lights(3)))
many = load("presets/hundred_short.json")
open("/tmp/many_short.json", "w").write(dumps(many))
open("/tmp/many_short_one.json", "w").write(dumps(only_light(many, drag_light_index(many), "the moved light alone")))
PY
b() { lighteditor bench "$@" --size 640x360 --frames 30 --no-error 2>/dev/null | tail -1 | python -c "import json,sys; d=json.loads(sys.stdin.read()); print(' '.join(sys.argv[1:]), d.get('median_ms', d['ms_per_frame']), 'relights', d.get('relights', '-'), 'full', d.get('full_frames_chosen', '-'))" "$@"; }
for r in 1 2 3 4 5; do
  echo "round $r"
  b /tmp/seed3.json --strategy seed
  b /tmp/seed3.json
  b /tmp/seed3.json --drag --strategy seed
  b /tmp/seed3.json --drag
  b /tmp/many_short.json --drag --strategy seed
  b /tmp/many_short.json --drag
  b /tmp/many_short.json --drag --path full
  b /tmp/many_short_one.json --drag
done
