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
# simulator's truth trajectory. The events and the truth are normalised
# first: they are cut at the mission's end (the flight's mission_end event;
# what follows, such as the ground's map request, depends on when the
# processes are stopped), a commanding ground process named with its pid
# ("start from ground-12345"; mcq_scenario's issuer is plain "ground") is
# masked as ground-PID, and the
# held first step, which the simulator records once per wall-clock poll
# until the start comes, is counted once (uniq); the ground's telemetry.csv
# is taken from the first status that is not idle (the recorder writes no
# idle row before the start any more; older runs have one). Left out, because they carry wall
# time, pids or the arrival order of samples: battery.csv, both summary.txt,
# the map the ground fetches after the end (map.bt, .pcd, .xyz at the top),
# logs/, inputs/ and the report. tests/tools/digests/ holds the digests
# of the demo and of the two-branch mission (docs/onboard.md, "Tests").
set -euo pipefail

FILES=(telemetry.csv events.csv verdict.txt flight/flight_log.csv flight/events.csv flight/map.bt
       flight/tuning.yaml sim/sim_truth.csv)

# Rows up to the mission's end (first column: time, s).
untilEnd() { awk -F, -v end="$END_T" 'NR == 1 || end == "" || $1 + 0 <= end + 0' "$1"; }

normalised() {
  case "$2" in
    *events.csv) untilEnd "$1" | sed -E 's/ground-[0-9]+/ground-PID/g' ;;
    sim/sim_truth.csv) untilEnd "$1" | uniq ;;
    telemetry.csv) awk -F, 'NR == 1 || started || $2 != "idle" { started = NR > 1; print }' "$1" ;;
    *) cat "$1" ;;
  esac
}

digest() {
  local run="$1"
  END_T=""
  [ -f "$run/flight/events.csv" ] && END_T="$(awk -F, '$2 == "mission_end" { print $1; exit }' "$run/flight/events.csv")"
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
