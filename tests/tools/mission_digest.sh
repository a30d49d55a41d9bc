#!/usr/bin/env bash
# mission_digest.sh: sha256 digests of the deterministic files of mission run
# folders (mcq_scenario --out DIR), to show that a change flies the same
# missions bit for bit.
#
#   tests/tools/mission_digest.sh RUN_DIR...            digests, one line a file
#   tests/tools/mission_digest.sh --fly BIN SCENARIO OUT  fly the scenario with
#                                                        BIN/mcq_scenario, then digest
#   tests/tools/mission_digest.sh --check DIGESTS RUN_DIR  compare with a list
#                                                        written by the first form
#
# The files are those a lockstep run writes identically for a seed: the
# ground's telemetry.csv, events.csv and verdict.txt, the flight's mission log
# (flight_log.csv, events.csv), its map.bt and tuning.yaml, and the
# simulator's truth trajectory. Two of them are normalised first: in the
# events the commanding ground process is named with its pid
# ("start from ground-12345"), masked as ground-PID; the simulator records the
# held first step once per wall-clock poll until the start comes, so repeated
# identical rows are counted once (uniq). Left out, because they carry wall
# time, pids or the arrival order of samples: battery.csv, both summary.txt,
# the map the ground fetches after the end (map.bt, .pcd, .xyz at the top),
# logs/, inputs/ and the report. docs/onboard.md ("Tests") lists the digests
# of the demo and of the two-branch mission and the command that made them.
set -euo pipefail

FILES=(telemetry.csv events.csv verdict.txt flight/flight_log.csv flight/events.csv flight/map.bt
       flight/tuning.yaml sim/sim_truth.csv)

normalised() {
  case "$2" in
    *events.csv) sed -E 's/ground-[0-9]+/ground-PID/g' "$1" ;;
    sim/sim_truth.csv) uniq "$1" ;;
    *) cat "$1" ;;
  esac
}

digest() {
  local run="$1"
  for f in "${FILES[@]}"; do
    if [ -f "$run/$f" ]; then
      printf '%s  %s\n' "$(normalised "$run/$f" "$f" | sha256sum | cut -d' ' -f1)" "$f"
    else
      printf '%s  %s\n' "missing" "$f"
    fi
  done
}

case "${1:-}" in
  --fly)
    [ $# -eq 4 ] || { echo "usage: $0 --fly BIN_DIR SCENARIO OUT_DIR" >&2; exit 2; }
    "$2/mcq_scenario" "$3" --out "$4" >/dev/null
    digest "$4"
    ;;
  --check)
    [ $# -eq 3 ] || { echo "usage: $0 --check DIGESTS RUN_DIR" >&2; exit 2; }
    if diff <(digest "$3") "$2"; then echo "same digests"; else echo "digests differ" >&2; exit 1; fi
    ;;
  ""|-h|--help)
    sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
    ;;
  *)
    for run in "$@"; do
      [ $# -gt 1 ] && echo "== $run"
      digest "$run"
    done
    ;;
esac
