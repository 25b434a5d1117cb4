#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time from its seed corpus (fuzz/corpus/<reader>); "cli" is the
# command line itself (fuzz_cli), inputs of at most 1 KB, each run bounded to 30 s.
# Usage: tools/fuzz.sh BUILD_DIR [SECONDS_EACH [READER...]] (default 30 s; all readers, or the ones named,
# e.g. "raw json"). Exits non-zero if any target crashes; the crashing input is kept in BUILD_DIR/fuzz-artifacts/.
# The length-before-allocation targets (raw, nrrd_header_length) read with an 8 GiB limit but take inputs
# of at most 4 KB under a 512 MB malloc limit, so allocating for declared sizes before counting the bytes
# is a finding; the others take up to 64 KB under libFuzzer's usual 2 GB.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1
seconds=${2:-30}
shift $(($# < 2 ? $# : 2))
readers=("$@")
# dicom runs GDCM, which Debian builds with assertions on: src/io/dicom_lengths.cpp's walk refuses the files
# GDCM would abort on, so an abort here is a finding like any other (issue 22).
[ ${#readers[@]} -gt 0 ] || readers=(nrrd nifti metaimage slices seg_nrrd itksnap_labels json raw nrrd_header_length dicom cli)
mkdir -p "$build/fuzz-artifacts"
status=0
for reader in "${readers[@]}"; do
  case $reader in
    raw | nrrd_header_length) limits=(-max_len=4096 -malloc_limit_mb=512 -rss_limit_mb=1024) ;;
    cli) limits=(-max_len=1024 -timeout=30 -rss_limit_mb=2048) ;;
    *) limits=(-max_len=65536 -rss_limit_mb=2048) ;;
  esac
  work=$(mktemp -d)
  cp -r "fuzz/corpus/$reader/." "$work/"
  echo "fuzz_$reader: ${seconds}s"
  if ! UBSAN_OPTIONS=halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    LSAN_OPTIONS=suppressions="$PWD/tools/lsan.supp":print_suppressions=0 \
    "$build/fuzz/fuzz_$reader" -max_total_time="$seconds" "${limits[@]}" -seed=1 \
      -artifact_prefix="$build/fuzz-artifacts/${reader}-" -print_final_stats=1 "$work" >"$build/fuzz_$reader.log" 2>&1; then
    echo "fuzz_$reader FAILED; see $build/fuzz_$reader.log"
    tail -30 "$build/fuzz_$reader.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$build/fuzz_$reader.log" | tail -2
  fi
  rm -rf "$work"
done
exit $status
