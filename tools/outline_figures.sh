#!/bin/bash
# The README's before/after pictures of the outline, engraving and default presets (docs/img/outline/), from PDFs
# of the sample CT's anterior view: BEFORE_DIR/P.pdf and AFTER_DIR/P.pdf for P in default, outline, engraving, made
# by `siv render --session demo/cranium.session.json --style P -o DIR/P.pdf` with the two builds compared.
# Usage: tools/outline_figures.sh BEFORE_DIR AFTER_DIR   (needs pdftoppm and /usr/bin/python3 with PIL)
set -euo pipefail
cd "$(dirname "$0")/.."
before=${1:?before dir}; after=${2:?after dir}
out=docs/img/outline; mkdir -p $out
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for p in default outline engraving; do
  for w in before after; do
    dir=$before; [ $w = after ] && dir=$after
    pdftoppm -r 100 -gray -singlefile $dir/$p.pdf $tmp/${w}_${p}_full
    # 4x crops (400 dpi) of the right orbit and nasal root, and of the lower left where the scan ends.
    pdftoppm -r 400 -gray -singlefile -x $((30*400*10/254)) -y $((50*400*10/254)) -W 520 -H 440 $dir/$p.pdf $tmp/${w}_${p}_orbit
    pdftoppm -r 400 -gray -singlefile -x $((12*400*10/254)) -y $((97*400*10/254)) -W 520 -H 300 $dir/$p.pdf $tmp/${w}_${p}_cut
    /usr/bin/python3 -c "
from PIL import Image
import sys
for n in ('full','orbit','cut'):
    Image.open('$tmp/${w}_${p}_'+n+'.pgm').save('$out/${p}_'+n+'_$w.png', optimize=True)
"
  done
done
ls $out
