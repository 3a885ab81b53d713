#!/usr/bin/env bash
# Benchmarks: prints figures, asserts nothing. Run on an otherwise idle machine.
#   engine    particle-steps per second (settling + driving, the speed run.json reports) of
#             the H = 12 and H = 28 tubes (Gamma = 2, f = 10, settling + 20 + 200 cycles) and of
#             boxes of width 1, 16 and 64 at H = 12 (settling + 5 + 20 cycles; width 64 also with
#             --threads 2), best of REPEATS runs (width 1, ~40 ms: of 5 REPEATS); then the cost per particle-step of width 64 (and
#             16) over width 1 at that same run length (settling is a larger share of a short run
#             and dearer a step, so only runs of one length compare)
#   threads   the width-64 box on 1 and on 2 threads, run alternately (the machine's speed drifts
#             over minutes on a shared host, so the two are timed under the same conditions):
#             best of REPEATS each and the ratio of the bests, and the median of the pairs' ratios;
#             before and after, how far apart the first two cores are (a cache line there and
#             back, tests/sim/bench_pingpong.c: the speed-up depends on it)
#   analysis  scripts/bench-analysis.sh (one 200-cycle analysis)
#   render    scripts/bench-render.sh (movie and PNG frame rates), when present
#   figures   scripts/bench-figures.sh (Fig. 1-3 from nothing), when present
#   profile   where a step's time goes (not in the default set): builds the developer profile
#             (-DVT_SIM_PROFILE, sim/vt_prof.h) in PROF_DIR, runs the H = 12 and H = 28 tubes and
#             width 64 on one thread, and prints each phase's time per unit of its work (ns a
#             touch, a list entry, a disk, a disk and a build) and its share of the run: the
#             table of docs/architecture.md, "Where the time goes"
# Usage: scripts/bench.sh [engine|threads|analysis|render|figures|profile ...]
#   (default: engine analysis render figures)
# Environment: BUILD_DIR (build), REPEATS (3), BASE (another vtube binary, e.g. a build of an
#   older commit: the engine part then runs both, alternating, and prints the speed ratio),
#   CASES (engine cases to run, default "H12 H28 W1 W16 W64 W64T2"; profile: "H12 H28 W64"),
#   PROF_DIR (build-prof: the profile build, configured and built when needed).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
REPEATS=${REPEATS:-3}
[ -x "$BUILD_DIR/cli/vtube" ] || scripts/setup.sh >/dev/null
vtube=$BUILD_DIR/cli/vtube
BASE=${BASE:-}
if [ -n "$BASE" ] && [ ! -x "$BASE" ]; then
  echo "bench.sh: BASE=$BASE is not an executable" >&2
  exit 2
fi
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(engine analysis render figures)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# name | vtube run arguments
# The shear law is named so that a build whose default law was the literal one simulates the
# same physics.
declare -A case_args=(
  [H12]="--H 12 --shear truncate"
  [H28]="--H 28 --shear truncate"
  [W1]="--H 12 --width 1 --transient 5 --cycles 20 --shear truncate"
  [W16]="--H 12 --width 16 --transient 5 --cycles 20 --shear truncate"
  [W64]="--H 12 --width 64 --transient 5 --cycles 20 --threads 1 --shear truncate"
  [W64T2]="--H 12 --width 64 --transient 5 --cycles 20 --threads 2 --shear truncate"
)

# One run of binary $1 with case $2: prints "wall N steps" from run.json.
run_once() {
  local bin=$1 name=$2 args
  read -r -a args <<< "${case_args[$name]}"
  if ! "$bin" run --help | grep -q -- '--threads'; then
    local kept=() k
    for ((k = 0; k < ${#args[@]}; k++)); do # a build without --threads: one thread
      if [ "${args[k]}" = --threads ]; then k=$((k + 1)); else kept+=("${args[k]}"); fi
    done
    args=("${kept[@]}")
  fi
  "$bin" run -o "$tmp/run" --force -q "${args[@]}"
  /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['wall_seconds'], j['N'], j['steps'] + j['settle_steps'])" "$tmp/run/run.json"
}

bench_engine() {
  local cases
  read -r -a cases <<< "${CASES:-H12 H28 W1 W16 W64 W64T2}"
  declare -A rate=()
  echo "== engine: best of $REPEATS, load average $(cut -d' ' -f1-3 /proc/loadavg) before"
  echo "   (steps = settling + driven; wall = the whole run inside the process: settling, driving,"
  echo "   series.csv, not the process start)"
  if [ -n "$BASE" ]; then
    printf '%-6s %5s %8s %10s %12s %12s %8s\n' case N steps "wall (s)" "p-steps/s" "BASE p-st/s" ratio
  else
    printf '%-6s %5s %8s %10s %12s\n' case N steps "wall (s)" "p-steps/s"
  fi
  for name in "${cases[@]}"; do
    [ -n "${case_args[$name]:-}" ] || { echo "bench.sh: unknown case $name" >&2; exit 2; }
    local best="" base_best="" n steps w reps=$REPEATS
    # W1 takes ~40 ms, where the machine's jitter is a few per cent: five times the repeats.
    [ "$name" = W1 ] && reps=$((5 * REPEATS))
    for _ in $(seq "$reps"); do
      # Alternate the two builds, so that both see the same load.
      read -r w n steps < <(run_once "$vtube" "$name")
      if [ -z "$best" ] || awk -v a="$w" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$w; fi
      if [ -n "$BASE" ]; then
        read -r w n steps < <(run_once "$BASE" "$name")
        if [ -z "$base_best" ] || awk -v a="$w" -v b="$base_best" 'BEGIN { exit !(a < b) }'; then base_best=$w; fi
      fi
    done
    if [ -n "$BASE" ]; then
      awk -v c="$name" -v n="$n" -v s="$steps" -v w="$best" -v b="$base_best" 'BEGIN {
        printf "%-6s %5d %8d %10.3f %12.3g %12.3g %7.2fx\n", c, n, s, w, n * s / w, n * s / b, b / w }'
    else
      awk -v c="$name" -v n="$n" -v s="$steps" -v w="$best" 'BEGIN {
        printf "%-6s %5d %8d %10.3f %12.3g\n", c, n, s, w, n * s / w }'
    fi
    rate[$name]=$(awk -v n="$n" -v s="$steps" -v w="$best" 'BEGIN { printf "%.6g", n * s / w }')
  done
  local wide
  for wide in W16 W64; do
    if [ -n "${rate[W1]:-}" ] && [ -n "${rate[$wide]:-}" ]; then
      awk -v c="$wide" -v a="${rate[W1]}" -v b="${rate[$wide]}" 'BEGIN {
        printf "%s per particle-step: %.2fx width 1 (the same run length; target <= 1.2 for W64)\n", c, a / b }'
    fi
  done
  echo "   load average $(cut -d' ' -f1-3 /proc/loadavg) after"
}

# How far apart the first two cores are, a cache line there and back (tests/sim/bench_pingpong.c):
# on a cloud VM it changes over minutes, and two threads exchange a few hundred lines a step.
core_distance() {
  local pp=$BUILD_DIR/tests/sim/bench_pingpong
  if [ ! -x "$pp" ]; then
    cmake --build "$BUILD_DIR" --target bench_pingpong >/dev/null 2>&1 || true
  fi
  if [ -x "$pp" ]; then "$pp" 2>&1 || true; else echo "(bench_pingpong not built)"; fi
}

# Width 64 on 1 and 2 threads, alternately.
bench_threads() {
  local w1 w2 n steps ratios=() best1="" best2=""
  echo "== threads: width 64 on 1 and 2 threads alternately, best of $REPEATS, load average $(cut -d' ' -f1-3 /proc/loadavg) before"
  echo "   cores before: $(core_distance)"
  for _ in $(seq "$REPEATS"); do
    read -r w1 n steps < <(run_once "$vtube" W64)
    read -r w2 n steps < <(run_once "$vtube" W64T2)
    ratios+=("$(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.4f", a / b }')")
    if [ -z "$best1" ] || awk -v a="$w1" -v b="$best1" 'BEGIN { exit !(a < b) }'; then best1=$w1; fi
    if [ -z "$best2" ] || awk -v a="$w2" -v b="$best2" 'BEGIN { exit !(a < b) }'; then best2=$w2; fi
  done
  local median
  median=$(printf '%s\n' "${ratios[@]}" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }')
  awk -v n="$n" -v s="$steps" -v a="$best1" -v b="$best2" -v m="$median" 'BEGIN {
    printf "1 thread  %8.3f s %12.3g p-steps/s\n2 threads %8.3f s %12.3g p-steps/s\nspeed-up  %.2fx (bests), %.2fx (median of the pairs)\n", a, n * s / a, b, n * s / b, a / b, m }'
  echo "   cores after: $(core_distance)"
  echo "   load average $(cut -d' ' -f1-3 /proc/loadavg) after"
}

# The developer profile of each case: its vt_prof table (stderr at exit) read into per-unit
# times by scripts/prof_units.py.
bench_profile() {
  local dir=${PROF_DIR:-build-prof} cases name args
  read -r -a cases <<< "${CASES:-H12 H28 W64}"
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS=-DVT_SIM_PROFILE >/dev/null
  fi
  cmake --build "$dir" -j"$(nproc)" --target vtube >/dev/null
  echo "== profile: one run each on the profile build ($dir), load average $(cut -d' ' -f1-3 /proc/loadavg) before"
  local tables=()
  for name in "${cases[@]}"; do
    [ -n "${case_args[$name]:-}" ] || { echo "bench.sh: unknown case $name" >&2; exit 2; }
    read -r -a args <<< "${case_args[$name]}"
    rm -rf "$tmp/prof"
    if ! VT_SIM_PROFILE=1 "$dir/cli/vtube" run -o "$tmp/prof" -q "${args[@]}" 2> "$tmp/prof.$name"; then
      cat "$tmp/prof.$name" >&2
      echo "bench.sh: the profile run of $name failed" >&2
      exit 1
    fi
    tables+=("$name=$tmp/prof.$name")
  done
  /usr/bin/python3 scripts/prof_units.py "${tables[@]}"
  echo "   load average $(cut -d' ' -f1-3 /proc/loadavg) after"
}

for part in "${parts[@]}"; do
  case $part in
    engine) bench_engine ;;
    threads) bench_threads ;;
    analysis) echo "== analysis"; scripts/bench-analysis.sh ;;
    render) if [ -x scripts/bench-render.sh ]; then echo "== render"; scripts/bench-render.sh; fi ;;
    figures) if [ -x scripts/bench-figures.sh ]; then echo "== figures"; scripts/bench-figures.sh; fi ;;
    profile) bench_profile ;;
    *) echo "bench.sh: unknown part '$part' (engine, threads, analysis, render, figures, profile)" >&2; exit 2 ;;
  esac
done
