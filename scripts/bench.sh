#!/usr/bin/env bash
# Benchmarks: prints figures, asserts nothing. Run on an otherwise idle machine.
#   engine    particle-steps per second and wall time of the H = 12 and H = 28 tubes
#             (Gamma = 2, f = 10, settling + 20 + 200 cycles, dt = 1e-4), best of REPEATS runs
#   analysis  scripts/bench-analysis.sh (one 200-cycle analysis)
#   render    scripts/bench-render.sh (movie and PNG frame rates), when present
#   figures   scripts/bench-figures.sh (Fig. 1-3 from nothing), when present
# Usage: scripts/bench.sh [engine|analysis|render|figures ...]   (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
REPEATS=${REPEATS:-3}
[ -x "$BUILD_DIR/cli/vtube" ] || scripts/setup.sh >/dev/null
vtube=$BUILD_DIR/cli/vtube
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(engine analysis render figures)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

bench_engine() {
  echo "== engine: Gamma = 2, f = 10 Hz, settling + 20 + 200 cycles, dt = 1e-4 s (best of $REPEATS)"
  printf '%-6s %6s %12s %14s %18s\n' H N steps "wall (s)" "particle-steps/s"
  for H in 12 28; do
    best=""
    for _ in $(seq "$REPEATS"); do
      "$vtube" run -o "$tmp/e$H" --H "$H" --force -q
      w=$(/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['wall_seconds'], j['N'], j['steps'] + j['settle_steps'])" "$tmp/e$H/run.json")
      set -- $w
      if [ -z "$best" ] || /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$1" "$best"; then
        best=$1; n=$2; steps=$3
      fi
    done
    # steps = settling + driven; wall_seconds is the whole run inside the process (settling,
    # vibration, writing series.csv), not the process start
    /usr/bin/python3 -c "import sys; w,n,s=float(sys.argv[1]),int(sys.argv[2]),int(sys.argv[3]); print('%-6s %6d %12d %14.3f %18.3g' % (sys.argv[4], n, s, w, n*s/w))" "$best" "$n" "$steps" "$H"
  done
}

for part in "${parts[@]}"; do
  case $part in
    engine) bench_engine ;;
    analysis) echo "== analysis"; scripts/bench-analysis.sh ;;
    render) if [ -x scripts/bench-render.sh ]; then echo "== render"; scripts/bench-render.sh; fi ;;
    figures) if [ -x scripts/bench-figures.sh ]; then echo "== figures"; scripts/bench-figures.sh; fi ;;
    *) echo "bench.sh: unknown part '$part' (engine, analysis, render, figures)" >&2; exit 2 ;;
  esac
done
