#!/usr/bin/env bash
# Wall time to reproduce the paper's Fig. 1-3 from nothing: two sweeps H = 1..30 at Gamma = 2
# and 3 (f = 10 Hz, one seed, 20 + 200 cycles), their analyses, and the three figures.
# The build is not timed. Environment: BUILD_DIR (build), JOBS (all cores).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
VT=${VT:-$BUILD_DIR/cli/vtube}
[ -x "$VT" ] || { echo "bench-figures: $VT not built (run scripts/setup.sh)" >&2; exit 1; }
J=()
if [ -n "${JOBS:-}" ]; then J=(-j "$JOBS"); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
t0=$(date +%s.%N)
"$VT" sweep -o "$tmp/sweep" -q --H 1:30 --gamma 2,3 "${J[@]}"
t1=$(date +%s.%N)
for f in fig1 fig2 fig3; do
  "$VT" figure "$f" --sweep "$tmp/sweep" -o "$tmp/fig" >/dev/null
done
t2=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" -v n="$(nproc)" 'BEGIN {
  printf "bench-figures: 60 runs + analyses %.2f s, 3 figures %.2f s, total %.2f s on %d cores (target 15 s)\n", b - a, c - b, c - a, n }'
