#!/usr/bin/env bash
# Frames per second of siv-viewer while rotating the sample CT (as while dragging), the time to the full-
# quality frame after the mouse stops, and the cost of a classification change, under Xvfb (Mesa llvmpipe),
# for the four settings panels on/off x lighting on/off, measured back to back in one process so they share
# the machine's load (other jobs on the two cores change absolute figures by 2-3x; compare the ratios).
# The view is 800 x 800 px in all four: the window is 1140 x 800 with the panels, 800 x 800 without, and
# each setting starts from the default (anterior) view framed for that view.
# Usage: viewer/measure_fps.sh [BUILD_DIR] [FRAMES] [ROUNDS]   (default build, 60 frames, 3 rounds).
# Prints every benchmark line, then the median of the rounds per setting.
set -euo pipefail
build=${1:-build}
frames=${2:-60}
rounds=${3:-3}
script=$(mktemp)
out=$(mktemp)
trap 'rm -f "$script" "$out"' EXIT
for ((r = 0; r < rounds; ++r)); do
  for ui in on off; do
    if [ "$ui" = on ]; then printf 'size 1140 800\nui on\n'; else printf 'ui off\nsize 800 800\n'; fi
    for light in on off; do printf 'view anterior\nlighting %s\nbenchmark-rotate %s\n' "$light" "$frames"; done
  done
done >"$script"
xvfb-run -a -s "-screen 0 1280x1024x24" "$build/viewer/siv-viewer" --size 1140x800 --script "$script" | grep '^benchmark' | tee "$out"
echo "median of $rounds rounds (panels, lighting: frames/s rotating; ms to the full frame after the mouse stops):"
sed -E 's/.*panels (on|off), lighting (on|off),.*: ([0-9.]+) frames\/s.* ([0-9]+) ms after the mouse stops.*/\1 \2 \3 \4/' "$out" >"$out.table"
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
for ui in on off; do
  for light in on off; do
    fps=$(awk -v u="$ui" -v l="$light" '$1 == u && $2 == l { print $3 }' "$out.table" | median)
    ms=$(awk -v u="$ui" -v l="$light" '$1 == u && $2 == l { print $4 }' "$out.table" | median)
    printf '  panels %-3s lighting %-3s  %5s frames/s rotating  %5s ms to the full frame\n' "$ui" "$light" "$fps" "$ms"
  done
done
rm -f "$out.table"
