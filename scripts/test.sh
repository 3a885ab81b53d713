#!/usr/bin/env bash
# Set up and build, then run the test suite (everything but the 'slow' label).
# Extra arguments go to ctest, e.g. scripts/test.sh -L physics, or -L slow for the long checks.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
if [ $# -eq 0 ]; then set -- -LE slow; fi
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" "$@"
