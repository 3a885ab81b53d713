#!/usr/bin/env bash
# Same seed and build → byte-identical series.csv and frames.vtf, and run.json equal but for the
# wall-clock fields; another seed → different series.
set -euo pipefail
vtube=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(--H 6 --cycles 20 --transient 5 --frames-per-cycle 10 --seed 3 -q)
"$vtube" run -o "$tmp/a" "${args[@]}"
"$vtube" run -o "$tmp/b" "${args[@]}"
cmp "$tmp/a/series.csv" "$tmp/b/series.csv"
cmp "$tmp/a/frames.vtf" "$tmp/b/frames.vtf"
strip() { grep -vE '"(wall_seconds|particle_steps_per_second)"' "$1"; }
diff <(strip "$tmp/a/run.json") <(strip "$tmp/b/run.json")
"$vtube" run -o "$tmp/c" --H 6 --cycles 20 --transient 5 --seed 4 -q
if cmp -s "$tmp/a/series.csv" "$tmp/c/series.csv"; then
  echo "FAIL: seeds 3 and 4 gave the same series"; exit 1
fi
echo "test_determinism: passed"
