#!/usr/bin/env bash
# siv render --plotter end to end: pen-down and pen-up lengths on stdout, skipped rasters named on stderr,
# a plotter SVG of pen layers only; a non-SVG output is refused before any work (exit 2, naming --plotter).
# Usage: plotter_cli_test.sh SIV SAMPLE_CT
set -u
siv=$1
ct=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}

out=$("$siv" render --volume "$ct" --segmentation "$tmp/none.seg.nrrd" --plotter -o "$tmp/x.png" -q 2>&1)
rc=$?
check "--plotter with a PNG output exits 2 (got $rc)" test "$rc" -eq 2
check "the message names --plotter: $out" grep -q -- "--plotter" <<<"$out"
check "nothing is written" test ! -e "$tmp/x.png"

"$siv" demo "$tmp/demo" --size 64 --quiet > "$tmp/demo.log" 2>&1 || { cat "$tmp/demo.log"; exit 1; }
"$siv" render --session "$tmp/demo/cranium.session.json" --style default --size 64 --plotter -q \
  -o "$tmp/plot.svg" > "$tmp/out.txt" 2> "$tmp/err.txt"
rc=$?
check "siv render --plotter exits 0 (got $rc; $(cat "$tmp/err.txt"))" test "$rc" -eq 0
check "stdout has the pen-down and pen-up lengths" grep -Eq "pen down [0-9.]+ mm, pen up [0-9.]+ mm" "$tmp/out.txt"
check "stderr names the skipped raster layers" grep -q "plotter: skipped 2 raster layers (shading)" "$tmp/err.txt"
check "the SVG has pen layers" grep -q 'inkscape:label="pen 1 (' "$tmp/plot.svg"
check "the SVG has no paper, image or fill" bash -c "! grep -Eq '<rect|<image|fill:rgb' '$tmp/plot.svg'"
exit $fail
