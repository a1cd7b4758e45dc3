#!/bin/bash
# Issue 31's figure of docs/benchmarks.md: the 1,310,720-triangle sphere of
# make_production_files.py (/tmp/inst) as a USD stage (sphere.usdc, points and vertex normals,
# written with usd-core) and as our GLB, each opened, drawn once and written as a PNG by
# `lighteditor render` in a process of its own; five rounds, each file once a round, side by side.
cd "$(dirname "$0")/../.." || exit 1
. .venv/bin/activate
render() { /usr/bin/time -f "$1 %e s %M KB" lighteditor render "/tmp/inst/$2.json" -o "/tmp/inst/$2.png" --size 640x360 --samples 1 2>&1 | grep -v wrote; }
for r in 1 2 3 4 5; do
  render "usd" sphere.usdc
  render "glb" sphere.glb
done
# and `bench --model` (load, first frame; in one process each, the same five rounds)
for r in 1 2 3 4 5; do
  for f in sphere.usdc sphere.glb; do
    lighteditor bench --model /tmp/inst/$f 2>/dev/null | tail -1 | python -c "import json,sys; d=json.loads(sys.stdin.read()); print('bench --model', d['model'].rsplit('/',1)[-1], 'load_ms', d['load_ms'], 'open_ms', d['open_ms'])"
  done
done
