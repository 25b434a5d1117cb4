#!/usr/bin/env bash
# `siv plate` end to end on the sample CT (issue 23's "done means"): the page is 175 mm wide, pdftotext finds
# "skull", "brain" and the scale bar's "N mm", pdffonts shows the font embedded, the SVG's annotation is a
# layer, the PNG is written; bad views and a perspective scale bar are explained.
set -u
SIV=$1
CT=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }

"$SIV" demo "$dir/demo" --volume "$CT" --size 128 -q > "$dir/demo.log" 2>&1 || { cat "$dir/demo.log"; exit 1; }
session="$dir/demo/cranium.session.json"
"$SIV" plate --session "$session" --views anterior,left,superior --labels --scale-bar --width-mm 175 --size 384 -q \
  -o "$dir/plate.pdf" -o "$dir/plate.svg" -o "$dir/plate.png" > "$dir/plate.log" 2>&1
rc=$?
cat "$dir/plate.log"
check "[ $rc -eq 0 ]" "siv plate exits 0"
width=$(pdfinfo "$dir/plate.pdf" | sed -n 's/^Page size: *\([0-9.]*\) x.*/\1/p')
check "awk -v w=\"$width\" 'BEGIN { exit !(w > 496.0 && w < 496.13) }'" "the page is 175 mm wide ($width pt)"
text=$(pdftotext "$dir/plate.pdf" - | tr '\n' ' ')
check "grep -q skull <<< \"\$text\"" "pdftotext finds skull"
check "grep -q brain <<< \"\$text\"" "pdftotext finds brain"
check "grep -Eq '[0-9]+ mm' <<< \"\$text\"" "pdftotext finds the scale bar's N mm ($(grep -Eo '[0-9.]+ mm' <<< "$text"))"
fonts=$(pdffonts "$dir/plate.pdf" | tail -n +3)
check "[ -n \"\$fonts\" ] && ! awk '{ if (\$(NF-4) != \"yes\") bad = 1 } END { exit !bad }' <<< \"\$fonts\"" "pdffonts: every font embedded"
check "grep -q DejaVuSans <<< \"\$fonts\"" "the font is DejaVu Sans"
check "grep -q 'inkscape:label=\"annotation\"' \"$dir/plate.svg\"" "the SVG has an annotation layer"
check "[ -s \"$dir/plate.png\" ]" "the PNG is written"
check "grep -q 'scale bar: [0-9.]* mm = ' \"$dir/plate.log\"" "the command reports the scale bar"

# Bad input: an unknown view, nothing written.
"$SIV" plate --session "$session" --views anterior,sideways -q -o "$dir/bad.pdf" > "$dir/bad.log" 2>&1
rc=$?
check "[ $rc -eq 2 ] && grep -q 'sideways' \"$dir/bad.log\" && [ ! -e \"$dir/bad.pdf\" ]" "an unknown view is refused (exit 2, nothing written)"
# A perspective plate gets no scale bar and says why.
"$SIV" plate --session "$session" --views anterior --perspective --scale-bar --size 128 -q -o "$dir/p.pdf" > "$dir/p.log" 2>&1
rc=$?
check "[ $rc -eq 0 ] && grep -q 'no scale bar: in a perspective view' \"$dir/p.log\"" "perspective: no scale bar, and why"
check "! pdftotext \"$dir/p.pdf\" - | grep -Eq '[0-9]+ mm'" "perspective: no N mm on the page"
exit $fail
