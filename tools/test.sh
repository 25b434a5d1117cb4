#!/usr/bin/env bash
# SIV tests, the README's second command: brings build/ up to date and runs the whole suite with CTest.
# Run tools/setup.sh once first. Extra arguments go to ctest (e.g. -R nrrd).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
