#!/usr/bin/env bash
# End-to-end tests of the `siv` command line: help, exit codes, messages, and no partial output.
# Usage: cli_test.sh SIV_BINARY SAMPLE_CT
set -u
siv=$1
ct=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

check() {  # check NAME CONDITION...: runs the condition, counts the result
  local name=$1
  shift
  if "$@"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAILED: $name"
    echo "  stdout: $(head -c 600 "$tmp/out")"
    echo "  stderr: $(head -c 600 "$tmp/err")"
  fi
}
run() { "$siv" "$@" >"$tmp/out" 2>"$tmp/err"; echo $? >"$tmp/rc"; }
rc_is() { [ "$(cat "$tmp/rc")" = "$1" ]; }
out_has() { grep -qF -- "$1" "$tmp/out"; }
err_has() { grep -qF -- "$1" "$tmp/err"; }

run --help
check "help exits 0" rc_is 0
check "help lists info" out_has "info"
check "help lists convert" out_has "convert"
run info --help
check "info --help exits 0" rc_is 0
check "info --help shows an example" out_has "Examples:"
run --version
check "version" out_has "siv 0."

run info "$ct"
check "info on the sample CT exits 0" rc_is 0
check "info prints the size" out_has "256 x 256 x 108"
check "info prints the type" out_has "int16"
check "info prints the spacing" out_has "0.957031 0.957031 1.5 mm"
check "info prints the unit" out_has "HU"
check "info prints the range" out_has "-1024 .. 2986"
check "info prints a histogram" out_has "histogram: 16 bins"

run
check "no command is bad usage (2)" rc_is 2
run frobnicate
check "unknown command is bad usage (2)" rc_is 2
run info "$tmp/missing.nrrd"
check "missing file exits 2" rc_is 2
check "missing file is named" err_has "missing.nrrd"
run info "$ct" --bins 0
check "bad --bins exits 2" rc_is 2
check "bad --bins names the option" err_has "--bins"
run info "$ct" --max-memory 0.001
check "over the memory limit exits 2" rc_is 2
check "over the memory limit says how to raise it" err_has "--max-memory"

head -c 4000 "$ct" >"$tmp/truncated.nrrd"
run convert "$tmp/truncated.nrrd" "$tmp/from_truncated.nii.gz"
check "truncated input exits 2" rc_is 2
check "truncated input names the file" err_has "truncated.nrrd"
check "truncated input leaves no output" test ! -e "$tmp/from_truncated.nii.gz"
check "truncated input leaves no temporary" test -z "$(ls -A "$tmp" | grep -F .tmp-)"

run convert "$ct" "$tmp/ct.nii.gz"
check "convert to NIfTI exits 0" rc_is 0
sum=$(md5sum <"$tmp/ct.nii.gz")
run convert "$ct" "$tmp/ct.nii.gz"
check "convert refuses to overwrite" rc_is 2
check "the refusal says --force" err_has "--force"
check "the existing file is untouched" test "$(md5sum <"$tmp/ct.nii.gz")" = "$sum"
run convert "$ct" "$tmp/ct.nii.gz" --force
check "convert --force overwrites" rc_is 0
run convert "$ct" "$tmp/ct.xyz"
check "unknown output format exits 2" rc_is 2
check "unknown output format leaves nothing" test ! -e "$tmp/ct.xyz"

run convert "$tmp/ct.nii.gz" "$tmp/back.nhdr" --encoding raw
check "convert NIfTI to detached raw NRRD" rc_is 0
check "the data file is beside the header" test -s "$tmp/back.raw"
run info "$tmp/back.raw" --raw-size 256,256,108 --raw-type i16 --spacing 0.9570312,0.9570312,1.5
check "raw input with a description" rc_is 0
check "raw input has the CT's range" out_has "-1024 .. 2986"
run info "$tmp/back.raw" --raw-size 256,256 --raw-type i16
check "raw size with two numbers exits 2" rc_is 2
check "raw size error names the option" err_has "--raw-size"
run info "$tmp/back.raw" --raw-size 256,256,108 --raw-type q7
check "unknown raw type exits 2" rc_is 2

for fmt in nrrd mha mhd hdr; do
  run convert "$tmp/back.nhdr" "$tmp/rt.$fmt"
  check "convert to .$fmt" rc_is 0
  run info "$tmp/rt.$fmt"
  check "info on .$fmt shows the size" out_has "256 x 256 x 108"
  check "info on .$fmt shows the range" out_has "-1024 .. 2986"
done

mkdir "$tmp/slices"
run convert "$ct" "$tmp/slices/ct_%03d.png"
check "int16 volume to PNG slices is refused (PNG holds u8/u16)" rc_is 2
check "the refusal names the type" err_has "type"
check "the refusal leaves no slice" test -z "$(ls -A "$tmp/slices")"
head -c $((32 * 24 * 5 * 2)) /dev/urandom >"$tmp/u16.raw"
run convert "$tmp/u16.raw" "$tmp/slices/s_%03d.png" --raw-size 32,24,5 --raw-type u16
check "u16 raw to PNG slices" rc_is 0
check "five slices written" test "$(ls "$tmp/slices" | wc -l)" = 5
run convert "$tmp/u16.raw" "$tmp/slices/s_%03d.png" --raw-size 32,24,5 --raw-type u16
check "existing slices are not overwritten" rc_is 2
check "the refusal says --force" err_has "--force"
run info "$tmp/slices" --slices 1:3 --spacing 0.5,0.5,2
check "a slice folder with a selection" rc_is 0
check "the selection has three slices" out_has "32 x 24 x 3"
check "the spacing is the given one" out_has "0.5 0.5 2 mm"
run info "$tmp/slices/s_%03d.png" --slices 0:4:2
check "a slice pattern with a step" out_has "32 x 24 x 3"
run info "$tmp/slices" --slices 3:1
check "a backwards selection exits 2" rc_is 2
check "the selection error names --slices or slices" err_has "slices"

# siv segment: three segments on the sample CT, the session, and its replay.
run segment "$ct" --segment scalp --label 2 --tolerance 30 --grow 58,128,54 \
  --segment brain --label 4 --tolerance 8 --grow 150,100,54 \
  --segment skull --label 5 --range 300,3100 --grow 64,128,54 -o "$tmp/head.seg.nrrd" --session "$tmp/head.json"
check "segment exits 0" rc_is 0
check "segment prints the seed value and count" out_has "seed value 675 HU, 403367 voxels"
check "segment writes the .seg.nrrd" test -s "$tmp/head.seg.nrrd"
check "the .seg.nrrd has Slicer's fields" grep -qa "Segment2_Name:=skull" "$tmp/head.seg.nrrd"
check "the interest label travels in the tags" grep -qa "SIV.InterestLabel:5|" "$tmp/head.seg.nrrd"
run segment --ops "$tmp/head.json" -o "$tmp/again.seg.nrrd"
check "replaying the session exits 0" rc_is 0
check "replaying the session gives the same file" cmp -s "$tmp/head.seg.nrrd" "$tmp/again.seg.nrrd"
run segment "$ct" --tolerance 10 --grow 300,0,0 -o "$tmp/bad1.seg.nrrd"
check "a seed outside the volume exits 2" rc_is 2
check "the error names the seed" err_has "seed"
check "no output for a bad seed" test ! -e "$tmp/bad1.seg.nrrd"
run segment "$ct" --tolerance nan --grow 1,1,1 -o "$tmp/bad2.seg.nrrd"
check "a NaN tolerance exits 2" rc_is 2
run segment "$ct" --tolerance -3 --grow 1,1,1 -o "$tmp/bad3.seg.nrrd"
check "a negative tolerance exits 2" rc_is 2
run segment "$ct" --segment a --label 9 --tolerance 3 --grow 1,1,1 -o "$tmp/bad4.seg.nrrd"
check "a label out of range exits 2" rc_is 2
check "the error names --label" err_has "--label"
printf '{"format": "siv-session", "version": 1, "volume": "%s", "operations": [{"op": "grow", "seed": [1,1,1], "tolerance": 3, "connectivity": 6, "segment": "ghost", "mode": "add"}]}' "$(realpath "$ct")" >"$tmp/ghost.json"
run segment --ops "$tmp/ghost.json" -o "$tmp/bad5.seg.nrrd"
check "an unknown segment exits 2" rc_is 2
check "the error names the operation" err_has "operations[0]"
check "no output for an unknown segment" test ! -e "$tmp/bad5.seg.nrrd"
run segment --ops "$ct" -o "$tmp/bad6.seg.nrrd"
check "a session that is not JSON exits 2" rc_is 2
run segment "$ct" --tolerance 3 --grow 1,1,1 -o "$tmp/head.seg.nrrd"
check "segment refuses to overwrite" rc_is 2

run segment "$ct" --segmentation "$tmp/head.seg.nrrd" --segment skull --label 3 --segment eye --tolerance 5 --grow 1,1,1 -o "$tmp/more.seg.nrrd"
check "segment continues from an existing segmentation" rc_is 0
check "the old segments are kept" grep -qa "Segment0_Name:=scalp" "$tmp/more.seg.nrrd"
check "the relabelled segment has its new label" grep -qa "SIV.InterestLabel:3|" "$tmp/more.seg.nrrd"
run segment "$ct" --segmentation "$ct" --tolerance 5 --grow 1,1,1 -o "$tmp/bad7.seg.nrrd"
check "a CT given as a segmentation exits 2" rc_is 2
check "no output when the segmentation is bad" test ! -e "$tmp/bad7.seg.nrrd"
run segment "$ct" --segmentation "$tmp/u16.raw" --tolerance 5 --grow 1,1,1 -o "$tmp/bad8.seg.nrrd"
check "a file that is not a segmentation exits 2" rc_is 2

# siv demo and siv render: the sample CT's illustration, its files, and bad input
run demo "$tmp/demo" --size 256 --quiet
check "demo exits 0" rc_is 0
check "demo writes the PNG" test -s "$tmp/demo/cranium.png"
check "demo writes the PDF" test -s "$tmp/demo/cranium.pdf"
check "demo writes the SVG" test -s "$tmp/demo/cranium.svg"
check "demo writes the segmentation" test -s "$tmp/demo/cranium.seg.nrrd"
check "demo writes the session" test -s "$tmp/demo/cranium.session.json"
check "demo's PNG is a PNG" grep -qa "PNG" "$tmp/demo/cranium.png"
check "demo's PDF is a PDF" grep -qa "%PDF-" "$tmp/demo/cranium.pdf"
check "demo reports the shading layers" out_has "2 rasters"
check "the session holds the camera" grep -q '"rotation_wxyz"' "$tmp/demo/cranium.session.json"
check "the session holds the style" grep -q '"siv-style"' "$tmp/demo/cranium.session.json"
run demo "$tmp/demo" --size 256 --quiet
check "demo refuses to overwrite" rc_is 2
check "demo says how to overwrite" err_has "--force"

run render --session "$tmp/demo/cranium.session.json" -o "$tmp/again.png" -o "$tmp/again.eps" -q
check "render from the session exits 0" rc_is 0
check "render writes every output in one pass" test -s "$tmp/again.png" -a -s "$tmp/again.eps"
check "render from the session gives the demo's PNG" cmp -s "$tmp/again.png" "$tmp/demo/cranium.png"
run render --volume "$ct" --segmentation "$tmp/demo/cranium.seg.nrrd" --style default --view left --size 128 \
  -o "$tmp/left.svg" --dump-buffers "$tmp/buffers" --save-camera "$tmp/left.camera.json" -q
check "render with a preset and a view exits 0" rc_is 0
for f in depth normal labels coverage light light_blurred skull_shading; do
  check "dump-buffers writes $f.png" test -s "$tmp/buffers/$f.png"
done
check "the camera is saved" grep -q '"width_px": 128' "$tmp/left.camera.json"
run render --volume "$ct" --segmentation "$tmp/demo/cranium.seg.nrrd" --camera "$tmp/left.camera.json" -o "$tmp/left2.svg" -q
check "render with a saved camera exits 0" rc_is 0
check "the saved camera gives the same SVG" cmp -s "$tmp/left.svg" "$tmp/left2.svg"

run render --session "$tmp/demo/cranium.session.json" --style outline --size 256 -o "$tmp/lines.svg" --dump-buffers "$tmp/lines" -q
check "render with the outline preset exits 0" rc_is 0
check "the outline drawing has strokes" out_has "strokes"
check "the outline SVG has an outline layer" grep -q 'skull/outline' "$tmp/lines.svg"
for f in edges_silhouette edges_depth edges_normal edges_combined; do
  check "dump-buffers writes $f.png" test -s "$tmp/lines/$f.png"
done

for preset in hatching stipple copperplate; do
  run render --session "$tmp/demo/cranium.session.json" --style $preset --size 256 -o "$tmp/$preset.pdf" --dump-buffers "$tmp/$preset" -q
  check "render with the $preset preset exits 0" rc_is 0
  check "dump-buffers writes the skull's $preset image" test -s "$tmp/$preset/skull_$preset.png"
done
check "the copper-plate drawing has strokes" out_has "strokes"
run render --session "$tmp/demo/cranium.session.json" --style engraving --size 256 -o "$tmp/engraving.svg" -q
check "render with the engraving preset exits 0" rc_is 0
check "the engraving SVG has copper-plate and outline layers" grep -q 'skull/copperplate' "$tmp/engraving.svg"
check "the engraving SVG has an outline layer" grep -q 'skull/outline' "$tmp/engraving.svg"
printf '{"format": "siv-style", "labels": {"1": {"stipple": {"spacing_mm": 0.00001}}}}' >"$tmp/finestipple.json"
run render --session "$tmp/demo/cranium.session.json" --style "$tmp/finestipple.json" --size 256 -o "$tmp/fine.png"
check "too fine a stipple spacing exits 2" rc_is 2
check "the error names labels.1.stipple.spacing_mm" err_has "labels.1.stipple.spacing_mm"
check "no output for too fine a spacing" test ! -e "$tmp/fine.png"

run gallery --session "$tmp/demo/cranium.session.json" --style engraving --size 128 --count 4 -o "$tmp/sheet.pdf" \
  --save-styles "$tmp/picks" -q
check "gallery exits 0" rc_is 0
check "gallery names the style as given first" out_has "1: as given"
check "gallery writes the sheet" test -s "$tmp/sheet.pdf"
check "gallery writes the shown styles" test -s "$tmp/picks/gallery-4.json"
run render --session "$tmp/demo/cranium.session.json" --style "$tmp/picks/gallery-2.json" --size 128 -o "$tmp/picked.png" -q
check "a gallery style renders" rc_is 0
run gallery --session "$tmp/demo/cranium.session.json" --count 1 -o "$tmp/sheet2.pdf"
check "gallery refuses --count 1" rc_is 2
check "the error names --count" err_has "--count"
run gallery --session "$tmp/demo/cranium.session.json" --size 128 --count 4 -o "$tmp/sheet.pdf" --save-styles "$tmp/picks" -q
check "gallery refuses to overwrite" rc_is 2

run render --session "$tmp/demo/cranium.session.json" -o "$tmp/x.tiff"
check "an unknown output format exits 2" rc_is 2
check "the error names the output" err_has "x.tiff"
run render --session "$tmp/demo/cranium.session.json" -o "$tmp/again.png"
check "render refuses to overwrite" rc_is 2
run render --session "$tmp/demo/cranium.session.json" --style nosuchstyle -o "$tmp/s.png"
check "an unknown style exits 2" rc_is 2
check "the error lists the presets" err_has "default"
printf '{"format": "siv-style", "light": {"theta_deg": 90, "brightness": 2}}' >"$tmp/badstyle.json"
run render --session "$tmp/demo/cranium.session.json" --style "$tmp/badstyle.json" -o "$tmp/s.png"
check "a style with an unknown key exits 2" rc_is 2
check "the error names the file and the key" err_has "badstyle.json: light.brightness"
check "no output for a bad style" test ! -e "$tmp/s.png"
printf '{"format": "siv-style", "shading": {"shade_maximum": 1.5}}' >"$tmp/badstyle2.json"
run render --session "$tmp/demo/cranium.session.json" --style "$tmp/badstyle2.json" -o "$tmp/s.png"
check "an out-of-range style value exits 2" rc_is 2
check "the error names shading.shade_maximum" err_has "shading.shade_maximum"
run render --session "$tmp/demo/cranium.session.json" --view sideways -o "$tmp/s.png"
check "an unknown view exits 2" rc_is 2
printf '{"rotation_wxyz": [1, 1, 0, 0]}' >"$tmp/badcam.json"
run render --session "$tmp/demo/cranium.session.json" --camera "$tmp/badcam.json" -o "$tmp/s.png"
check "a camera that is not a rotation exits 2" rc_is 2
check "the error names the camera's key" err_has "camera.rotation_wxyz"
run render --volume "$ct" -o "$tmp/s.png"
check "render without a segmentation exits 2" rc_is 2
check "the error names --segmentation" err_has "--segmentation"
run render --volume "$ct" --segmentation "$ct" -o "$tmp/s.png"
check "a CT given as the segmentation exits 2" rc_is 2
check "no output after any of the bad renders" test ! -e "$tmp/s.png"

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
