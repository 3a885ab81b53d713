#!/usr/bin/env bash
# Speed of `vtube analyze`'s work: the time to read, analyse and write a 200-cycle run at 100
# samples per cycle (20000 samples); the target is under 20 ms. Builds what is missing first.
# Environment: BUILD_DIR (default build), RUN (analyse this run directory instead of a synthetic
# one; it must have 20000 samples to compare with the target), REPEATS (default 50).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
[ -d "$BUILD_DIR" ] || cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" --target bench_analyze -j"$(nproc)" >/dev/null
"$BUILD_DIR/tests/analysis/bench_analyze" "${RUN:-}" "${REPEATS:-50}"
