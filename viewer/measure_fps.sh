#!/usr/bin/env bash
# Frames per second of siv-viewer while rotating the sample CT (as while dragging), the time to the full-
# quality frame after the mouse stops, and the cost of a classification change, under Xvfb (Mesa llvmpipe).
# Usage: viewer/measure_fps.sh [BUILD_DIR] [FRAMES]   (default build, 60 frames). The view is 800 x 800 px;
# the window is 1140 x 800 with the panels drawn, as a user sees it. Runs three times; read the best as the
# machine's figure (other jobs on the cores make the rest slower).
set -euo pipefail
build=${1:-build}
frames=${2:-60}
script=$(mktemp)
trap 'rm -f "$script"' EXIT
printf 'ui on\nbenchmark-rotate %s\n' "$frames" >"$script"
for run in 1 2 3; do
  xvfb-run -a -s "-screen 0 1280x1024x24" "$build/viewer/siv-viewer" --size 1140x800 --script "$script" | grep '^benchmark'
done
