#!/usr/bin/env bash
# The README's pictures (share/doc/*.png), remade from the sample CT with the commands a user would type:
# the demo's anterior view in each preset, and a cut-away head (the skull and the soft tissue inside it, both
# grown with a clipping plane through the midline) seen from the right in the two example styles.
# Usage: tools/make_figures.sh [DPI]   (default 140; needs build/ and share/sample/cranium.nrrd, see setup.sh;
# the viewer's screenshots also xvfb-run and imagemagick's convert)
set -euo pipefail
cd "$(dirname "$0")/.."
dpi=${1:-140}
siv=build/cli/siv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A style file at the README's resolution: the preset or example with page.raster_dpi replaced.
at_dpi() { python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); s.setdefault("page",{})["raster_dpi"]=float(sys.argv[2]); print(json.dumps(s))' "$1" "$dpi"; }

"$siv" demo "$work/demo" -q >/dev/null
for preset in default outline copperplate engraving hatching stipple wash-hatching; do
  at_dpi "share/presets/$preset.json" >"$work/$preset.json"
  out=share/doc/cranium-$preset.png
  [ "$preset" = default ] && out=share/doc/cranium-demo.png
  "$siv" render --session "$work/demo/cranium.session.json" --style "$work/$preset.json" -o "$out" -f -q
  echo "wrote $out"
done

# The figure plate (README "Figure plates"): three views at one scale, labelled, with a scale bar, 175 mm wide
# at the session style's 300 dpi.
mkdir -p docs/img/plate
"$siv" plate --session "$work/demo/cranium.session.json" --views anterior,left,superior --labels --scale-bar \
  --width-mm 175 --size 1536 -o docs/img/plate/plate.png -f -q >/dev/null
echo "wrote docs/img/plate/plate.png"

# The cut-away: keep the patient's left half (voxel x >= 128) of the skull and of the soft tissue inside it.
"$siv" segment share/sample/cranium.nrrd --clip=-1,0,0,-128 \
  --segment skull --label 1 --range 300,3100 --grow 192,128,54 \
  --segment "soft tissue" --label 2 --tolerance 15 --grow 150,100,54 \
  -o "$work/cutaway.seg.nrrd" --session "$work/cutaway.session.json" >/dev/null
for example in cutaway-engraving cutaway-stipple-hatching; do
  at_dpi "share/examples/$example.json" >"$work/$example.json"
  "$siv" render --session "$work/cutaway.session.json" --style "$work/$example.json" --view right \
    -o "share/doc/$example.png" -f -q
  echo "wrote share/doc/$example.png"
done

# The viewer's illustration mode (under Xvfb): the matrix and parameters beside the preview, and the gallery.
if [ -x build/viewer/siv-viewer ]; then
  # ImageMagick's convert (Debian's, before any other convert on the PATH).
  im=$(command -v /usr/bin/convert || command -v convert || true)
  "$im" -version 2>/dev/null | grep -q ImageMagick || { echo "make_figures: needs imagemagick (apt-get install imagemagick)" >&2; exit 1; }
  cat >"$work/viewer.txt" <<SCRIPT
load share/sample/cranium.nrrd
size 1400 900
view anterior
seed 64 128 54
range 300 3100
grow-new skull
label 1
seed 150 100 54
tolerance 8
grow-new brain
label 2
mode illustrate
style engraving
technique 2 copperplate off
ui on
wait
screenshot-window $work/viewer-illustrate.png
gallery 9
screenshot-window $work/viewer-gallery.png
SCRIPT
  xvfb-run -a -s "-screen 0 1600x1200x24" build/viewer/siv-viewer --script "$work/viewer.txt" >/dev/null
  # Segment mode: viewer/README.md's walk-through (clicks at 800 x 800), then the window with its panels.
  cat >"$work/segment.txt" <<SCRIPT
load share/sample/cranium.nrrd
size 800 800
view anterior
clip on
clip-normal 1 0 0
clip-offset 0
rotate y 35
click 420 300
range 250 1500
grow-new skull
rotate y -70
click 440 620
range 1200 3100
grow
label 1
rotate y 45
size 1400 900
ui on
screenshot-window $work/viewer-segment.png
SCRIPT
  xvfb-run -a -s "-screen 0 1600x1200x24" build/viewer/siv-viewer --script "$work/segment.txt" >/dev/null
  for shot in viewer-segment viewer-illustrate viewer-gallery; do
    "$im" "$work/$shot.png" -resize 70% -strip "share/doc/$shot.png"  # the panels stay readable
    echo "wrote share/doc/$shot.png"
  done
fi
