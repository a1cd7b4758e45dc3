#!/bin/bash
# docs/editor.png (1280x800, 96 dpi) and docs/editor-200.png (200 %: 192 dpi, Xft.dpi 192):
# the editor on the shipped spot_stage preset, opened by its name in the repository (no path
# of this machine shows), under Xvfb with a fresh settings folder; the window's own pixels
# after the progressive frames settle. Run from anywhere: bash docs/editor_screenshots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-.venv/bin/python}
shoot() {   # display, screen geometry, dpi, window size, output
  local d=$1 screen=$2 dpi=$3 size=$4 out=$5 cfg
  cfg=$(mktemp -d)
  Xvfb "$d" -screen 0 "${screen}x24" -dpi "$dpi" -nolisten tcp -noreset & local xvfb=$!
  sleep 1
  echo "Xft.dpi: $dpi" | DISPLAY=$d xrdb -merge
  DISPLAY=$d LIGHTEDITOR_CONFIG_DIR=$cfg "$PY" -m lighteditor presets/spot_stage.json & local app=$!
  local wid=""
  for _ in $(seq 60); do
    wid=$(DISPLAY=$d xdotool search --onlyvisible --name lighteditor 2>/dev/null | head -1) && [ -n "$wid" ] && break
    sleep 1
  done
  DISPLAY=$d xdotool windowsize "$wid" ${size/x/ } windowmove "$wid" 0 0
  sleep 25                                   # the anti-aliased frames at rest, the footprints
  DISPLAY=$d import -window "$wid" "$out"
  kill "$app" "$xvfb" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$cfg"
  echo "$out: $(identify -format '%wx%h' "$out")"
}
shoot :93 1280x800 96 1280x800 docs/editor.png
shoot :94 2000x1300 192 1800x1170 docs/editor-200.png
