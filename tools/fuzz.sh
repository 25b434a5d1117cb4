#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time from its seed corpus (fuzz/corpus/<reader>).
# Usage: tools/fuzz.sh BUILD_DIR SECONDS_EACH. Exits non-zero if any target crashes; the crashing input
# is kept in BUILD_DIR/fuzz-artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1
seconds=${2:-30}
mkdir -p "$build/fuzz-artifacts"
status=0
for reader in nrrd nifti metaimage slices; do
  work=$(mktemp -d)
  cp -r "fuzz/corpus/$reader/." "$work/"
  echo "fuzz_$reader: ${seconds}s"
  if ! UBSAN_OPTIONS=halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    "$build/fuzz/fuzz_$reader" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -seed=1 \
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
