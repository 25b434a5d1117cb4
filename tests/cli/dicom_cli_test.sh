#!/usr/bin/env bash
# End-to-end tests of DICOM input on the `siv` command line (issue 22): series listing, the multi-series
# refusal (exit 2, nothing written), --series, convert, segment and render from a DICOM folder, sessions
# that keep the series, a bad series refused with no output, each bad input of the issue and the malformed files
# the fuzzer found refused (exit 2, file and tag named, nothing written).
# Usage: dicom_cli_test.sh SIV_BINARY SAMPLE_CT SOURCE_DIR
set -u
siv=$1
ct=$2
src=$3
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
    echo "  stdout: $(head -c 900 "$tmp/out")"
    echo "  stderr: $(head -c 900 "$tmp/err")"
  fi
}
run() { "$siv" "$@" >"$tmp/out" 2>"$tmp/err"; echo $? >"$tmp/rc"; }
rc_is() { [ "$(cat "$tmp/rc")" = "$1" ]; }
out_has() { grep -qF -- "$1" "$tmp/out"; }
err_has() { grep -qF -- "$1" "$tmp/err"; }
out_empty() { [ ! -s "$tmp/out" ]; }
missing() { [ ! -e "$1" ]; }
exists() { [ -s "$1" ]; }

fixture=$src/tools/make_dicom_series.py
/usr/bin/python3 "$fixture" sample "$ct" "$tmp/dicom" || { echo "FAILED: fixture"; exit 1; }
/usr/bin/python3 "$fixture" bad uneven "$tmp/uneven" || { echo "FAILED: fixture"; exit 1; }

run info "$tmp/dicom"
check "info on a two-series folder exits 0" rc_is 0
check "info lists the localizer" out_has "Localizer"
check "info lists the CT series" out_has "256 x 256 x 108"
check "info says how to pick" out_has "--series"

run info "$tmp/dicom" --series 2
check "info --series 2 exits 0" rc_is 0
check "info shows the volume's unit" out_has "unit:      HU"
check "info shows the spacing" out_has "spacing:   0.957031 0.957031 1.5 mm"
check "info shows the range in HU" out_has " HU"

run convert "$tmp/dicom" "$tmp/out.nrrd"
check "convert of a two-series folder exits 2" rc_is 2
check "the refusal lists the series" err_has "Localizer"
check "the refusal names --series" err_has "--series"
check "the refusal prints nothing on stdout" out_empty
check "the refusal writes nothing" missing "$tmp/out.nrrd"

run convert "$tmp/dicom" "$tmp/out.nrrd" --series 2
check "convert --series 2 exits 0" rc_is 0
check "convert wrote the volume" exists "$tmp/out.nrrd"
run info "$tmp/out.nrrd"
check "the converted volume is in HU" out_has "unit:      HU"
check "the converted volume has the CT's size" out_has "256 x 256 x 108"

run convert "$tmp/uneven" "$tmp/uneven.nrrd"
check "uneven gaps exit 2" rc_is 2
check "uneven gaps name the tag" err_has "ImagePositionPatient (0020,0032)"
check "uneven gaps write nothing" missing "$tmp/uneven.nrrd"
run convert "$tmp/uneven" "$tmp/uneven.nrrd" --resample-uneven
check "--resample-uneven converts" rc_is 0

run segment "$tmp/dicom" --series 2 --segment skull --range 300,3100 --grow 64,128,53 \
  -o "$tmp/head.seg.nrrd" --session "$tmp/head.json"
check "segment from a DICOM folder exits 0" rc_is 0
check "the session keeps the series" grep -qF '"series": "2"' "$tmp/head.json"
run segment --ops "$tmp/head.json" -o "$tmp/again.seg.nrrd"
check "the session replays with its series" rc_is 0
check "the replay gives the same segmentation" cmp -s "$tmp/head.seg.nrrd" "$tmp/again.seg.nrrd"
run render --session "$tmp/head.json" --size 64 --view anterior -o "$tmp/head.png"
check "render from the session's DICOM series exits 0" rc_is 0
check "render wrote the picture" exists "$tmp/head.png"

run segment "$tmp/dicom" --segment skull --range 300,3100 --grow 64,128,53 -o "$tmp/no.seg.nrrd"
check "segment of a two-series folder exits 2" rc_is 2
check "segment's refusal writes nothing" missing "$tmp/no.seg.nrrd"

# Each bad input of issue 22 on the command line: exit 2, the file and the tag named, nothing written.
for case in "missing-position s1.dcm ImagePositionPatient" "malformed-position s1.dcm ImagePositionPatient" \
  "malformed-orientation s1.dcm ImageOrientationPatient" "mixed-orientations s1.dcm ImageOrientationPatient" \
  "mixed-sizes s2.dcm Rows" "duplicate-position s2.dcm ImagePositionPatient" "colour s1.dcm PhotometricInterpretation" \
  "truncated s1.dcm PixelData" "tilt s1.dcm GantryDetectorTilt" "missing-spacing s1.dcm PixelSpacing"; do
  set -- $case
  /usr/bin/python3 "$fixture" bad "$1" "$tmp/bad-$1" || { echo "FAILED: fixture $1"; exit 1; }
  run convert "$tmp/bad-$1" "$tmp/bad-$1.nrrd"
  check "$1: exits 2" rc_is 2
  check "$1: names the file" err_has "$tmp/bad-$1/$2"
  check "$1: names the tag" err_has "$3"
  check "$1: writes nothing" missing "$tmp/bad-$1.nrrd"
  check "$1: prints nothing on stdout" out_empty
done

# Malformed files the fuzzer found (GDCM, built with assertions on, aborted on them): exit 2, the file and the
# tag (with its byte offset) named, nothing written.
for seed in crash_no_preamble crash_meta_bad_vr crash_j2k_siz; do
  tail -c +2 "$src/fuzz/corpus/dicom/$seed" >"$tmp/$seed.dcm"
  run convert "$tmp/$seed.dcm" "$tmp/$seed.nrrd"
  check "$seed: exits 2" rc_is 2
  check "$seed: the refusal names the file" err_has "$tmp/$seed.dcm"
  check "$seed: writes nothing" missing "$tmp/$seed.nrrd"
  check "$seed: prints nothing on stdout" out_empty
done
run info "$tmp/crash_meta_bad_vr.dcm"
check "info names the tag and its byte" err_has "TransferSyntaxUID (0002,0010) at byte 234"
run info "$tmp/crash_no_preamble.dcm"
check "info says a file without preamble is not Part 10" err_has 'has no "DICM" at byte 128'

echo "dicom cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
