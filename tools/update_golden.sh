#!/usr/bin/env bash
# Regenerates the golden files of the Cairo backend (golden/*.dump, *.png) on purpose, and records the versions
# of the tools that made them in golden/README.md. Look at the pictures before and after (git diff golden/).
# Usage: tools/update_golden.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
cmake --build "$build" --target siv_render_tests -j"$(nproc)"
exe="$(find "$build" -name siv_render_tests -type f -perm -u+x | head -n 1)"
[ -n "$exe" ] || { echo "update_golden: siv_render_tests not found under $build" >&2; exit 1; }
SIV_UPDATE_GOLDEN=1 "$exe" "[golden]"
"$exe" "[golden]"   # and they compare clean

versions="$(
  echo "- $(pkg-config --modversion cairo | sed 's/^/cairo /')"
  echo "- $(pkg-config --modversion libpng | sed 's/^/libpng /')"
  echo "- $(pdftoppm -v 2>&1 | head -n 1)"
  echo "- $(rsvg-convert --version | head -n 1)"
  echo "- ghostscript $(gs --version)"
  echo "- $(qpdf --version | head -n 1)"
  echo "- generated $(date -u +%Y-%m-%d)"
)"
/usr/bin/python3 - "$versions" <<'PY'
import re, sys
path = "golden/README.md"
text = open(path).read()
block = "<!-- tool versions: written by tools/update_golden.sh -->\n" + sys.argv[1] + "\n<!-- end tool versions -->"
text = re.sub(r"<!-- tool versions:.*?<!-- end tool versions -->", lambda m: block, text, flags=re.S)
open(path, "w").write(text)
PY
echo "update_golden: golden/ regenerated; review with: git diff --stat golden/"
