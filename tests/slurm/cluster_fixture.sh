#!/usr/bin/env bash
# ctest fixture of the farm tests: `start MARKER` brings up the local Slurm
# cluster (or reuses one that is up, as CI starts it first), `stop MARKER`
# stops it again only if `start` brought it up. MARKER records which: owned,
# reused, or unavailable (Slurm cannot start here: the tests then skip,
# except under CI=true, where that is a failure).
set -uo pipefail
cluster="$(dirname "$0")/../../tools/slurm/local-cluster.sh"
marker=$2
case $1 in
  start)
    if "$cluster" status > /dev/null 2>&1; then
      echo reused > "$marker"
      echo "farm tests: reusing the running cluster"
      exit 0
    fi
    if log=$("$cluster" start 2>&1); then
      echo owned > "$marker"
      echo "$log"
      exit 0
    fi
    { echo unavailable; echo "$log"; } > "$marker"
    echo "farm tests: Slurm cannot start on this machine, the farm tests skip:"
    echo "$log"
    [ "${CI:-}" = true ] && { echo "CI=true: a skip does not count under CI"; exit 1; }
    exit 77 ;;
  stop)
    owner=$(head -n 1 "$marker" 2>/dev/null || true)
    rm -f "$marker"
    if [ "$owner" = owned ]; then "$cluster" stop; fi ;;
  *) echo "usage: $0 start|stop MARKER" >&2; exit 2 ;;
esac
