#!/usr/bin/env bash
# Every exported symbol of a library carries its prefix (as rebound checks with nm in CI):
# libvtsim vt_sim_ (and the shared vt_err_), libvtanalysis vt_an_, libvtrender vt_render_.
set -euo pipefail
status=0
check() {
  local lib=$1 pattern=$2
  local bad
  bad=$(nm -g --defined-only "$lib" | awk 'NF == 3 { print $3 }' | grep -vE "$pattern" | sort -u || true)
  if [ -n "$bad" ]; then
    echo "FAIL: $lib exports symbols without its prefix:"; echo "$bad"; status=1
  fi
  echo "$(basename "$lib"): $(nm -g --defined-only "$lib" | awk 'NF == 3' | wc -l) exported symbols checked"
}
check "$1" '^(vt_sim_|vt_err_)'
check "$2" '^vt_an_'
check "$3" '^vt_render_'
exit $status
