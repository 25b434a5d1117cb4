#!/usr/bin/env bash
# Issue 16 end to end: no output is ever an input or another output, existing and racing files are never
# replaced, signals and failures leave all old or all new files and no temporaries, absurd headers and sizes
# are refused before memory is spent, and what the readers change is said (warnings) or refused (--strict).
# Usage: hostile_input_test.sh SIV_BINARY SAMPLE_CT
set -u
siv=$(realpath "$1")
ct=$(realpath "$2")
presets=$(realpath "$(dirname "$0")/../../share/presets")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
pass=0
fail=0

check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAILED: $name"
    echo "  stdout: $(head -c 600 out)"
    echo "  stderr: $(head -c 600 err)"
  fi
}
run() { "$siv" "$@" >out 2>err; echo $? >rc; }
rc_is() { [ "$(cat rc)" = "$1" ]; }
err_has() { grep -qF -- "$1" err; }
no_temporaries() { [ -z "$(find . -name '.*.tmp-*' | head -1)" ]; }
same() { cmp -s "$1" "$2"; }
# Peak RSS in KiB and wall seconds of a command (GNU time), in $rss and $secs.
# $rss is what the command costs above the program's own start-up ($base_rss, `siv --help`): under the
# sanitizers the linked libraries' static data (GDCM's dictionary) alone take about 110 MB.
measure() {
  /usr/bin/time -f "%M %e" -o usage "$siv" "$@" >out 2>err; echo $? >rc; read -r rss secs < <(tail -1 usage)
  rss=$((rss - base_rss))
}
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }
base_rss=0
measure --help
base_rss=$rss

# A small segmentation of the sample CT to render from (the skull), and its session.
"$siv" convert "$ct" ct.nrrd >/dev/null
cp ct.nrrd ct.orig
"$siv" segment ct.nrrd --segment skull --label 1 --range 300,3100 --grow 64,128,54 -o skull.seg.nrrd \
  --session skull.json >/dev/null || echo "FAILED: setting up the skull segmentation"

# ---- Outputs are never inputs, never named twice ---------------------------------------------------------
run segment ct.nrrd --segment s --range 300,3100 --grow 64,128,54 -f -o ct.nrrd
check "segment -f -o INPUT is refused" rc_is 2
check "the refusal says the output is the input" err_has "is also an input"
check "the CT is untouched" same ct.nrrd ct.orig
ln -s ct.nrrd link.nrrd
run segment ct.nrrd --segment s --range 300,3100 --grow 64,128,54 -f -o link.nrrd
check "an output linked to the input is refused" rc_is 2
check "the CT is untouched after the link" same ct.nrrd ct.orig
run segment ct.nrrd --segment s --range 300,3100 --grow 64,128,54 -o a.seg.nrrd --session a.seg.nrrd
check "the session named as the segmentation is refused" rc_is 2
check "the refusal says named twice" err_has "named twice"
check "nothing is written then" test ! -e a.seg.nrrd
run render --session skull.json --size 64 -o same.png -o ./same.png -q
check "the same -o twice is refused" rc_is 2
check "nothing written for -o twice" test ! -e same.png
run render --session skull.json --size 64 -o skull.json -f -q
check "rendering over the session is refused even with -f" rc_is 2
run convert ct.nrrd ct.nhdr --encoding raw
cp ct.raw raw.orig
run convert ct.nhdr ct.mhd --uncompressed -f
check "convert writing its own raw input is refused" rc_is 2
check "the raw input is untouched" same ct.raw raw.orig
echo "someone's data" >y.raw
cp y.raw y.orig
run convert ct.nrrd y.nhdr --encoding raw
check "a detached header's existing data file is not overwritten" rc_is 2
check "the refusal says --force" err_has "--force"
check "the data file is untouched" same y.raw y.orig
check "and no header is left" test ! -e y.nhdr

# ---- Output paths are checked before the work ------------------------------------------------------------
echo x >afile
run render --session skull.json --size 64 -o dump.png --dump-buffers afile -q
check "--dump-buffers onto a file exits 2" rc_is 2
check "the refusal names --dump-buffers" err_has "--dump-buffers"
check "no main output is written before the refusal" test ! -e dump.png
run render --session skull.json --size 64 -o afile/x.png -q
check "an output below a file exits 2" rc_is 2
check "the refusal says not a folder" err_has "not a folder"
long=$(printf 'n%.0s' $(seq 246)).png
run render --session skull.json --size 64 -o "$long" -q
check "a 250-byte file name is written" rc_is 0
check "the 250-byte file exists" test -s "$long"
run render --session skull.json --size 64 -o sub/dir/deep.png --dump-buffers sub/buffers -q
check "outputs in new folders" rc_is 0
check "the dumped buffers are there" test -s sub/buffers/depth.png

# ---- Races and signals -----------------------------------------------------------------------------------
"$siv" render --session skull.json --size 512 -o race.pdf -q >race1.out 2>race1.err &
p1=$!
"$siv" render --session skull.json --size 512 -o race.pdf -q >race2.out 2>race2.err &
p2=$!
wait $p1
r1=$?
wait $p2
r2=$?
check "of two renders to one new path exactly one succeeds" test $((r1 + r2)) = 2
check "the other says another program made the file" grep -qF "was created by another program" race1.err race2.err
check "the race leaves no temporaries" no_temporaries
cp race.pdf race.orig
"$siv" render --session skull.json --size 1024 -o race.pdf -o sig.png -f -q >/dev/null 2>&1 &
p=$!
sleep 1
kill -TERM $p  # (a background job of a script ignores SIGINT; the handler treats both alike)
wait $p
check "SIGTERM ends the render with the signal" test $? -gt 128
check "SIGTERM leaves the old file" same race.pdf race.orig
check "SIGTERM leaves no new file" test ! -e sig.png
check "SIGTERM leaves no temporaries" no_temporaries

# ---- Headers that declare more than they hold --------------------------------------------------------------
printf 'NRRD0004\ntype: short\ndimension: 3\nsizes: 2048 2048 900\nencoding: raw\nendian: little\n\nxx' >huge.nrrd
measure info huge.nrrd
check "a 7.5 GB raw NRRD of 2 bytes exits 2" rc_is 2
check "the refusal says truncated" err_has "truncated"
check "the refusal costs under 100 MB" below "$rss" 100000
for enc in ascii hex bzip2 gzip "raw\nline skip: 1"; do
  printf "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 26369 28264 1\nencoding: $enc\n\n0 1 2" >short.nrrd
  measure info short.nrrd
  check "a 745 MB $enc NRRD of 5 bytes exits 2" rc_is 2
  check "the $enc refusal costs under 100 MB" below "$rss" 100000
done
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 26369 28264 1\nencoding: ascii\ndata file: empty.txt\n' >detached.nhdr
: >empty.txt
measure info detached.nhdr
check "a detached empty data file declaring 745 MB exits 2" rc_is 2
check "the detached refusal costs under 100 MB" below "$rss" 100000
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nline skip: 1\ndata file: empty.txt\n' >skip.nhdr
run info skip.nhdr
check "a line skip over an empty data file exits 2" rc_is 2
printf 'NRRD0004\ntype: short\ndimension: 3\nsizes: 100000 100000 100\nencoding: raw\nendian: little\n\n' >sparse.nrrd
truncate -s 6G sparse.nrrd
measure info sparse.nrrd
check "a 6 GB sparse NRRD declaring 1e12 voxels exits 2" rc_is 2
check "the sparse file is refused under 100 MB" below "$rss" 100000
check "the sparse file is refused within 5 s" below "$secs" 5
ln -s /dev/zero zero.nrrd
measure info zero.nrrd
check "/dev/zero as a NRRD ends with exit 2" rc_is 2
check "/dev/zero is refused within 10 s" below "$secs" 10
truncate -s 200M big.json
measure render --session skull.json --style big.json -o z.png -q
check "a 200 MB style ends with exit 2" rc_is 2
check "a 200 MB style is refused under 200 MB" below "$rss" 200000
check "the style refusal names SIV_MAX_JSON_BYTES" err_has "SIV_MAX_JSON_BYTES"

# ---- Geometry and values ---------------------------------------------------------------------------------
nrrd4() {  # nrrd4 FILE EXTRA-HEADER-LINES: a 4x4x4 short volume of zeros
  { printf 'NRRD0004\ntype: short\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: little\n%b\n' "$2"
    head -c 128 /dev/zero; } >"$1"
}
nrrd4 sp0.nrrd 'spacings: 0 1 1\n'
run info sp0.nrrd
check "spacing 0 exits 2" rc_is 2
check "spacing 0 names spacings" err_has "spacings"
nrrd4 sp1.nrrd 'spacings: 1e-30 1 1\n'
run info sp1.nrrd
check "spacing 1e-30 exits 2" rc_is 2
nrrd4 sp2.nrrd 'spacings: 1e30 1 1\n'
run info sp2.nrrd
check "spacing 1e30 exits 2 naming the spacing" err_has "spacing"
nrrd4 org.nrrd 'space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (1e300,0,0)\n'
run info org.nrrd
check "an origin of 1e300 exits 2 naming the origin" err_has "origin"
nrrd4 spnan.nrrd 'spacings: nan 1 1\n'
run info spnan.nrrd
check "an unknown spacing is read" rc_is 0
check "an unknown spacing is warned about" err_has "warning: "
run info spnan.nrrd --strict
check "--strict refuses an unknown spacing" rc_is 2
python3 - <<'EOF'
import struct
vals = [float('nan'), float('inf'), -float('inf'), 1.0, 2.0, -3.0, 3.4e38, -3.4e38]
with open('float.nrrd', 'wb') as f:
    f.write(b'NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nendian: little\n\n')
    f.write(struct.pack('<8f', *vals))
EOF
run info float.nrrd
check "a float volume with NaN and Inf has an info" rc_is 0
check "its histogram holds no nan edge" test -z "$(grep -i nan out | grep -v 'NaN,\|NaN ' | grep '\.\.')"
check "the infinite samples are counted" grep -qF "2 infinite" out
run info ct.nrrd --max-memory 1e30
check "--max-memory 1e30 exits 2" rc_is 2
SIV_MAX_VOLUME_BYTES=abc "$siv" info ct.nrrd >out 2>err
echo $? >rc
check "a bad SIV_MAX_VOLUME_BYTES exits 2" rc_is 2
check "the refusal names the variable" err_has "SIV_MAX_VOLUME_BYTES"

# ---- Sizes and parameters --------------------------------------------------------------------------------
run render --session skull.json --size 0 -o s0.png -q
check "--size 0 exits 2" rc_is 2
measure render --session skull.json --size 16384 -o big.png -q
check "--size 16384 is refused before the work" rc_is 2
check "the refusal names --size and the memory" err_has "GiB"
check "the refusal is quick" below "$secs" 10
check "and small" below "$rss" 300000
echo '{"format": "siv-style", "version": 1, "gbuffer": {"step_voxels": 1e-9}}' >tiny_step.json
measure render --session skull.json --style tiny_step.json -o t.png -q
check "step_voxels 1e-9 is refused" rc_is 2
check "the refusal names the key" err_has "gbuffer.step_voxels"

# ---- Empty pictures --------------------------------------------------------------------------------------
run segment ct.nrrd --segment gone --label 1 --range 300,3100 --grow 64,128,54 --remove 64,128,54 -o empty.seg.nrrd
check "a segment grown and removed again is written" rc_is 0
run render --volume ct.nrrd --segmentation empty.seg.nrrd --size 64 -o empty.png -q
check "an all-zero segmentation is not rendered" rc_is 2
check "the refusal says the segmentation is empty" err_has "empty"
check "no empty picture is written" test ! -e empty.png

# ---- Sessions --------------------------------------------------------------------------------------------
mkdir -p elsewhere/styles
cp "$presets/outline.json" elsewhere/styles/mine.json
python3 - <<'EOF'
import json
s = json.load(open('skull.json'))
s['volume'], s['segmentation'], s['style'] = '../ct.nrrd', '../skull.seg.nrrd', 'styles/mine.json'
json.dump(s, open('elsewhere/s.json', 'w'))
EOF
run render --session elsewhere/s.json --size 64 -o rel.png -q
check "a session's relative style is found beside the session" rc_is 0

# ---- Names JSON cannot hold (fuzz_cli findings) ---------------------------------------------------------
run segment ct.nrrd --segment $'\xb0' --range 300,3100 --grow 64,128,54 -o u1.seg.nrrd --session u1.json
check "a segment name that is not UTF-8 is refused, not an internal error" rc_is 2
check "the refusal says UTF-8" err_has "UTF-8"
check "nothing is written for the name" test ! -e u1.seg.nrrd
run segment ct.nrrd --segment s --range 300,3100 --grow 64,128,54 -o $'\xb0'.seg.nrrd --session u2.json
check "a path that is not UTF-8 in a session is refused" rc_is 2
check "nothing is written for the path" test ! -e u2.json

echo "cli hostile input: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
